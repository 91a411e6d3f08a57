#include "arplace/place/query.hpp"

#include "arplace/base/clock.hpp"
#include "arplace/base/error.hpp"
#include "arplace/base/random.hpp"
#include "arplace/geometry/covariance.hpp"
#include "arplace/grid/resample.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

namespace arplace {
namespace {

Arm opposite(Arm arm) { return arm == Arm::Right ? Arm::Left : Arm::Right; }

// The work of one object's ARPlace: each edge problem samples and reconstructs `samples`
// boundaries, conditions its edge grid with the localisation kernel and resamples and merges into
// the world grid. These caps keep the largest accepted query within seconds (docs/scene-format.md
// "Limits") and the source labels within int16.
constexpr double kMaxEdgeProblems = 4096;       // types x grasps x arms x edges
constexpr double kMaxSampledCells = 2e9;        // edge problems x samples.object x cells of 1 m^2
constexpr double kMaxMergedCells = 1e9;         // edge problems x world cells
constexpr double kMaxConditioning = 4e9;        // edge problems x kernel cells x edge-grid cells
constexpr double kBoundaryExtent = 2.0;         // [m] a reach boundary with its spread, for the estimate

// An upper estimate of the multiply-adds of conditioning one edge grid: the kernel's non-zero
// cells times the edge grid's cells (the boundaries' extent, spread by the object's uncertainty,
// plus the kernel's reach on every side).
double conditioningEstimate(const Scene& scene, const SceneObject& object, double resolution) {
  double reach = 0.0, kernelCells = 1.0;
  if (!scene.robot.particles.empty()) {
    double positive = 0.0;
    for (const Particle& p : scene.robot.particles) {
      reach = std::max(reach, (p.position - scene.robot.pose.translation()).cwiseAbs().maxCoeff() / resolution + 1.0);
      if (p.weight > 0.0) positive += 1.0;
    }
    kernelCells = std::min(positive, (2.0 * reach + 1.0) * (2.0 * reach + 1.0));
  } else {
    reach = std::ceil(4.0 * largestStandardDeviation(scene.robot.covariance.topLeftCorner<2, 2>()) / resolution);
    kernelCells = (2.0 * reach + 1.0) * (2.0 * reach + 1.0);
  }
  const double spread = 8.0 * largestStandardDeviation(object.covariance.topLeftCorner<2, 2>());
  const double side = (kBoundaryExtent + spread) / resolution + 2.0 * reach;
  return kernelCells * side * side;
}

void requireBoundedWork(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                        const Table& table, const GridGeometry& world) {
  double grasps = 0.0;
  for (const auto& [type, p] : object.types)
    if (p > 0.0) grasps += static_cast<double>(catalog.graspsOf(type).size());
  const double problems = grasps * static_cast<double>(scene.task.arms.size()) * table.edgeCount();
  const auto refuse = [&](const std::string& what, double value, double limit) {
    std::ostringstream os;
    os << "its ARPlace needs " << std::llround(value) << " " << what << " (" << grasps << " grasps of its types x "
       << scene.task.arms.size() << " arms x " << table.edgeCount() << " edges of table '" << table.name
       << "'), more than the limit of " << std::llround(limit);
    throw InvalidInput(scene.source, "objects." + object.name, os.str());
  };
  if (problems > kMaxEdgeProblems) refuse("edge problems", problems, kMaxEdgeProblems);
  // A reach boundary covers about 1 m^2: the coverage count visits that many cells per sample.
  const double sampled = problems * scene.samples.objectSamples / (world.resolution * world.resolution);
  if (sampled > kMaxSampledCells)
    refuse("sampled boundary cells (edge problems x samples.object x cells of 1 m^2)", sampled, kMaxSampledCells);
  const double cells = problems * static_cast<double>(world.cellCount());
  if (cells > kMaxMergedCells) refuse("merged cells (edge problems x grid cells)", cells, kMaxMergedCells);
  const double conditioning = problems * conditioningEstimate(scene, object, world.resolution);
  if (conditioning > kMaxConditioning)
    refuse("multiply-adds of conditioning (edge problems x kernel cells x edge-grid cells, estimated)", conditioning,
           kMaxConditioning);
}

}  // namespace

RfsLocalization localizationInEdgeAxes(const RobotEstimate& robot, double rfsYaw) {
  RfsLocalization out;
  // The position uncertainty conditions the grid (4.2.2.3); the yaw's is sampled with the object
  // (EdgeProblem::robotYawVariance).
  out.covariance = rotateCovarianceIntoFrame(Matrix2(robot.covariance.topLeftCorner<2, 2>()), rfsYaw);
  if (!robot.particles.empty()) {
    const Pose2 axes{0.0, 0.0, rfsYaw};
    out.particleOffsets.reserve(robot.particles.size());
    out.particleWeights.reserve(robot.particles.size());
    for (const Particle& p : robot.particles) {
      out.particleOffsets.push_back(axes.inverseTransformPoint(p.position - robot.pose.translation()));
      out.particleWeights.push_back(p.weight);
    }
  }
  return out;
}

namespace {

// The world-size grids computeObjectArplace merges in, kept per thread between queries. Outside
// `written` (the cells some edge ARPlace reached) they hold 0 and label -1; each query clears
// what it wrote when it ends (Use), also when it throws, so the next query on the same world needs
// no allocation and no pass over the whole map.
struct MergeScratch {
  // Per (arm, direction) slot: the type's max over grasps and edges with its labels, and the best
  // type contribution so far.
  struct Slot {
    explicit Slot(const GridGeometry& g)
        : typeArm(g, 0.0f), typeArmLabel(g.cellCount(), -1), bestContribution(g.cellCount(), 0.0f) {}
    Grid typeArm;
    std::vector<std::int16_t> typeArmLabel;
    std::vector<float> bestContribution;
    CellWindow written;
  };
  GridGeometry geometry;
  std::vector<float> bestContribution;
  Grid typeGrid, edgeWorld;
  std::vector<std::int16_t> typeLabel;
  CellWindow edgeWindow, typeWindow, written;
  std::vector<Slot> slots;

  // Sizes the scratch for `world` (allocating only for another geometry).
  void prepare(const GridGeometry& world) {
    if (geometry == world && typeGrid.geometry() == world) return;
    geometry = world;
    bestContribution.assign(world.cellCount(), 0.0f);
    typeGrid.reset(world, 0.0f);
    edgeWorld.reset(world, 0.0f);
    typeLabel.assign(world.cellCount(), -1);
    edgeWindow = typeWindow = written = {};
    slots.clear();
  }
  // Clears what the query wrote.
  void clear() {
    refill(typeGrid, geometry, 0.0f, written);
    refill(edgeWorld, geometry, 0.0f, written);
    refill(bestContribution, geometry, 0.0f, written);
    refill(typeLabel, geometry, std::int16_t{-1}, written);
    for (Slot& s : slots) {
      refill(s.typeArm, geometry, 0.0f, s.written);
      refill(s.typeArmLabel, geometry, std::int16_t{-1}, s.written);
      refill(s.bestContribution, geometry, 0.0f, s.written);
      s.written = {};
    }
    edgeWindow = typeWindow = written = {};
  }
  // Clears the scratch when the query using it ends.
  struct Use {
    explicit Use(MergeScratch& s) : scratch(s) {}
    ~Use() { scratch.clear(); }
    Use(const Use&) = delete;
    Use& operator=(const Use&) = delete;
    MergeScratch& scratch;
  };
};

}  // namespace

ObjectArplace computeObjectArplace(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                                   const GridGeometry& world, const QueryOptions& options) {
  ObjectArplace out;
  computeObjectArplaceInto(scene, catalog, object, world, options, out);
  return out;
}

namespace {

// Makes `grid` and `label` 0 and -1 on `world`, clearing `old` when they are on it already.
void clearLabelledGrid(Grid& grid, std::vector<std::int16_t>& label, const GridGeometry& world, const CellWindow& old) {
  refill(grid, world, 0.0f, old);
  refill(label, world, std::int16_t{-1}, old);
}

}  // namespace

void computeObjectArplaceInto(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                              const GridGeometry& world, const QueryOptions& options, ObjectArplace& out) {
  const auto overallStart = Clock::now();
  const Table* table = scene.findTable(object.table);
  if (table == nullptr)
    throw InvalidInput(scene.source, "objects." + object.name + ".on", "unknown table '" + object.table + "'");
  requireBoundedWork(scene, catalog, object, *table, world);

  // The old grids, cleared on their support, are the buffers of the new ones.
  const CellWindow old = out.window();
  clearLabelledGrid(out.probability, out.label, world, old);
  std::vector<ArmDirectionGrid> spareArmGrids = std::move(out.armGrids);
  for (ArmDirectionGrid& g : spareArmGrids) clearLabelledGrid(g.probability, g.label, world, old);
  out.armGrids.clear();
  out.sources.clear();
  out.layers.clear();
  out.timingMs.clear();
  out.edgesComputed = 0;
  out.support.reset();  // until the end: a query that throws may leave any cell written
  for (const char* step : {"reconstruct", "sum", "kernel", "condition", "resample", "merge"}) out.timingMs[step] = 0.0;

  // One engine and one set of world-size scratch grids per thread, reused across queries: their
  // buffers are warm after the first query (the steady state of EdgeArplace does not allocate),
  // and the scratch is cleared on the windows this query wrote (MergeScratch).
  thread_local EdgeArplace engine;
  thread_local MergeScratch scratch;
  scratch.prepare(world);
  MergeScratch::Use use(scratch);
  // Best type contribution so far per cell, to label the weighted sum with its dominant source.
  std::vector<float>& bestContribution = scratch.bestContribution;
  Grid& typeGrid = scratch.typeGrid;
  Grid& edgeWorld = scratch.edgeWorld;
  std::vector<std::int16_t>& typeLabel = scratch.typeLabel;
  // The cells each of these grids holds non-zero values in: the merge works on the region the
  // object and its uncertainty reach, not on the whole map (edgeWorld, typeGrid; per slot below).
  CellWindow& edgeWindow = scratch.edgeWindow;
  CellWindow& typeWindow = scratch.typeWindow;

  // Facing directions of the table's edges: edges with one yaw share one arm grid (keepArmGrids).
  std::vector<int> edgeDirection(static_cast<std::size_t>(table->edgeCount()), 0);
  std::vector<double> directionYaw;
  for (int e = 0; e < table->edgeCount(); ++e) {
    const Vector2 n = tableEdge(*table, e).inwardNormal();
    const double yaw = std::atan2(n.y(), n.x());
    std::size_t d = 0;
    while (d < directionYaw.size() && std::abs(normalizeAngle(directionYaw[d] - yaw)) > 1e-6) ++d;
    if (d == directionYaw.size()) directionYaw.push_back(yaw);
    edgeDirection[static_cast<std::size_t>(e)] = static_cast<int>(d);
  }
  const std::size_t armCount = scene.task.arms.size();
  // Per (arm, direction) slot, created when its first edge has a boundary: the type's max over
  // grasps and edges with its labels, and the best type contribution so far (to label the weighted
  // sum with its dominant source).
  std::vector<int> slotOf(armCount * directionYaw.size(), -1);
  std::vector<MergeScratch::Slot>& slots = scratch.slots;
  std::vector<char> slotTouched;
  std::vector<CellWindow> slotWindow;
  auto slotFor = [&](std::size_t armIndex, int direction) {
    int& slot = slotOf[armIndex * directionYaw.size() + static_cast<std::size_t>(direction)];
    if (slot < 0) {
      slot = static_cast<int>(out.armGrids.size());
      ArmDirectionGrid g;
      if (!spareArmGrids.empty()) {
        g = std::move(spareArmGrids.back());  // cleared above
        spareArmGrids.pop_back();
      } else {
        g.probability.reset(world, 0.0f);
        g.label.assign(world.cellCount(), -1);
      }
      g.arm = scene.task.arms[armIndex];
      g.yaw = directionYaw[static_cast<std::size_t>(direction)];
      out.armGrids.push_back(std::move(g));
      if (slots.size() <= static_cast<std::size_t>(slot)) slots.emplace_back(world);
      slotTouched.push_back(0);
      slotWindow.emplace_back();
    }
    return static_cast<std::size_t>(slot);
  };
  bool typeTouched = false;

  for (const auto& [type, typeProbability] : object.types) {
    if (typeProbability <= 0.0) continue;
    const std::vector<std::string>& grasps = catalog.graspsOf(type);
    if (grasps.empty())
      throw InvalidInput(scene.source, "objects." + object.name + ".types." + type, "type unknown to the model catalog");
    if (typeTouched) {
      fillWindow(typeGrid, typeWindow, 0.0f);
      refill(typeLabel, world, std::int16_t{-1}, typeWindow);
      typeWindow = {};
      typeTouched = false;
    }
    for (std::size_t k = 0; k < slotTouched.size(); ++k) {
      if (!slotTouched[k]) continue;
      fillWindow(slots[k].typeArm, slotWindow[k], 0.0f);
      refill(slots[k].typeArmLabel, world, std::int16_t{-1}, slotWindow[k]);
      slotWindow[k] = {};
      slotTouched[k] = 0;
    }
    for (const std::string& grasp : grasps) {
      for (std::size_t armIndex = 0; armIndex < armCount; ++armIndex) {
        const Arm arm = scene.task.arms[armIndex];
        const GeneralizedSuccessModel* model = catalog.find(grasp, arm);
        bool mirror = false;
        if (model == nullptr) {
          model = catalog.find(grasp, opposite(arm));
          mirror = true;
        }
        if (model == nullptr)
          throw InvalidInput(catalog.source, "grasps." + grasp, "no model for either arm");
        for (int e = 0; e < table->edgeCount(); ++e) {
          const TableEdge edge = tableEdge(*table, e);
          EdgeProblem problem;
          problem.model = model;
          problem.mirror = mirror;
          problem.object = objectInEdgeFrame(edge, object.position, object.yaw, object.covariance);
          problem.robot = localizationInEdgeAxes(scene.robot, problem.object.rfs.frame.yaw);
          if (table->covariance)
            problem.edgeCovariance = rotateCovarianceIntoFrame(*table->covariance, problem.object.rfs.frame.yaw);
          problem.robotYawVariance = scene.robot.particles.empty() ? scene.robot.covariance(2, 2) : 0.0;
          problem.samples = scene.samples.objectSamples;
          problem.resolution = world.resolution;
          // Same stream for both arms: the left-arm ARPlace of a mirrored object is then exactly the
          // mirror image of the right-arm one.
          std::ostringstream label;
          label << object.name << '/' << grasp << '/' << table->name << '/' << e;
          problem.seed = deriveSeed(scene.samples.seed, label.str());

          EdgeTimings t;
          const Grid& rfsGrid = engine.compute(problem, &t);
          out.timingMs["reconstruct"] += t.reconstruct;
          out.timingMs["sum"] += t.sum;
          out.timingMs["kernel"] += t.kernel;
          out.timingMs["condition"] += t.condition;
          ++out.edgesComputed;
          if (engine.validBoundaryCount() == 0) continue;

          auto start = Clock::now();
          fillWindow(edgeWorld, edgeWindow, 0.0f);  // the last edge's cells
          edgeWindow = resampleIntoWindow(rfsGrid, problem.object.rfs.frame, edgeWorld);
          out.timingMs["resample"] += msSince(start);

          start = Clock::now();
          ArplaceSource source{type, grasp, arm, table->name, e, problem.object.rfs.frame.yaw};
          out.sources.push_back(source);
          const auto sourceIndex = static_cast<std::int16_t>(out.sources.size() - 1);
          maxIntoLabelled(typeGrid, typeLabel, edgeWorld, sourceIndex, edgeWindow);
          typeWindow = typeWindow.unite(edgeWindow);
          scratch.written = scratch.written.unite(edgeWindow);
          typeTouched = true;
          if (options.keepArmGrids) {
            const std::size_t k = slotFor(armIndex, edgeDirection[static_cast<std::size_t>(e)]);
            maxIntoLabelled(slots[k].typeArm, slots[k].typeArmLabel, edgeWorld, sourceIndex, edgeWindow);
            slotWindow[k] = slotWindow[k].unite(edgeWindow);
            slots[k].written = slots[k].written.unite(edgeWindow);
            slotTouched[k] = 1;
          }
          if (options.keepLayers) {
            std::ostringstream name;
            name << type << '_' << grasp << '_' << toString(arm) << "_edge" << e;
            out.layers.push_back({name.str(), edgeWorld});
          }
          out.timingMs["merge"] += msSince(start);
        }
      }
    }
    // Weighted sum over types (dissertation 5.7, eq. 5.5).
    const auto start = Clock::now();
    // The best contribution so far per cell labels the sum with its dominant source.
    const float weight = static_cast<float>(typeProbability);  // (a lambda cannot capture a binding)
    const auto relabel = [&](const Grid& grid, const std::vector<std::int16_t>& labels, const CellWindow& w,
                             std::vector<float>& best, std::vector<std::int16_t>& label) {
      const std::span<const float> v = grid.data();
      forEachCellIn(world, w, [&](std::size_t i) {
        const float c = weight * v[i];
        if (c > best[i]) {
          best[i] = c;
          label[i] = labels[i];
        }
      });
    };
    if (typeTouched) {
      addScaledInto(out.probability, typeGrid, static_cast<float>(typeProbability), typeWindow);
      relabel(typeGrid, typeLabel, typeWindow, bestContribution, out.label);
    }
    for (std::size_t k = 0; k < slotTouched.size(); ++k) {
      if (!slotTouched[k]) continue;
      ArmDirectionGrid& g = out.armGrids[k];
      addScaledInto(g.probability, slots[k].typeArm, static_cast<float>(typeProbability), slotWindow[k]);
      relabel(slots[k].typeArm, slots[k].typeArmLabel, slotWindow[k], slots[k].bestContribution, g.label);
    }
    if (options.keepLayers) out.layers.push_back({"type_" + type, typeGrid});
    out.timingMs["merge"] += msSince(start);
  }
  // Guard against float round-off of the weighted sum (every cell > 0 is in the support).
  out.support = scratch.written;
  const auto clamp = [&](Grid& g) {
    float* const p = g.data().data();
    forEachCellIn(world, scratch.written, [&](std::size_t i) { p[i] = std::min(p[i], 1.0f); });
  };
  clamp(out.probability);
  for (ArmDirectionGrid& g : out.armGrids) clamp(g.probability);
  out.timingMs["overall"] = msSince(overallStart);
}

BestPlace bestPlace(const ObjectArplace& arplace) { return bestPlace(arplace.probability, arplace); }

BestPlace bestPlace(const Grid& probability, const ObjectArplace& arplace) {
  ARPLACE_REQUIRE(probability.geometry() == arplace.probability.geometry(), "grid must be on the ARPlace's cells");
  const CellValue cell = argmaxDeepest(probability);
  if (!cell.valid()) return {};
  return placeAt(probability, arplace, probability.geometry().linearIndex(cell.ix, cell.iy));
}

BestPlace placeAt(const Grid& probability, const ObjectArplace& arplace, std::size_t cell) {
  const GridGeometry& geo = probability.geometry();
  ARPLACE_REQUIRE(geo == arplace.probability.geometry(), "grid must be on the ARPlace's cells");
  ARPLACE_REQUIRE(cell < geo.cellCount(), "cell inside the grid");
  BestPlace best;
  const float p = probability.data()[cell];
  if (!(p > 0.0f)) return best;
  const int ix = static_cast<int>(cell % static_cast<std::size_t>(geo.width));
  const int iy = static_cast<int>(cell / static_cast<std::size_t>(geo.width));
  const Vector2 c = geo.cellCentre(ix, iy);
  best.found = true;
  best.x = c.x();
  best.y = c.y();
  best.p = p;
  const std::int16_t label = arplace.label[cell];
  if (label >= 0) {
    best.source = arplace.sources[static_cast<std::size_t>(label)];
    best.yaw = best.source.yaw;
  }
  return best;
}

}  // namespace arplace
