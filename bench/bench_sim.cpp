// Simulator throughput (issue 3: at least 10 episodes per second per core; dissertation: one
// episode per about 50 s in Gazebo). Run: ./build/bench/arplace_bench_sim
//
// BM_Episode* runs one navigate-reach-grasp-lift episode of the B21r in MuJoCo per iteration,
// cycling through 200 requests spread evenly over the episodes the shipped datasets really
// executed (data/{side,top}_right.csv.gz: the rows the prefilters did not label), so the rate is
// that of a gathering's executed episodes, with their mix of successes, controller failures and
// early IK failures. items_per_second = episodes per second on one core (one runner, one thread);
// success_share should match the dataset's (side 1,713 / 4,529 = 0.38, top 1,109 / 2,045 = 0.54).

#include "arplace/io/experience_store.hpp"
#include "arplace/io/robot_yaml.hpp"
#include "arplace/sim/mujoco_episode.hpp"

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using namespace arplace;

std::vector<EpisodeRequest> requests(const std::string& grasp) {
  const std::vector<Experience> rows =
      io::readExperienceCsv(std::string(ARPLACE_SOURCE_DIR) + "/data/" + grasp + "_right.csv.gz");
  std::vector<const Experience*> executed;
  for (const Experience& e : rows)
    if (e.outcome != Outcome::Unreachable) executed.push_back(&e);
  std::vector<EpisodeRequest> out;
  const std::size_t n = 200;
  for (std::size_t k = 0; k < n && !executed.empty(); ++k) {
    out.push_back(toRequest(*executed[k * executed.size() / n], grasp == "side" ? "cup" : "glass"));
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
