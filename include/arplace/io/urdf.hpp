#pragma once
/// @file urdf.hpp
/// Kinematic chains from URDF robot descriptions (docs/design.md §9), parsed with urdfdom. The
/// chain from a base link to a tip link: every revolute, continuous and prismatic joint on the way
/// is a degree of freedom (in the order from base to tip), fixed joints are folded into the next
/// joint's origin or into the tip, and a movable joint named in `fixed` is held at its value and
/// folded in the same way.
///
/// Refused with InvalidInput naming the file and the link or joint: XML that urdfdom cannot read
/// (with urdfdom's own messages), an unknown base or tip link, a tip that is not below the base,
/// a floating or planar joint on the chain, a mimic joint on the chain that is not fixed (mimic
/// joints are not supported), a joint with a zero axis or limits that are not finite or not
/// ordered, a value in `fixed` for a joint that is not on the chain or outside its limits, more
/// than kMaxChainJoints degrees of freedom.

#include "arplace/robot/chain.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

namespace arplace::io {

/// The most degrees of freedom a chain may have (a PR2 arm with its torso has 8).
inline constexpr int kMaxChainJoints = 64;

/// The chain from `baseLink` to `tipLink` of the URDF text `xml`; `source` names it in errors.
/// @throws InvalidInput as the file comment says
KinematicChain parseUrdfChain(std::string_view xml, std::string_view source, const std::string& baseLink,
                              const std::string& tipLink, const std::map<std::string, double>& fixed = {});

/// parseUrdfChain of a file (readFile's limits).
KinematicChain loadUrdfChain(const std::filesystem::path& path, const std::string& baseLink,
                             const std::string& tipLink, const std::map<std::string, double>& fixed = {});

/// A URDF of a robot described by DH arms (version-1 robot files): the base link with the base's
/// cylinder as collision geometry, and per arm its chainFromDh as revolute joints
/// "<arm>_joint1".. between links "<arm>_link1".., and a fixed joint to the tool link
/// "<arm>_tool". Numbers in their shortest round-trip form, so parseUrdfChain gives back the chains
/// to rounding (robots/b21r.urdf is this of robots/b21r.yaml, tools/make_b21r_urdf.cpp).
std::string robotToUrdf(const RobotDescription& robot);

}  // namespace arplace::io
