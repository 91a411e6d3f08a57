#pragma once
/// @file edge_arplace.hpp
/// Algorithm 2 of the dissertation for one model and one table edge, in that edge's relative
/// feature space: sample object poses, reconstruct a boundary per sample, shift it by the sampled
/// dy, count coverage, divide by N (p_S, 4.2.2.2), and condition with the robot's localisation
/// uncertainty (4.2.2.3).

#include "arplace/geometry/table.hpp"
#include "arplace/grid/convolve.hpp"
#include "arplace/grid/grid.hpp"
#include "arplace/grid/rasterize.hpp"
#include "arplace/gsm/model.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace arplace {

/// The robot's localisation uncertainty expressed in an edge's axes (dx, dy).
struct RfsLocalization {
  Matrix2 covariance = Matrix2::Zero();   ///< [m^2]
  std::vector<Vector2> particleOffsets;   ///< particle - mean, when a particle set is used [m]
  std::vector<double> particleWeights;
  bool useParticles() const { return !particleOffsets.empty(); }
};

/// One edge problem.
struct EdgeProblem {
  const GeneralizedSuccessModel* model = nullptr;
  /// Compute for the opposite arm of `model` by mirroring the problem across the RFS x-axis,
  /// computing, and mirroring the grid back (dissertation 5.4).
  bool mirror = false;
  ObjectInRfs object;          ///< mean and covariance of (dx, dy, dpsi) in the edge's axes
  RfsLocalization robot;
  /// Uncertainty of the edge itself: its table's (x, y) pose covariance in the edge's axes [m^2].
  /// Each object sample then draws an offset of the edge: the object's distance to the edge
  /// changes by minus it, and the sample's boundary, which the grasp ties to the edge, moves by it.
  Matrix2 edgeCovariance = Matrix2::Zero();
  /// Variance of the base's yaw [rad^2] (the robot covariance's yaw). Each object sample then
  /// draws a yaw error e of the base facing the edge: the object's yaw relative to the base
  /// becomes dpsi - e, and the sample's boundary turns by e about the object (a base turned by e
  /// sees the object where a straight one at the turned place would).
  double robotYawVariance = 0.0;
  int samples = 100;           ///< Monte-Carlo samples of the object pose
  std::uint64_t seed = 1;
  double resolution = 0.05;    ///< [m]
};

/// Wall-clock time of each step of Fig. 4.12 [ms].
struct EdgeTimings {
  double reconstruct = 0.0;   ///< 1. reconstruct classification boundaries
  double sum = 0.0;           ///< 2. sum over classification boundaries
  double kernel = 0.0;        ///< 3. robot localisation kernel
  double condition = 0.0;     ///< 4. conditioning (convolution)
};

/// Computes edge ARPlaces; holds all buffers, so repeated queries of the same size do not allocate.
class EdgeArplace {
 public:
  /// Runs Algorithm 2. The result grid lives in the edge's RFS: its lattice has cell corners on
  /// dx = 0 and is symmetric about dy = 0; it covers every sampled boundary plus the kernel's reach,
  /// or is empty (0 x 0) when no sample has a boundary.
  /// @throws PreconditionError if problem.model is null or samples < 1
  const Grid& compute(const EdgeProblem& problem, EdgeTimings* timings = nullptr);

  /// The last result.
  const Grid& probability() const { return conditioned_; }
  /// p_S before conditioning.
  const Grid& objectOnly() const { return coverage_; }
  /// Boundaries of the last run's samples that had one, already shifted by their dy [RFS, m].
  std::span<const Polygon> boundaries() const { return std::span<const Polygon>(boundaries_.data(), validCount_); }
  int validBoundaryCount() const { return validCount_; }

 private:
  std::vector<Polygon> boundaries_;
  int validCount_ = 0;
  ReconstructionWorkspace ws_;
  CoverageCounter counter_;
  Grid coverage_;
  Grid conditioned_;
  Grid scratch_;
  Grid mirrored_;
  Kernel kernel_;
  std::vector<Vector2> mirroredOffsets_;
};

}  // namespace arplace
