// Google Benchmark suite of the online ARPlace computation (dissertation Fig. 4.12 case: one edge,
// 100 object samples, 2 m x 2 m). `arplace bench` prints the same case as a per-step table.
// Run: ./build/bench/arplace_bench --benchmark_format=json
#include "arplace/grid/resample.hpp"
#include "arplace/place/benchmark.hpp"

#include <benchmark/benchmark.h>

namespace {

using arplace::Fig412Case;

void edgeArplace(benchmark::State& state) {
  const double resolution = static_cast<double>(state.range(0)) / 1000.0;
  Fig412Case c;
  arplace::makeFig412Case(resolution, 100, c);
  arplace::EdgeArplace engine;
  arplace::Grid world(c.world);
  for (auto _ : state) {
    const arplace::Grid& rfs = engine.compute(c.problem);
    arplace::resampleInto(rfs, c.worldFromRfs, world);
    benchmark::DoNotOptimize(world.data().data());
  }
  state.SetLabel("cell " + std::to_string(resolution) + " m, overall incl. resample");
}

void naiveReference(benchmark::State& state) {
  const double resolution = static_cast<double>(state.range(0)) / 1000.0;
  Fig412Case c;
  arplace::makeFig412Case(resolution, 100, c);
  arplace::Grid out;
  for (auto _ : state) {
    arplace::computeNaiveReference(c, out);
    benchmark::DoNotOptimize(out.data().data());
  }
  state.SetLabel("cell " + std::to_string(resolution) + " m, every cell against every boundary");
}

}  // namespace

BENCHMARK(edgeArplace)->Arg(50)->Arg(25)->Unit(benchmark::kMicrosecond);
BENCHMARK(naiveReference)->Arg(50)->Arg(25)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
