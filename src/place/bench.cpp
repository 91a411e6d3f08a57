#include "arplace/place/benchmark.hpp"

#include "arplace/error.hpp"
#include "arplace/grid/convolve.hpp"
#include "arplace/grid/rasterize.hpp"
#include "arplace/grid/resample.hpp"
#include "arplace/gsm/synthetic.hpp"
#include "arplace/place/sampling.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>

namespace arplace {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

void makeFig412Case(double resolution, int samples, Fig412Case& out) {
  out.model = syntheticB21rModel("side");
  out.worldFromRfs = Pose2{1.0, 1.0, kPi / 6.0};
  EdgeProblem& p = out.problem;
  p = EdgeProblem{};
  p.model = &out.model;
  p.object.rfs.frame = out.worldFromRfs;
  p.object.dx = 0.2;
  p.object.dpsi = -kPi / 2.0;
  p.object.covariance = Vector3(0.02 * 0.02, 0.02 * 0.02, 0.3 * 0.3).asDiagonal();
  p.robot.covariance = Matrix2::Identity() * (0.03 * 0.03);
  p.samples = samples;
  p.seed = 42;
  p.resolution = resolution;
  // 2 m x 2 m around the region where the robot stands (about 0.6 m in front of the edge).
  const Vector2 centre = out.worldFromRfs.transformPoint(Vector2(-0.6, 0.0));
  out.world = GridGeometry::covering(centre.x() - 1.0, centre.y() - 1.0, centre.x() + 1.0 - 1e-9,
                                     centre.y() + 1.0 - 1e-9, resolution);
}

void computeNaiveReference(const Fig412Case& c, Grid& out, NaiveTimings* timings) {
  const auto overallStart = Clock::now();
  NaiveTimings t;
  const EdgeProblem& p = c.problem;
  // 1. Reconstruct, with the same sampling as EdgeArplace (same seed, same stream).
  auto start = Clock::now();
  std::vector<std::vector<Vector2>> polygons;
  std::vector<Vector2> offsets;
  Eigen::LLT<Matrix3> llt(p.object.covariance);
  const Matrix3 factor = llt.matrixL();
  Random rng(p.seed);
  for (int i = 0; i < p.samples; ++i) {
    const Vector3 z(rng.normal(), rng.normal(), rng.normal());
    const Vector3 s = Vector3(p.object.dx, 0.0, p.object.dpsi) + factor * z;
    rng.uniform();
    std::optional<Polygon> poly = p.model->reconstruct(s.x(), s.z());
    if (!poly) continue;
    // Into the world frame: the naive method grids the world directly.
    for (Vector2& v : *poly) v = c.worldFromRfs.transformPoint(Vector2(v.x(), v.y() + s.y()));
    polygons.push_back(std::move(*poly));
    offsets.emplace_back(0.0, 0.0);
  }
  t.reconstruct = msSince(start);
  // 2. Every cell against every boundary.
  start = Clock::now();
  Grid coverage(c.world);
  coverageNaive(polygons, offsets, coverage, 1.0f / static_cast<float>(p.samples));
  t.sum = msSince(start);
  // 3. Kernel in world axes.
  start = Clock::now();
  const Matrix2 rot = c.worldFromRfs.rotation();
  const Kernel kernel = gaussianKernel(rot * p.robot.covariance * rot.transpose(), p.resolution);
  t.kernel = msSince(start);
  // 4. Direct 2-D conditioning over the whole area.
  start = Clock::now();
  out.reset(c.world, 0.0f);
  const int w = c.world.width, h = c.world.height;
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix) {
      double acc = 0.0;
      for (int dy = -kernel.radiusY; dy <= kernel.radiusY; ++dy)
        for (int dx = -kernel.radiusX; dx <= kernel.radiusX; ++dx) {
          const int x = ix + dx, y = iy + dy;
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          acc += static_cast<double>(kernel.at(dx, dy)) * coverage.at(x, y);
        }
      out.at(ix, iy) = static_cast<float>(acc);
    }
  t.condition = msSince(start);
  t.overall = msSince(overallStart);
  if (timings) *timings = t;
}

double percentile(std::vector<double>& values, double p) {
  ARPLACE_REQUIRE(!values.empty(), "percentile of an empty sample");
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

std::vector<BenchmarkRow> runFig412Benchmark(const std::vector<double>& resolutions, int samples, int runs) {
  ARPLACE_REQUIRE(runs >= 1, "at least one run");
  std::vector<BenchmarkRow> rows;
  for (const double resolution : resolutions) {
    Fig412Case c;
    makeFig412Case(resolution, samples, c);
    EdgeArplace engine;
    Grid world(c.world), naive;
    const char* steps[] = {"reconstruct", "sum", "kernel", "condition", "resample", "overall"};
    std::vector<double> times[6], naiveTimes;
    // Warm-up: allocates the buffers once (the steady state does not allocate).
    engine.compute(c.problem);
    resampleInto(engine.probability(), c.worldFromRfs, world);
    computeNaiveReference(c, naive);
    for (int run = 0; run < runs; ++run) {
      EdgeTimings t;
      const auto start = Clock::now();
      const Grid& rfs = engine.compute(c.problem, &t);
      const auto resampleStart = Clock::now();
      resampleInto(rfs, c.worldFromRfs, world);
      const double resample = msSince(resampleStart);
      const double overall = msSince(start);
      const double values[6] = {t.reconstruct, t.sum, t.kernel, t.condition, resample, overall};
      for (int s = 0; s < 6; ++s) times[s].push_back(values[s]);
      NaiveTimings nt;
      computeNaiveReference(c, naive, &nt);
      naiveTimes.push_back(nt.overall);
    }
    const double naiveMedian = percentile(naiveTimes, 50.0);
    for (int s = 0; s < 6; ++s) {
      BenchmarkRow row;
      row.caseName = "single_edge";
      row.step = steps[s];
      row.resolution = resolution;
      row.samples = samples;
      row.medianMs = percentile(times[s], 50.0);
      row.p10Ms = percentile(times[s], 10.0);
      row.p90Ms = percentile(times[s], 90.0);
      if (row.step == "overall") {
        row.naiveMedianMs = naiveMedian;
        row.speedupVsNaive = naiveMedian / row.medianMs;
      }
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace arplace
