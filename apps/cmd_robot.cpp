// arplace robot info ROBOT [--json FILE]: the arms of a robot file, each as its kinematic chain
// (docs/design.md §9): degrees of freedom, joint names and limits, reach.
#include "commands.hpp"

#include "arplace/io/atomic_file.hpp"
#include "arplace/io/robot_yaml.hpp"
#include "arplace/robot/chain.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

namespace arplace::cli {
namespace {

struct RobotArgs {
  std::string robot;
  std::string json;
};

int runRobotInfo(const RobotArgs& args) {
  const bool toStdout = checkOutputOptions({{"--json", args.json}});
  const RobotDescription robot = io::loadRobot(args.robot);
  if (!args.json.empty()) io::writeFileAtomically(args.json, io::robotInfoJson(robot));  // '-': stdout
  if (toStdout) return 0;
  std::printf("%s: base radius %.3f m, height %.3f m, %zu arm(s)\n", robot.name.c_str(), robot.baseRadius,
              robot.baseHeight, robot.arms.size());
  for (const ArmDescription& arm : robot.arms) {
    const KinematicChain chain = chainFromDh(arm);
    std::printf("  %s (%s arm): %zu DOF from %s to %s, reach at most %.3f m\n", arm.name.c_str(),
                std::string(toString(arm.side)).c_str(), chain.joints.size(), chain.baseLink.c_str(),
                chain.tipLink.c_str(), chainReach(chain));
    for (const ChainJoint& j : chain.joints) {
      if (j.continuous)
        std::printf("    %-16s continuous\n", j.name.c_str());
      else if (j.type == JointType::Revolute)
        std::printf("    %-16s revolute [%.1f, %.1f] deg\n", j.name.c_str(), j.lower * 180.0 / kPi, j.upper * 180.0 / kPi);
      else
        std::printf("    %-16s prismatic [%.3f, %.3f] m\n", j.name.c_str(), j.lower, j.upper);
    }
  }
  return 0;
}

}  // namespace

Runner addRobotCommand(CLI::App& app) {
  auto args = std::make_shared<RobotArgs>();
  CLI::App* sub = app.add_subcommand("robot", "robot files: their arms as kinematic chains");
  sub->require_subcommand(1);
  CLI::App* info = sub->add_subcommand("info", "arms, degrees of freedom, joint names and limits, reach");
  info->add_option("robot", args->robot, "robot file (robots/*.yaml)")->required();
  info->add_option("--json", args->json, "write the description as JSON ('-' for stdout)");
  return [args] { return runRobotInfo(*args); };
}

const CommandRegistration robotRegistration{"robot", addRobotCommand};

}  // namespace arplace::cli
