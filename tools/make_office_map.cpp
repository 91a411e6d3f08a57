// Writes the synthetic office of the scale benchmark as a map_server map:
//   arplace_make_office_map MAPS_DIR
// creates MAPS_DIR/office.yaml and MAPS_DIR/office.pgm from arplace::test::syntheticOffice()
// (tests/support/office.hpp); scenes/maps/office.* are its output (docs/maps.md). Exit 0 on
// success, 2 on bad usage, 1 on error.
#include "arplace/base/error.hpp"
#include "arplace/io/ros_map.hpp"
#include "support/office.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MAPS_DIR\n", argv[0]);
    return 2;
  }
  try {
    const std::filesystem::path yaml = std::filesystem::path(argv[1]) / "office.yaml";
    const arplace::OccupancyMap office = arplace::test::syntheticOffice();
    arplace::io::saveOccupancyMap(office, yaml);
    std::printf("%s: %d x %d cells at %g m\n", yaml.string().c_str(), office.width, office.height, office.resolution);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "arplace_make_office_map: %s\n", e.what());
    return 1;
  }
}
