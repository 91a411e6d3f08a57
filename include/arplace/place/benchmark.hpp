#pragma once
/// @file benchmark.hpp
/// The runtime measurement of the dissertation's Fig. 4.12, shared by `arplace bench` and the
/// Google Benchmark suite: one edge, 100 object samples, a 2 m x 2 m area, per-step timings, and a
/// naive reference of the dissertation's method measured on the same inputs in the same run.

#include "arplace/geometry/pose.hpp"
#include "arplace/grid/grid.hpp"
#include "arplace/gsm/model.hpp"
#include "arplace/place/catalog.hpp"
#include "arplace/place/edge_arplace.hpp"
#include "arplace/place/scene.hpp"

#include <optional>
#include <string>
#include <vector>

namespace arplace {

/// Inputs of the Fig. 4.11/4.12 case: the shipped synthetic side-grasp model, a cup at
/// dx_obj = 0.2 m, dpsi_obj = -pi/2 with sigma_dx = sigma_dy = 0.02 m, sigma_dpsi = 0.3 rad; robot
/// sigma 0.03 m; a 2 m x 2 m world area around the place (RFS frame = world frame rotated by 30 deg).
struct Fig412Case {
  GeneralizedSuccessModel model;
  EdgeProblem problem;   ///< problem.model points into `model`: do not copy a Fig412Case
  GridGeometry world;    ///< the 2 m x 2 m area
  Pose2 worldFromRfs;
  Fig412Case() = default;
  Fig412Case(const Fig412Case&) = delete;
  Fig412Case& operator=(const Fig412Case&) = delete;
};

/// Fills `out` for a cell size [m] and sample count, with `model` (copied) instead of the
/// synthetic side-grasp model when given (e.g. the shipped learned models/side_right.gsm.json).
void makeFig412Case(double resolution, int samples, Fig412Case& out, const GeneralizedSuccessModel* model = nullptr);

/// The dissertation's method as its Matlab code did it, as the speed-up reference: sample and
/// reconstruct the boundaries, test every cell of the 2 m x 2 m world area against every boundary
/// (point in polygon), and condition by a direct 2-D sum over the kernel. Writes the world grid.
struct NaiveTimings {
  double reconstruct = 0.0, sum = 0.0, kernel = 0.0, condition = 0.0, overall = 0.0;  ///< [ms]
};
void computeNaiveReference(const Fig412Case& c, Grid& out, NaiveTimings* timings = nullptr);

/// One row of the benchmark table (DESIGN.md §6 `bench --json`).
struct BenchmarkRow {
  std::string caseName;
  std::string step;
  double resolution = 0.0;
  int samples = 0;
  double medianMs = 0.0;
  double p10Ms = 0.0;
  double p90Ms = 0.0;
  std::optional<double> naiveMedianMs;
  std::optional<double> speedupVsNaive;
  std::optional<double> dissertationMs;  ///< the dissertation's figure for the same step, when it has one
  std::string dissertationNote;          ///< where that figure comes from and how it differs
};

/// Runs the single-edge case `runs` times at each resolution (after one warm-up run) and returns
/// rows for the steps reconstruct, sum, kernel, condition, resample and overall; the overall rows
/// carry the naive reference's median and the speed-up, measured interleaved in the same run, and
/// every row the dissertation's Fig. 4.12 figure for its step (resample has none).
/// With `model`, the case uses that model and its rows are named `caseName` (for example
/// "single_edge_shipped" for the learned side model); default: the synthetic model, "single_edge".
std::vector<BenchmarkRow> runFig412Benchmark(const std::vector<double>& resolutions, int samples, int runs,
                                             const GeneralizedSuccessModel* model = nullptr,
                                             const std::string& caseName = "single_edge");

/// The kitchen of the refinement benchmarks (cf. dissertation Fig. 5.9, 5.11): a 6 m x 5 m room at
/// 5 cm with ten pieces of furniture (the kitchen table, two counters, a TV table, a cupboard, a
/// fridge and four chairs), most with uncertain poses (sigma 0.04-0.2 m); objects "cup1" (one type,
/// known yaw), "obj2" (cup 0.45 / glass 0.55, unknown yaw, sigma 0.12 m) and the two cups "cupA",
/// "cupB" of Fig. 5.13 0.15 m apart at the table's west edge, handles outward; both arms.
Scene makeBenchKitchen();
/// The shipped synthetic side and top models for the right arm (the left arm mirrored), robot radius
/// 0.25 m, types cup -> side, glass -> top.
ModelCatalog makeBenchCatalog();

/// Runs the refinement cases `runs` times each (after one warm-up run): "obstacles_kitchen" (the
/// obstacle grid of makeBenchKitchen: steps rasterize, kernel, condition, merge, overall),
/// "query_one_object" (obj2: two types, two arms, four edges, obstacles; per-step and overall),
/// "query_two_objects" (cupA + cupB, eq. 5.4) and "repeller" (one failure on the kitchen grid).
/// Every case has an "overall" row; none carries a naive reference. `dissertationMs` is set where the
/// dissertation reports a figure (Fig. 5.12 'big': 135.5 ms with 100 pose samples; 5.3: 89 ms for a
/// four-edge ARPlace; 5.8: 0.42 ms for the repeller).
std::vector<BenchmarkRow> runRefinementBenchmark(int runs);

/// Median and the p-th percentile (nearest rank) of a sample; the input is sorted in place.
double percentile(std::vector<double>& values, double p);

}  // namespace arplace
