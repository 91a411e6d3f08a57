// Simulator throughput (issue 3: at least 10 episodes per second per core; dissertation: one
// episode per about 50 s in Gazebo). Run: ./build/bench/arplace_bench_sim
//
// BM_Episode runs one navigate-reach-grasp-lift episode of the B21r in MuJoCo per iteration,
// cycling through base positions of one object pose that the capability map does not discard
// (a success region, its border with controller_stuck / arm_collision, and reachable misses), so
// the rate is that of the episodes a gathering really executes. items_per_second = episodes/s on
// one core (one runner, one thread).

#include "arplace/io/robot_yaml.hpp"
#include "arplace/sim/mujoco_episode.hpp"

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using namespace arplace;

std::vector<EpisodeRequest> requests(const std::string& grasp) {
  std::vector<EpisodeRequest> out;
  std::uint64_t seed = 1;
  for (double dx = -0.70; dx <= -0.29; dx += 0.05)
    for (double dy = -0.45; dy <= 0.16; dy += 0.05) {
      EpisodeRequest r;
      r.grasp = grasp;
      r.arm = Arm::Right;
      r.objDx = 0.37;
      r.objDpsi = grasp == "side" ? -kPi / 2.0 : -2.0 * kPi / 3.0;
      r.robDx = dx;
      r.robDy = dy;
      r.seed = seed++;
      out.push_back(r);
    }
  return out;
}

void episodes(benchmark::State& state, const std::string& grasp) {
  const RobotDescription robot = io::loadRobot(std::string(ARPLACE_SOURCE_DIR) + "/robots/b21r.yaml");
  MujocoEpisodeRunner runner(robot);
  const std::vector<EpisodeRequest> todo = requests(grasp);
  std::size_t i = 0, successes = 0;
  for (auto _ : state) {
    const EpisodeResult r = runner.run(todo[i++ % todo.size()]);
    successes += r.outcome == Outcome::Success ? 1 : 0;
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["success_share"] = static_cast<double>(successes) / static_cast<double>(state.iterations());
}

void BM_EpisodeSideGrasp(benchmark::State& state) { episodes(state, "side"); }
void BM_EpisodeTopGrasp(benchmark::State& state) { episodes(state, "top"); }

BENCHMARK(BM_EpisodeSideGrasp)->Unit(benchmark::kMillisecond)->MinTime(3.0);
BENCHMARK(BM_EpisodeTopGrasp)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
