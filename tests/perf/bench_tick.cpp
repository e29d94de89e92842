// Google Benchmark of the same steady-state tick as tick_cost.py counts with
// callgrind (TickRig: CAN decode + executive + filter + flags + CAN encode).
// The sensor's frame and the bus drain are outside the timed region.
#include <benchmark/benchmark.h>

#include "tick_rig.hpp"

namespace {
void BM_CanTick(benchmark::State& state) {
  const auto kind = static_cast<bins::FilterKind>(state.range(0));
  bins::perf::TickRig rig(kind);
  if (!rig.ok()) {
    state.SkipWithError(rig.error().c_str());
    return;
  }
  for (int k = 0; k < 300; ++k) rig.step();
  for (auto _ : state) {
    state.PauseTiming();
    rig.drain_bus();
    rig.send_sample();
    state.ResumeTiming();
    rig.tick();
  }
  state.SetLabel(bins::to_string(kind));
}
BENCHMARK(BM_CanTick)->Arg(0)->Arg(1)->Arg(2);
}  // namespace

BENCHMARK_MAIN();
