#include "arplace/geometry/detection.hpp"

#include "arplace/base/error.hpp"
#include "arplace/geometry/covariance.hpp"

#include <cmath>
#include <sstream>

namespace arplace {
namespace {

constexpr const char* kSource = "detection";

// The full nonlinear chain W <- O as a 6-D pose.
Pose6 chainPose(const Pose2& robot, const CameraChain& chain, const Pose6& cameraToObject) {
  Pose6 robot6 = Pose6::Zero();
  robot6 << robot.x, robot.y, 0.0, 0.0, 0.0, robot.yaw;
  return fromIsometry(toIsometry(robot6) * chain.robotToPanTilt * chain.panTiltToCamera * toIsometry(cameraToObject));
}

// (a - b) with the three angle components normalised to (-pi, pi].
Pose6 poseDifference(const Pose6& a, const Pose6& b) {
  Pose6 d = a - b;
  for (int i = 3; i < 6; ++i) d(i) = normalizeAngle(d(i));
  return d;
}

void requireFinite(bool finite, const char* field) {
  if (!finite) throw InvalidInput(kSource, field, "contains a non-finite number");
}

}  // namespace

CameraChain PanTiltCamera::chainAt(double pan, double tilt) const {
  Eigen::Isometry3d head = Eigen::Isometry3d::Identity();
  head.linear() = (Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  CameraChain chain;
  chain.robotToPanTilt = robotToPanTilt;
  chain.panTiltToCamera = head * headToCamera;
  return chain;
}

Eigen::Isometry3d toIsometry(const Pose6& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(pose(5), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pose(4), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pose(3), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = pose.head<3>();
  return t;
}

Pose6 fromIsometry(const Eigen::Isometry3d& transform) {
  const Eigen::Matrix3d r = transform.linear();
  Pose6 out;
  out.head<3>() = transform.translation();
  // R = Rz(yaw) Ry(pitch) Rx(roll): r(2,0) = -sin(pitch), r(1,0)/r(0,0) = tan(yaw), r(2,1)/r(2,2) = tan(roll).
  const double cosPitch = std::hypot(r(0, 0), r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cosPitch);
  double roll = 0.0, yaw = 0.0;
  if (cosPitch > 1e-12) {
    roll = std::atan2(r(2, 1), r(2, 2));
    yaw = std::atan2(r(1, 0), r(0, 0));
  } else {
    // Gimbal lock: only yaw -/+ roll is defined; put it all into yaw.
    yaw = std::atan2(-r(0, 1), r(1, 1));
  }
  out(3) = normalizeAngle(roll);
  out(4) = pitch;
  out(5) = normalizeAngle(yaw);
  return out;
}

Pose2 WorldDetection::planarPose() const { return Pose2{pose(0), pose(1), pose(5)}; }

Matrix3 WorldDetection::planarCovariance() const {
  constexpr int idx[3] = {0, 1, 5};
  Matrix3 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = covariance(idx[i], idx[j]);
  return out;
}

WorldDetection detectionToWorld(const Pose2& robot, const Matrix3& robotCovariance, const CameraChain& chain,
                                const Pose6& cameraToObject, const Matrix6& detectionCovariance) {
  requireFinite(robot.isFinite(), "robot_pose");
  requireFinite(cameraToObject.allFinite(), "detection_pose");
  requireFinite(chain.robotToPanTilt.matrix().allFinite(), "robot_to_pan_tilt");
  requireFinite(chain.panTiltToCamera.matrix().allFinite(), "pan_tilt_to_camera");
  checkCovariance(robotCovariance, kSource, "robot_covariance");
  checkCovariance(detectionCovariance, kSource, "detection_covariance");

  WorldDetection out;
  out.pose = chainPose(robot, chain, cameraToObject);

  // Jacobians of the world pose by central differences on the exact chain. The chain is smooth away
  // from pitch = +-pi/2 (where roll and yaw are not defined), so the truncation error is O(h^2) and the
  // round-off O(eps / h); h = 1e-6 keeps both near 1e-10 for poses of a few metres.
  constexpr double h = 1e-6;
  Eigen::Matrix<double, 6, 3> jr;
  for (int k = 0; k < 3; ++k) {
    Pose2 plus = robot, minus = robot;
    double* pp = k == 0 ? &plus.x : k == 1 ? &plus.y : &plus.yaw;
    double* pm = k == 0 ? &minus.x : k == 1 ? &minus.y : &minus.yaw;
    *pp += h;
    *pm -= h;
    jr.col(k) = poseDifference(chainPose(plus, chain, cameraToObject), chainPose(minus, chain, cameraToObject)) /
                (2.0 * h);
  }
  Matrix6 jo;
  for (int k = 0; k < 6; ++k) {
    Pose6 plus = cameraToObject, minus = cameraToObject;
    plus(k) += h;
    minus(k) -= h;
    jo.col(k) = poseDifference(chainPose(robot, chain, plus), chainPose(robot, chain, minus)) / (2.0 * h);
  }
  const Matrix6 sigma = jr * robotCovariance * jr.transpose() + jo * detectionCovariance * jo.transpose();
  out.covariance = 0.5 * (sigma + sigma.transpose());
  if (!out.covariance.allFinite()) {
    std::ostringstream os;
    os << "propagated covariance is not finite (detection pose near pitch = +-pi/2?)";
    throw InvalidInput(kSource, "detection_pose", os.str());
  }
  return out;
}

}  // namespace arplace
