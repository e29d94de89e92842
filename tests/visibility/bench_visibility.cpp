// Google Benchmark: fast vs scan on the Iridium-like 66/6 x 3 stations x 7 days
// case (mask 10 deg). Counters: propagations per run, windows.
#include <benchmark/benchmark.h>

#include <memory>

#include "bins/visibility/constellation.hpp"
#include "bins/visibility/schedule.hpp"

namespace bv = bins::visibility;

namespace {
struct Case {
  bv::Constellation con;
  bv::Station st[3];
  bv::Scheduler sched;
  bv::WindowList out;
  double t0 = 0;
  Case() {
    bv::parse_iso8601("2026-12-14T00:00:00Z", t0);
    bv::WalkerParams p;
    p.total = 66; p.planes = 6; p.phasing = 2; p.altitude_km = 780.0; p.inclination_deg = 86.4;
    p.epoch_unix_s = t0;
    static bv::Tle tl[66];
    bv::walker_delta(p, tl, 66);
    for (auto& t : tl) { bv::Sgp4Error e; con.add(t, e); }
    con.group();
    bv::make_station("EQ", 0, 0, 0, 10, st[0]);
    bv::make_station("MID", 45, 10, 200, 10, st[1]);
    bv::make_station("NORTH", 78, 15, 100, 10, st[2]);
    sched.bind(&con, st, 3);
  }
};
Case& the_case() {
  static auto* c = new Case();
  return *c;
}

void run(benchmark::State& state, bool fast) {
  Case& c = the_case();
  const double days = static_cast<double>(state.range(0));
  for (auto _ : state) {
    c.sched.reset_counters();
    const auto s = fast ? c.sched.fast(c.t0, c.t0 + days * 86400.0, c.out) : c.sched.scan(c.t0, c.t0 + days * 86400.0, c.out);
    benchmark::DoNotOptimize(s);
  }
  state.counters["propagations"] = static_cast<double>(c.sched.counters().propagations);
  state.counters["windows"] = static_cast<double>(c.out.size());
}
void BM_Fast(benchmark::State& s) { run(s, true); }
void BM_Scan(benchmark::State& s) { run(s, false); }
}  // namespace

BENCHMARK(BM_Fast)->Arg(1)->Arg(7)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scan)->Arg(1)->Arg(7)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
