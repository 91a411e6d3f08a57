// Learning a Generalized Success Model (issue 4: the full side design, 64 poses x 693 base
// positions, in at most 5 s on this machine; dissertation Fig. 3.16: 203 s). Learns from the
// shipped MuJoCo dataset data/side_right.csv.gz (read once, outside the timing): steps 1-4 of
// Fig. 3.16 (boundaries with the gamma cross-validation, alignment, PDM, regression), without the
// evaluation. Run: ./build/bench/arplace_bench_learn
#include "arplace/io/experience_store.hpp"
#include "arplace/learn/learner.hpp"

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using namespace arplace;

const std::vector<Experience>& sideRows() {
  static const std::vector<Experience> rows =
      io::readExperienceCsv(std::string(ARPLACE_SOURCE_DIR) + "/data/side_right.csv.gz");
  return rows;
}

void BM_LearnSideDesign(benchmark::State& state) {
  LearnOptions options;
  options.grasp = "side";
  options.evaluate = false;
  options.jobs = static_cast<int>(state.range(0));
  const std::vector<Experience>& rows = sideRows();
  for (auto _ : state) {
    const LearnResult result = learnModel(rows, options);
    benchmark::DoNotOptimize(result.model.mean.data());
  }
  state.counters["rows"] = static_cast<double>(rows.size());
}

void BM_ReadSideDataset(benchmark::State& state) {
  for (auto _ : state) {
    const std::vector<Experience> rows =
        io::readExperienceCsv(std::string(ARPLACE_SOURCE_DIR) + "/data/side_right.csv.gz");
    benchmark::DoNotOptimize(rows.data());
  }
}

BENCHMARK(BM_LearnSideDesign)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_ReadSideDataset)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
