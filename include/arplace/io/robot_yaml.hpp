#pragma once
/// @file robot_yaml.hpp
/// Robot files (`robots/*.yaml`): a RobotDescription without code (docs/design.md §8).

#include "arplace/robot/robot.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace arplace::io {

/// @throws arplace::InvalidInput naming source, field and problem
RobotDescription parseRobot(std::string_view yaml, std::string_view source);
RobotDescription loadRobot(const std::filesystem::path& path);

/// The robot's arm of `side`. @throws InvalidInput (source `robotFile`, field "arms") "the robot
/// has no <side> arm"
const ArmDescription& requireArm(const RobotDescription& robot, Arm side, std::string_view robotFile);

/// `arplace robot info --json` (docs/design.md §9): {"name", "base_link", "base": {"radius",
/// "height"}, "arms": [{"name", "side", "tip_link", "dof", "joints": [names], "limits": [[lower,
/// upper], ...] (null for a continuous joint), "reach"}]}, each arm as its kinematic chain
/// (chainFromDh for DH arms; "reach" is chainReach [m]).
std::string robotInfoJson(const RobotDescription& robot);

}  // namespace arplace::io
