// Google Benchmark of the travel-time search (dissertation 6.2.3): a 5 m x 5 m kitchen at 5 cm
// (100 x 100 cells x 8 headings = 80 000 states) with the case study's table and chair grown by the
// B21r's radius, the robot at the kitchen door. Run:
//   ./build/bench/arplace_bench_utility --benchmark_format=json
#include "arplace/utility/passability.hpp"
#include "arplace/utility/travel_time.hpp"
#include "arplace/utility/utility.hpp"

#include <benchmark/benchmark.h>

#include <limits>

namespace {

arplace::Scene kitchen() {
  arplace::Scene scene;
  scene.robot.pose = arplace::Pose2{4.5, 3.9, -arplace::kPi / 2};
  scene.tables.push_back(arplace::Table::rectangle("kitchen_table", arplace::Pose2{3.1, 1.7, arplace::kPi / 2}, 1.2, 0.8));
  arplace::Obstacle chair;
  chair.name = "chair";
  chair.pose = arplace::Pose2{2.3, 1.1, 0.0};
  chair.length = 0.45;
  chair.width = 0.45;
  scene.obstacles.push_back(chair);
  scene.task.wTime = 1.0;
  return scene;
}

arplace::GridGeometry kitchenGrid(double resolution) {
  return arplace::GridGeometry::covering(0.5, 0.0, 5.5, 5.0, resolution);
}

void blockedMask(benchmark::State& state) {
  const arplace::Scene scene = kitchen();
  const arplace::GridGeometry g = kitchenGrid(static_cast<double>(state.range(0)) / 1000.0);
  for (auto _ : state) {
    arplace::Grid mask = arplace::blockedCells(scene, g, 0.25);
    benchmark::DoNotOptimize(mask.data().data());
  }
  state.SetLabel(std::to_string(g.width) + " x " + std::to_string(g.height) + " cells");
}

void travelTime(benchmark::State& state) {
  const arplace::Scene scene = kitchen();
  const arplace::GridGeometry g = kitchenGrid(static_cast<double>(state.range(0)) / 1000.0);
  const arplace::Grid mask = arplace::blockedCells(scene, g, 0.25);
  arplace::TravelTimePlanner planner;
  arplace::TravelTimeField field;
  for (auto _ : state) {
    planner.compute(mask, scene.robot.pose, arplace::MotionModel{}, field);
    benchmark::DoNotOptimize(&field);
  }
  state.SetLabel(std::to_string(g.cellCount() * arplace::kHeadingCount) + " states, " +
                 std::to_string(planner.settledStates()) + " reachable");
}

void placeUtility(benchmark::State& state) {
  // Mask, travel time, per-cell costs for a required yaw, energy, utility and both choices.
  const arplace::Scene scene = kitchen();
  const arplace::GridGeometry g = kitchenGrid(static_cast<double>(state.range(0)) / 1000.0);
  arplace::Grid p(g, 0.0f);
  arplace::Grid yaw(g, std::numeric_limits<float>::quiet_NaN());
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const arplace::Vector2 c = g.cellCentre(ix, iy);
      if (c.x() > 2.0 && c.x() < 2.6 && c.y() > 1.3 && c.y() < 2.1) {  // west of the table
        p.at(ix, iy) = 0.9f;
        yaw.at(ix, iy) = 0.0f;
      } else if (c.x() > 3.6 && c.x() < 4.2 && c.y() > 1.3 && c.y() < 2.1) {  // east of it
        p.at(ix, iy) = 0.6f;
        yaw.at(ix, iy) = static_cast<float>(arplace::kPi);
      }
    }
  for (auto _ : state) {
    arplace::PlaceUtility u = arplace::evaluatePlaceUtility(scene, 0.25, p, yaw);
    benchmark::DoNotOptimize(&u);
  }
}

}  // namespace

BENCHMARK(blockedMask)->Arg(50)->Arg(25)->Unit(benchmark::kMicrosecond);
BENCHMARK(travelTime)->Arg(50)->Arg(25)->Unit(benchmark::kMillisecond);
BENCHMARK(placeUtility)->Arg(50)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
