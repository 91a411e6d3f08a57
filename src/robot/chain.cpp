#include "arplace/robot/chain.hpp"

#include "arplace/base/error.hpp"

#include <algorithm>
#include <cmath>

namespace arplace {

Eigen::Isometry3d forwardKinematics(const KinematicChain& chain, const Eigen::VectorXd& q) {
  ARPLACE_REQUIRE(q.size() == static_cast<Eigen::Index>(chain.joints.size()),
                  "forwardKinematics: one value per joint of the chain to '" + chain.tipLink + "'");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < chain.joints.size(); ++i) {
    const ChainJoint& j = chain.joints[i];
    const double v = q(static_cast<Eigen::Index>(i));
    t = t * j.origin;
    if (j.type == JointType::Revolute)
      t = t * Eigen::AngleAxisd(v, j.axis);
    else
      t = t * Eigen::Translation3d(v * j.axis);
  }
  return t * chain.tip;
}

double chainReach(const KinematicChain& chain) {
  double reach = chain.tip.translation().norm();
  for (std::size_t i = 0; i < chain.joints.size(); ++i) {
    const ChainJoint& j = chain.joints[i];
    if (i > 0) reach += j.origin.translation().norm();
    if (j.type == JointType::Prismatic) reach += std::max(std::abs(j.lower), std::abs(j.upper));
  }
  return reach;
}

KinematicChain chainFromDh(const ArmDescription& arm) {
  KinematicChain chain;
  chain.baseLink = "base_link";
  chain.tipLink = arm.name + "_tool";
  // The fixed part of DH row i, after its joint's rotation: Rz(home) Tz(d) Tx(a) Rx(alpha).
  const auto fixedPart = [](const DhJoint& j) -> Eigen::Isometry3d {
    return Eigen::Isometry3d(Eigen::AngleAxisd(j.home, Eigen::Vector3d::UnitZ()) *
                             Eigen::Translation3d(j.a, 0.0, j.d) *
                             Eigen::AngleAxisd(j.alpha, Eigen::Vector3d::UnitX()));
  };
  Eigen::Isometry3d before = arm.mount;
  for (std::size_t i = 0; i < arm.joints.size(); ++i) {
    const DhJoint& dh = arm.joints[i];
    ChainJoint j;
    j.name = arm.name + "_joint" + std::to_string(i + 1);
    j.origin = before;
    j.lower = dh.minAngle;
    j.upper = dh.maxAngle;
    chain.joints.push_back(j);
    before = fixedPart(dh);
  }
  chain.tip = before * Eigen::Translation3d(0.0, 0.0, arm.gripper.toolOffset);
  return chain;
}

}  // namespace arplace
