// Google Benchmark: fast vs scan on the Iridium-like 66/6 x 3 stations case,
// args {days, mask deg}: {1, 5} (the 24 h case) and {7, 10}. Counters:
// propagations per run, windows. Also the flag source's service() cost during
// a horizon refresh and during a TLE update.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <memory>
#include <string>

#include "bins/visibility/constellation.hpp"
#include "bins/visibility/flag_source.hpp"
#include "bins/visibility/schedule.hpp"

namespace bv = bins::visibility;

namespace {
struct Case {
  bv::Constellation con;
  bv::Station st[3];
  bv::Scheduler sched;
  bv::WindowList out;
  double t0 = 0;
  double mask = 10;
  void set_mask(double m) {
    if (m == mask) return;
    mask = m;
    bv::make_station("EQ", 0, 0, 0, m, st[0]);
    bv::make_station("MID", 45, 10, 200, m, st[1]);
    bv::make_station("NORTH", 78, 15, 100, m, st[2]);
    sched.bind(&con, st, 3);
  }
  Case() {
    bv::parse_iso8601("2026-12-14T00:00:00Z", t0);
    bv::WalkerParams p;
    p.total = 66;
    p.planes = 6;
    p.phasing = 2;
    p.altitude_km = 780.0;
    p.inclination_deg = 86.4;
    p.epoch_unix_s = t0;
    static bv::Tle tl[66];
    bv::walker_delta(p, tl, 66);
    for (auto& t : tl) {
      bv::Sgp4Error e;
      con.add(t, e);
    }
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
  c.set_mask(static_cast<double>(state.range(1)));
  for (auto _ : state) {
    c.sched.reset_counters();
    const auto s =
        fast ? c.sched.fast(c.t0, c.t0 + days * 86400.0, c.out) : c.sched.scan(c.t0, c.t0 + days * 86400.0, c.out);
    benchmark::DoNotOptimize(s);
  }
  state.counters["propagations"] = static_cast<double>(c.sched.counters().propagations);
  state.counters["windows"] = static_cast<double>(c.out.size());
}
void BM_Fast(benchmark::State& s) { run(s, true); }
void BM_Scan(benchmark::State& s) { run(s, false); }
}  // namespace

// Thread CPU time of one service() call (2 ms budget), us: on a shared
// machine wall time mostly measures preemption.
double timed_service(bv::VisibilityFlagSource& src, double t) {
  timespec a{}, b{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &a);
  src.service(static_cast<bins::hal::UtcNs>(t * 1e9), 2'000'000);
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
  return static_cast<double>(b.tv_sec - a.tv_sec) * 1e6 + static_cast<double>(b.tv_nsec - a.tv_nsec) * 1e-3;
}

// Cost of one service() call while a refresh is being built: 66 satellites,
// 3 stations, 12 mapped pairs; arg = max_propagations_per_service. Reports
// the worst call's thread CPU time, split by slice kind.
void BM_FlagServiceDuringRefresh(benchmark::State& state) {
  static auto* src = new bv::VisibilityFlagSource();
  Case& c = the_case();
  bv::VisibilityParams p;
  p.enabled = true;
  p.tle_files = {"mem"};
  p.stations = {{"EQ", 0, 0, 0, 10}, {"MID", 45, 10, 200, 10}, {"NORTH", 78, 15, 100, 10}};
  for (int k = 0; k < 12; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "WALKER-%03d-%03d", k % 6 + 1, k % 11 + 1);
    p.flags.push_back({name, p.stations[static_cast<std::size_t>(k % 3)].name, static_cast<std::uint32_t>(k)});
  }
  p.max_propagations_per_service = static_cast<std::uint32_t>(state.range(0));
  std::string text;
  for (std::size_t i = 0; i < c.con.size(); ++i) {
    char a[70], b[70];
    bv::format_tle(c.con.sat(i).tle, a, b);
    text += std::string(c.con.sat(i).tle.name) + "\n" + a + "\n" + b + "\n";
  }
  double worst_us = 0, sum_us = 0, first_us = 0, last_us = 0, mid_worst_us = 0;
  long calls = 0;
  for (auto _ : state) {
    state.PauseTiming();
    src->init(p, {text}, static_cast<bins::hal::UtcNs>(c.t0 * 1e9));
    double t = c.t0 + 12 * 3600.0;
    state.ResumeTiming();
    long k = 0;
    do {
      const double us = timed_service(*src, t);
      if (k == 0) first_us = std::max(first_us, us);                 // plane intervals
      else if (!src->refreshing()) last_us = std::max(last_us, us);  // change list (sort)
      else mid_worst_us = std::max(mid_worst_us, us);                // pair slices
      ++k;
      worst_us = std::max(worst_us, us);
      sum_us += us;
      ++calls;
      t += 0.04;
    } while (src->refreshing());
  }
  state.counters["worst_service_us"] = worst_us;
  state.counters["prepare_us"] = first_us;
  state.counters["finish_us"] = last_us;
  state.counters["worst_pair_slices_us"] = mid_worst_us;
  state.counters["mean_service_us"] = sum_us / static_cast<double>(calls);
  state.counters["service_calls_per_refresh"] = static_cast<double>(calls) / static_cast<double>(state.iterations());
  state.counters["worst_slice_props"] = static_cast<double>(src->counters().max_slice_propagations);
}
BENCHMARK(BM_FlagServiceDuringRefresh)->Arg(100)->Arg(400)->Unit(benchmark::kMillisecond);

// Cost of one service() call during a TLE update (request_reload: the file is
// read, parsed and SGP4-initialised, mapped, scheduled over 24 h and swapped
// in): arg = satellites in the file (Walker, 12 mapped pairs, 3 stations,
// allowance 400 propagations). Reports the worst call per slice kind.
void BM_FlagServiceDuringTleUpdate(benchmark::State& state) {
  static auto* src = new bv::VisibilityFlagSource();
  const auto total = static_cast<std::uint32_t>(state.range(0));
  bv::WalkerParams w;
  w.total = total;
  w.planes = total == 66 ? 6 : 16;
  w.phasing = total == 66 ? 2 : 1;
  w.altitude_km = total == 66 ? 780.0 : 550.0;
  w.inclination_deg = total == 66 ? 86.4 : 53.0;
  bv::parse_iso8601("2026-12-14T00:00:00Z", w.epoch_unix_s);
  static bv::Tle tl[bv::kMaxSatellites];
  bv::walker_delta(w, tl, bv::kMaxSatellites);
  std::string text;
  for (std::uint32_t i = 0; i < total; ++i) {
    char a[70], b[70];
    bv::format_tle(tl[i], a, b);
    text += std::string(tl[i].name) + "\n" + a + "\n" + b + "\n";
  }
  const std::string path = "/tmp/bins_bench_tle_update_" + std::to_string(total) + ".tle";
  std::ofstream(path) << text;
  bv::VisibilityParams p;
  p.enabled = true;
  p.tle_files = {path};
  p.stations = {{"EQ", 0, 0, 0, 10}, {"MID", 45, 10, 200, 10}, {"NORTH", 78, 15, 100, 10}};
  for (std::uint32_t k = 0; k < 12; ++k) p.flags.push_back({tl[k * (total / 12)].name, p.stations[k % 3].name, k});
  const double t0 = w.epoch_unix_s;
  if (!src->init(p, {text}, static_cast<bins::hal::UtcNs>(t0 * 1e9)).ok) {
    state.SkipWithError("init failed");
    return;
  }
  double worst_read = 0, worst_parse = 0, worst_build = 0, sum = 0;
  long calls = 0;
  double t = t0;
  for (auto _ : state) {
    src->request_reload();
    while (src->reload_in_progress()) {
      const std::uint64_t r0 = src->counters().reload_read_slices, q0 = src->counters().reload_parse_slices;
      const double us = timed_service(*src, t);
      if (src->counters().reload_read_slices != r0) worst_read = std::max(worst_read, us);
      else if (src->counters().reload_parse_slices != q0) worst_parse = std::max(worst_parse, us);
      else worst_build = std::max(worst_build, us);
      sum += us;
      ++calls;
      t += 0.04;
    }
  }
  if (src->counters().reloads_rejected != 0) state.SkipWithError(src->last_reload_error());
  state.counters["worst_read_slice_us"] = worst_read;
  state.counters["worst_parse_slice_us"] = worst_parse;
  state.counters["worst_map_schedule_us"] = worst_build;
  state.counters["mean_service_us"] = sum / static_cast<double>(calls);
  state.counters["service_calls_per_update"] = static_cast<double>(calls) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FlagServiceDuringTleUpdate)->Arg(66)->Arg(256)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_Fast)->Args({1, 5})->Args({7, 10})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scan)->Args({1, 5})->Args({7, 10})->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
