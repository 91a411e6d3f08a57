#include "arplace/place/benchmark.hpp"

#include "arplace/error.hpp"
#include "arplace/grid/convolve.hpp"
#include "arplace/grid/rasterize.hpp"
#include "arplace/grid/resample.hpp"
#include "arplace/gsm/synthetic.hpp"
#include "arplace/place/obstacles.hpp"
#include "arplace/place/report.hpp"
#include "arplace/place/sampling.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <map>
#include <chrono>
#include <cmath>

namespace arplace {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

void makeFig412Case(double resolution, int samples, Fig412Case& out, const GeneralizedSuccessModel* model) {
  out.model = model != nullptr ? *model : syntheticB21rModel("side");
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

std::vector<BenchmarkRow> runFig412Benchmark(const std::vector<double>& resolutions, int samples, int runs,
                                             const GeneralizedSuccessModel* model, const std::string& caseName) {
  ARPLACE_REQUIRE(runs >= 1, "at least one run");
  std::vector<BenchmarkRow> rows;
  for (const double resolution : resolutions) {
    Fig412Case c;
    makeFig412Case(resolution, samples, c, model);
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
    // Fig. 4.12 (Matlab, mean of 100 runs) at 5 cm and 2.5 cm; resample has no counterpart there.
    const bool fine = resolution < 0.0375;
    const double fig412[6] = {fine ? 2.2 : 2.1, fine ? 114.2 : 41.1, fine ? 1.0 : 0.6, 0.0, -1.0, fine ? 117.3 : 44.0};
    for (int s = 0; s < 6; ++s) {
      BenchmarkRow row;
      row.caseName = caseName;
      row.step = steps[s];
      row.resolution = resolution;
      row.samples = samples;
      row.medianMs = percentile(times[s], 50.0);
      row.p10Ms = percentile(times[s], 10.0);
      row.p90Ms = percentile(times[s], 90.0);
      if (fig412[s] >= 0.0) {
        row.dissertationMs = fig412[s];
        row.dissertationNote = "Fig. 4.12 (Matlab, mean)";
      }
      if (row.step == "overall") {
        row.naiveMedianMs = naiveMedian;
        row.speedupVsNaive = naiveMedian / row.medianMs;
      }
      rows.push_back(row);
    }
  }
  return rows;
}

Scene makeBenchKitchen() {
  Scene s;
  s.grid.resolution = 0.05;
  s.grid.bounds = std::array<double, 4>{0.0, 0.0, 6.0, 5.0};
  s.samples = {100, 1};
  s.robot.pose = Pose2{4.5, 3.9, -kPi / 2};
  s.robot.covariance = Vector3(0.0016, 0.0016, 0.0).asDiagonal();
  Table table = Table::rectangle("kitchen_table", Pose2{3.1, 1.7, kPi / 2}, 1.2, 0.8);
  table.covariance = Matrix2::Identity() * 0.01;  // Fig. 5.11: sigma 0.1 m
  s.tables.push_back(table);
  const auto obstacle = [&](const char* name, double x, double y, double yaw, double l, double w, double sigma) {
    Obstacle o{name, Pose2{x, y, yaw}, l, w, std::nullopt};
    if (sigma > 0.0) o.covariance = Matrix2::Identity() * (sigma * sigma);
    s.obstacles.push_back(o);
  };
  obstacle("table_chair", 2.3, 1.1, 0.0, 0.45, 0.45, 0.04);
  obstacle("table_chair_2", 3.95, 2.3, 0.3, 0.45, 0.45, 0.04);
  obstacle("worktable", 3.0, 0.3, 0.0, 3.0, 0.6, 0.0);
  obstacle("counter", 5.7, 2.4, kPi / 2, 2.6, 0.6, 0.0);
  obstacle("tv_table", 1.1, 3.9, 0.0, 1.0, 0.6, 0.04);
  obstacle("tv_chair_1", 0.35, 3.9, 0.0, 0.45, 0.45, 0.04);
  obstacle("tv_chair_2", 1.9, 3.9, 0.2, 0.45, 0.45, 0.2);  // Fig. 5.11: sigma 0.2 m
  obstacle("cupboard", 0.3, 1.6, 0.0, 0.5, 1.0, 0.02);
  obstacle("fridge", 5.55, 4.55, 0.0, 0.7, 0.7, 0.0);
  const auto object = [&](const char* name, double x, double y, std::optional<double> yaw, double sigma,
                          std::vector<std::pair<std::string, double>> types) {
    SceneObject o;
    o.name = name;
    o.table = "kitchen_table";
    o.position = Vector2(x, y);
    o.yaw = yaw;
    o.covariance = Vector3(sigma * sigma, sigma * sigma, yaw ? 0.0225 : 0.0).asDiagonal();
    o.types = std::move(types);
    s.objects.push_back(o);
  };
  object("cup1", 2.90, 1.95, -kPi / 2, 0.03, {{"cup", 1.0}});
  object("obj2", 2.93, 1.50, std::nullopt, 0.12, {{"cup", 0.45}, {"glass", 0.55}});
  // Fig. 5.13 at the west edge (robot facing +x, its right is -y): cupA right, cupB left, handles outward.
  object("cupA", 2.90, 1.80, -2.0 * kPi / 3.0, 0.04, {{"cup", 1.0}});
  object("cupB", 2.90, 1.95, 2.0 * kPi / 3.0, 0.04, {{"cup", 1.0}});
  return s;
}

ModelCatalog makeBenchCatalog() {
  ModelCatalog c;
  c.robotRadius = 0.25;
  c.typeGrasps = {{"cup", {"side"}}, {"glass", {"top"}}};
  c.models["side"][Arm::Right] = syntheticB21rModel("side");
  c.models["top"][Arm::Right] = syntheticB21rModel("top");
  return c;
}

namespace {

BenchmarkRow makeRow(const std::string& caseName, const std::string& step, double resolution, int samples,
                     std::vector<double>& times) {
  BenchmarkRow row;
  row.caseName = caseName;
  row.step = step;
  row.resolution = resolution;
  row.samples = samples;
  row.medianMs = percentile(times, 50.0);
  row.p10Ms = percentile(times, 10.0);
  row.p90Ms = percentile(times, 90.0);
  return row;
}

}  // namespace

std::vector<BenchmarkRow> runRefinementBenchmark(int runs) {
  ARPLACE_REQUIRE(runs >= 1, "at least one run");
  std::vector<BenchmarkRow> rows;
  const Scene scene = makeBenchKitchen();
  const ModelCatalog catalog = makeBenchCatalog();
  const GridGeometry world = sceneGridGeometry(scene);
  const double r = world.resolution;

  // Obstacles: exact convolution, so the sample count column is 0.
  {
    const std::vector<ObstacleShape> shapes = sceneObstacleShapes(scene);
    ObstacleOptions options;
    options.robotRadius = catalog.robotRadius;
    ObstacleGrid grid;
    grid.compute(shapes, world, options);
    std::vector<double> t[5];
    for (int run = 0; run < runs; ++run) {
      ObstacleTimings ot;
      grid.compute(shapes, world, options, &ot);
      const double v[5] = {ot.rasterize, ot.kernel, ot.condition, ot.merge, ot.overall};
      for (int k = 0; k < 5; ++k) t[k].push_back(v[k]);
    }
    const char* steps[5] = {"rasterize", "kernel", "condition", "merge", "overall"};
    for (int k = 0; k < 5; ++k) {
      BenchmarkRow row = makeRow("obstacles_kitchen", steps[k], r, 0, t[k]);
      if (k == 4) {
        row.dissertationMs = 135.5;
        row.dissertationNote = "Fig. 5.12 'big', 100 pose samples per obstacle (ours: exact convolution)";
      }
      rows.push_back(row);
    }
  }

  const auto queryCase = [&](const std::string& caseName, const std::vector<std::string>& objects,
                             std::optional<double> dissertation, const std::string& note) {
    AnswerOptions options;
    options.diagnose = false;
    answerQuery(scene, catalog, objects, world, options);  // warm-up
    const char* steps[] = {"reconstruct", "sum", "kernel", "condition", "resample", "merge", "two_objects", "obstacles"};
    std::map<std::string, std::vector<double>> t;
    std::vector<double> overall;
    for (int run = 0; run < runs; ++run) {
      const auto start = Clock::now();
      const QueryAnswer a = answerQuery(scene, catalog, objects, world, options);
      overall.push_back(msSince(start));
      for (const char* step : steps) {
        const auto it = a.report.timingMs.find(step);
        if (it != a.report.timingMs.end()) t[step].push_back(it->second);
      }
    }
    for (const char* step : steps)
      if (!t[step].empty()) rows.push_back(makeRow(caseName, step, r, scene.samples.objectSamples, t[step]));
    BenchmarkRow row = makeRow(caseName, "overall", r, scene.samples.objectSamples, overall);
    row.dissertationMs = dissertation;
    row.dissertationNote = note;
    rows.push_back(row);
  };
  queryCase("query_one_object", {"obj2"}, 89.0,
            "5.3: 89 ms for one type, one arm, four edges (ours: two types, two arms, four edges, obstacles)");
  queryCase("query_two_objects", {"cupA", "cupB"}, std::nullopt, "");

  {
    Grid p(world, 0.5f);
    const std::vector<Vector2> failures{Vector2(2.3, 1.6)};
    std::vector<double> t;
    for (int run = 0; run < runs + 1; ++run) {
      const auto start = Clock::now();
      applyRepeller(p, failures, RepellerOptions{});
      if (run > 0) t.push_back(msSince(start));
    }
    BenchmarkRow row = makeRow("repeller", "overall", r, 0, t);
    row.dissertationMs = 0.42;
    row.dissertationNote = "5.8, mean of 25";
    rows.push_back(row);
  }
  return rows;
}

}  // namespace arplace
