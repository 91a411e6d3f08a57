#pragma once
/// @file chain.hpp
/// A serial kinematic chain as a URDF describes one (docs/design.md §9): from a base link to a tip
/// link, each degree of freedom a revolute or prismatic joint with its fixed origin, axis and
/// limits; fixed joints between them are folded into the next origin (or into the tip). The DH
/// arms of version-1 robot files are chains too (chainFromDh), so that both kinds of robot files
/// reach the same kinematics. Core library: no I/O (io/urdf.hpp reads URDF files).

#include "arplace/robot/robot.hpp"

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace arplace {

enum class JointType { Revolute, Prismatic };

/// One degree of freedom: the frame of the joint is `origin` in its parent's frame (the previous
/// joint's frame, or the chain's base link for the first), moved by q about (or along) `axis`.
struct ChainJoint {
  std::string name;
  JointType type = JointType::Revolute;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< parent frame <- joint frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();            ///< unit vector in the joint frame
  double lower = -kPi;       ///< [rad] or [m]; -infinity for a continuous joint
  double upper = kPi;        ///< [rad] or [m]; +infinity for a continuous joint
  bool continuous = false;   ///< a revolute joint without limits
};

struct KinematicChain {
  std::string baseLink;  ///< the frame the chain starts in
  std::string tipLink;   ///< the frame it ends in
  std::vector<ChainJoint> joints;
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();  ///< last joint frame <- tip link frame
};

/// Base link <- tip link for joint values q (one per joint, [rad] or [m]).
/// @throws PreconditionError if q has the wrong size
Eigen::Isometry3d forwardKinematics(const KinematicChain& chain, const Eigen::VectorXd& q);

/// An upper bound of the distance from the first joint's frame to the tip over every joint value
/// [m]: the lengths of the links after the first joint's origin, prismatic joints at the largest
/// magnitude of their limits (triangle inequality; a joint's travel is not bounded by angles).
double chainReach(const KinematicChain& chain);

/// A DH arm as a chain from the robot's base frame to its tool frame ("base_link" to
/// "<arm>_tool"): joint i turns about z of the frame the previous DH row ends in (the mount for
/// the first), with the arm's limits relative to home; forwardKinematics of both agree.
KinematicChain chainFromDh(const ArmDescription& arm);

}  // namespace arplace
