// Writes robots/b21r.urdf, the B21r of robots/b21r.yaml as a URDF (io::robotToUrdf):
//   ./build/apps/arplace_make_b21r_urdf robots/b21r.yaml robots/b21r.urdf
// tests/unit/io/test_urdf.cpp checks that the committed file is what this writes.
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/robot_yaml.hpp"
#include "arplace/io/urdf.hpp"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s ROBOT.yaml OUT.urdf\n", argv[0]);
    return 2;
  }
  try {
    arplace::io::writeFileAtomically(argv[2], arplace::io::robotToUrdf(arplace::io::loadRobot(argv[1])));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
