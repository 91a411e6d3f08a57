#include "arplace/place/edge_arplace.hpp"

#include "arplace/base/clock.hpp"
#include "arplace/base/error.hpp"
#include "arplace/base/random.hpp"
#include "arplace/geometry/pose.hpp"
#include "arplace/grid/resample.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace arplace {
namespace {

// L with L L^T = cov for a PSD matrix (3x3 or 2x2), without heap allocation.
template <class M>
M psdFactor(const M& cov) {
  Eigen::LLT<M> llt(cov);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  Eigen::SelfAdjointEigenSolver<M> solver(cov);
  return solver.eigenvectors() * solver.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

}  // namespace

const Grid& EdgeArplace::compute(const EdgeProblem& problem, EdgeTimings* timings) {
  ARPLACE_REQUIRE(problem.model != nullptr, "an edge problem needs a model");
  ARPLACE_REQUIRE(problem.samples >= 1, "at least one object sample");
  ARPLACE_REQUIRE(problem.resolution > 0.0, "positive resolution");
  const GeneralizedSuccessModel& model = *problem.model;
  EdgeTimings local;
  EdgeTimings& t = timings ? *timings : local;
  t = EdgeTimings{};

  // Left arm from a right-arm model (or vice versa): solve the mirrored problem, mirror the grid
  // back (dissertation 5.4). Mirroring across the RFS x-axis maps dy -> -dy and dpsi -> -dpsi.
  const double sign = problem.mirror ? -1.0 : 1.0;
  const Eigen::DiagonalMatrix<double, 3> m3(1.0, sign, sign);
  const Eigen::DiagonalMatrix<double, 2> m2(1.0, sign);
  const Matrix3 objectCov = m3 * problem.object.covariance * m3;
  const double meanDpsi = sign * problem.object.dpsi;

  // 3. The robot localisation kernel, in the edge's axes (built first: its reach sizes the grid).
  auto start = Clock::now();
  if (problem.robot.useParticles()) {
    mirroredOffsets_.assign(problem.robot.particleOffsets.begin(), problem.robot.particleOffsets.end());
    for (Vector2& o : mirroredOffsets_) o.y() *= sign;
    particleKernelInto(kernel_, mirroredOffsets_, problem.robot.particleWeights, problem.resolution);
  } else {
    gaussianKernelInto(kernel_, m2 * problem.robot.covariance * m2, problem.resolution);
  }
  t.kernel = msSince(start);

  // 1. Sample object poses and reconstruct a boundary for each (4.2.2.2).
  start = Clock::now();
  const int n = problem.samples;
  if (static_cast<int>(boundaries_.size()) < n) boundaries_.resize(static_cast<std::size_t>(n));
  Matrix3 yawFree = objectCov;
  if (!problem.object.yawKnown) {
    yawFree.row(2).setZero();
    yawFree.col(2).setZero();
  }
  const Matrix3 factor = psdFactor(yawFree);
  const Vector3 mean(problem.object.dx, 0.0, meanDpsi);
  Random rng(problem.seed);
  // The edge's and the base's yaw uncertainty draw from a stream of their own, so that without
  // them every sample is what it was.
  const Matrix2 edgeCov = m2 * problem.edgeCovariance * m2;
  const bool edgeUncertain = edgeCov.cwiseAbs().maxCoeff() > 0.0;
  const Matrix2 edgeFactor = psdFactor(edgeCov);
  const double yawSigma = std::sqrt(std::max(problem.robotYawVariance, 0.0));
  Random extra(problem.seed ^ 0x6a09e667f3bcc909ULL);
  validCount_ = 0;
  double minX = std::numeric_limits<double>::infinity(), maxX = -minX, maxAbsY = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vector3 z(rng.normal(), rng.normal(), rng.normal());
    Vector3 s = mean + factor * z;
    const double u = rng.uniform();  // drawn always, so the stream does not depend on yawKnown
    if (!problem.object.yawKnown) s.z() = kPi - 2.0 * kPi * u;  // uniform over (-pi, pi]
    Vector2 edgeShift = Vector2::Zero();
    if (edgeUncertain) {
      const double z1 = extra.normal();
      edgeShift = edgeFactor * Vector2(z1, extra.normal());
    }
    const double yawError = yawSigma > 0.0 ? yawSigma * extra.normal() : 0.0;
    Polygon& poly = boundaries_[static_cast<std::size_t>(validCount_)];
    if (!model.reconstruct(s.x() - edgeShift.x(), s.z() - yawError, poly, ws_)) continue;
    const Vector2 object(s.x(), s.y());
    const double c = std::cos(yawError), sn = std::sin(yawError);
    for (Vector2& v : poly) {
      // The sample's RFS is the mean's shifted along the edge by its dy, and by the edge's offset
      // across it; then turned by the yaw error about the object.
      v.x() += edgeShift.x();
      v.y() += s.y();
      if (yawError != 0.0) {
        const Vector2 d = v - object;
        v = object + Vector2(c * d.x() - sn * d.y(), sn * d.x() + c * d.y());
      }
      minX = std::min(minX, v.x());
      maxX = std::max(maxX, v.x());
      maxAbsY = std::max(maxAbsY, std::abs(v.y()));
    }
    ++validCount_;
  }
  t.reconstruct = msSince(start);

  if (validCount_ == 0) {
    coverage_.reset(GridGeometry{Vector2::Zero(), problem.resolution, 0, 0});
    conditioned_.reset(coverage_.geometry());
    return conditioned_;
  }

  // 2. Count, per cell, the boundaries that contain its centre; divide by N (all samples: a sample
  // without boundary is a failure everywhere).
  start = Clock::now();
  const double r = problem.resolution;
  const double marginX = (kernel_.radiusX + 1) * r, marginY = (kernel_.radiusY + 1) * r;
  const double halfY = maxAbsY + marginY;  // symmetric about dy = 0 so that mirroring is exact
  const GridGeometry geometry = GridGeometry::covering(minX - marginX, -halfY, maxX + marginX, halfY, r);
  counter_.reset(geometry);
  for (int i = 0; i < validCount_; ++i) counter_.addPolygon(boundaries_[static_cast<std::size_t>(i)]);
  counter_.writeTo(coverage_, 1.0f / static_cast<float>(n));
  t.sum = msSince(start);

  // 4. Condition with the localisation uncertainty (4.2.2.3).
  start = Clock::now();
  convolve(coverage_, kernel_, conditioned_, scratch_);
  if (problem.mirror) {
    mirrorGridY(conditioned_, mirrored_);
    std::swap(conditioned_, mirrored_);
    mirrorGridY(coverage_, mirrored_);
    std::swap(coverage_, mirrored_);
    for (int i = 0; i < validCount_; ++i) {
      Polygon& poly = boundaries_[static_cast<std::size_t>(i)];
      std::reverse(poly.begin(), poly.end());
      for (Vector2& v : poly) v.y() = -v.y();
    }
  }
  t.condition = msSince(start);
  return conditioned_;
}

}  // namespace arplace
