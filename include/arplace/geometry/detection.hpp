#pragma once
/// @file detection.hpp
/// From a camera-frame 6-D object detection to a world pose with a propagated covariance, through
/// the chain W <- R <- PT <- C (dissertation 4.2.1, eq. 4.1).
///
/// The dissertation's eq. 4.4 multiplies the covariance matrices of the chain, which is not how
/// uncertainty propagates. Here the covariance is propagated to first order: with J_R and J_O the
/// Jacobians of the world pose with respect to the robot's (x, y, yaw) and the detection's 6-D pose,
/// Sigma_W = J_R Sigma_R J_R^T + J_O Sigma_C J_O^T (robot and detection independent).

#include "arplace/base/types.hpp"
#include "arplace/geometry/pose.hpp"

#include <Eigen/Geometry>

namespace arplace {

/// A 6-D pose as (x, y, z, roll, pitch, yaw) with R = Rz(yaw) * Ry(pitch) * Rx(roll) [m, rad].
using Pose6 = Vector6;

/// Homogeneous transform of a 6-D pose.
Eigen::Isometry3d toIsometry(const Pose6& pose);
/// (x, y, z, roll, pitch, yaw) of a transform; pitch in [-pi/2, pi/2].
Pose6 fromIsometry(const Eigen::Isometry3d& transform);

/// The fixed part of the camera chain and the detection.
struct CameraChain {
  Eigen::Isometry3d robotToPanTilt = Eigen::Isometry3d::Identity();   ///< R <- PT (fixed)
  Eigen::Isometry3d panTiltToCamera = Eigen::Isometry3d::Identity();  ///< PT <- C (from the driver)
};

/// A camera on a pan-tilt unit (dissertation 4.2.1, Fig. 4.3): the unit's base fixed on the robot,
/// its head turned by the pan (about the base's z) and then the tilt (about the panned y), the
/// camera fixed on the head.
struct PanTiltCamera {
  Eigen::Isometry3d robotToPanTilt = Eigen::Isometry3d::Identity();  ///< R <- PT, the unit's base
  Eigen::Isometry3d headToCamera = Eigen::Isometry3d::Identity();    ///< PT head <- C
  /// The chain at a pan and tilt [rad]: PT <- C = Rz(pan) Ry(tilt) headToCamera.
  CameraChain chainAt(double pan, double tilt) const;
};

/// An object pose in the world with its first-order covariance.
struct WorldDetection {
  Pose6 pose;            ///< W <- O as (x, y, z, roll, pitch, yaw)
  Matrix6 covariance;    ///< of `pose`
  /// The planar part: (x, y, yaw) and its 3x3 covariance block (rows/cols x, y, yaw).
  Pose2 planarPose() const;
  Matrix3 planarCovariance() const;
};

/// W <- O = W <- R * R <- PT * PT <- C * C <- O, covariance propagated to first order from the
/// robot's planar pose covariance (3x3 of x, y, yaw) and the detection's 6x6 covariance.
/// @throws InvalidInput if a covariance is not finite, symmetric and positive semi-definite
WorldDetection detectionToWorld(const Pose2& robot, const Matrix3& robotCovariance,
                                const CameraChain& chain, const Pose6& cameraToObject,
                                const Matrix6& detectionCovariance);

}  // namespace arplace
