// bins-bench: hardware-in-the-loop bench runner for bins-fw.
//   bins-bench run --iface can1 --config FW.toml --scenario S.toml --out DIR
//   bins-bench jitter [-n N] [--fifo]
// Exit status of run: 0 every check passed, 1 a check failed, 2 the run could
// not be made (bad arguments/config, interface missing, no firmware, ...);
// report.json is written in every case where --out is writable.
#include "cli.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>

#include "bench_judge.hpp"
#include "bench_report.hpp"
#include "bench_runner.hpp"
#include "bench_scenario.hpp"
#include "bins/config/config_loader.hpp"
#include "bins/protocol/codec.hpp"
#include "platform_jitter.hpp"

namespace {

std::string utc_now_iso() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  bins::cli::App app{"bins-bench: HIL bench runner for bins-fw over a CAN interface"};
  app.require_subcommand(1);

  auto& run = app.add_subcommand("run", "Play a scenario against the firmware and judge it");
  std::string iface = "can0", config_path, scenario_path, out_dir = "bench-out";
  int floor_n = 0;
  bool quiet = false;
  run.add_option("--iface", iface, "CAN interface the firmware is on (bench side)").required();
  run.add_option("--config", config_path, "The firmware's TOML config (CAN ids, period, program, sim model)")
      .required()
      .existing_file();
  run.add_option("--scenario", scenario_path, "Bench scenario TOML").required().existing_file();
  run.add_option("--out", out_dir, "Report directory (report.json, report.md, *.svg, ticks.csv)");
  run.add_option("--floor-n", floor_n, "First measure this many platform clock_nanosleep wake-ups (timing floor)")
      .range(0, 100000);
  std::string floor_from;
  run.add_option("--floor-from", floor_from,
                 "Timing floor from a file holding a 'bins-bench jitter' line measured in the same boot")
      .existing_file();
  bool floor_concurrent = false;
  run.add_flag("--floor-concurrent", floor_concurrent,
               "Measure the platform's clock_nanosleep lateness in a thread during the run and judge missed "
               "ticks against it (same machine, same time: the emulated flight computer)");
  run.add_flag("-q,--quiet", quiet, "No progress lines");

  auto& jit = app.add_subcommand("jitter", "Measure the platform's clock_nanosleep lateness at the loop rate");
  int n = 250;
  double period_ms = 40.0;
  bool fifo = false;
  jit.add_option("-n,--count", n, "Wake-ups to measure").range(10, 1000000);
  jit.add_option("--period-ms", period_ms, "Period, ms").range(1.0, 1000.0);
  jit.add_flag("--fifo", fifo, "SCHED_FIFO 80 + mlockall");

  if (const auto rc = app.parse(argc, argv)) return *rc;

  if (jit.parsed()) {
    const auto s = bins::bench::measure_platform_jitter(n, static_cast<std::int64_t>(period_ms * 1e6), fifo);
    std::printf("JITTER %s n=%d period_ms=%.1f lateness_us min=%.0f median=%.0f p99=%.0f max=%.0f missed=%d\n",
                fifo ? "SCHED_FIFO" : "SCHED_OTHER", s.n, period_ms, s.min_us, s.median_us, s.p99_us, s.max_us,
                s.missed);
    return 0;
  }

  bins::Params fw;
  if (auto r = bins::load_config_file(config_path, fw); !r.ok) {
    std::fprintf(stderr, "bins-bench: firmware config: %s\n", r.error.c_str());
    return 2;
  }
  bins::bench::Scenario sc;
  if (auto r = bins::bench::load_scenario_file(scenario_path, sc); !r.ok) {
    std::fprintf(stderr, "bins-bench: scenario: %s\n", r.error.c_str());
    return 2;
  }
  // Wire resolutions from the codec (bins.dbc): RateX_dps and SigmaX_dps factors.
  sc.limits.rate_resolution_dps = bins::protocol::message_def(bins::protocol::Message::kRate).signals[0].factor;
  sc.limits.sigma_resolution_dps = bins::protocol::message_def(bins::protocol::Message::kSigma).signals[0].factor;
  bins::bench::PlatformFloor floor;
  if (floor_n > 0) {
    const auto s =
        bins::bench::measure_platform_jitter(floor_n, static_cast<std::int64_t>(fw.executive.period_s * 1e9), false);
    floor = {true, s.n, s.median_us, s.p99_us, s.max_us, s.missed};
    std::fprintf(stderr, "bins-bench: platform floor: lateness p50 %.0f us, p99 %.0f us, max %.0f us, missed %d/%d\n",
                 s.median_us, s.p99_us, s.max_us, s.missed, s.n);
  }
  if (!floor_from.empty()) {
    std::FILE* f = std::fopen(floor_from.c_str(), "r");
    char line[256] = {};
    double mn = 0;
    if (f == nullptr || std::fgets(line, sizeof line, f) == nullptr ||
        std::sscanf(line, "JITTER %*s n=%d period_ms=%*f lateness_us min=%lf median=%lf p99=%lf max=%lf missed=%d",
                    &floor.n, &mn, &floor.median_us, &floor.p99_us, &floor.max_us, &floor.missed) != 6) {
      std::fprintf(stderr, "bins-bench: --floor-from %s: no 'JITTER ...' line from bins-bench jitter\n",
                   floor_from.c_str());
      if (f) std::fclose(f);
      return 2;
    }
    std::fclose(f);
    floor.measured = true;
  }
  bins::bench::ReportMeta meta{sc.name, iface, config_path, utc_now_iso(), fw.executive.period_s};
  bins::bench::RunOptions opt;
  opt.iface = iface;
  opt.progress = !quiet;
  std::thread floor_thread;
  bins::bench::LatenessStats during;
  if (floor_concurrent) {
    const int nf = static_cast<int>(std::floor((sc.pad_s + sc.flight_s) / fw.executive.period_s));
    floor_thread = std::thread([&] {
      during = bins::bench::measure_platform_jitter(nf, static_cast<std::int64_t>(fw.executive.period_s * 1e9), false);
    });
  }
  const bins::bench::Record rec = bins::bench::run_scenario(sc, fw, opt);
  if (floor_thread.joinable()) {
    floor_thread.join();
    floor = {true, during.n, during.median_us, during.p99_us, during.max_us, during.missed};
    std::fprintf(stderr,
                 "bins-bench: platform floor during the run: lateness p50 %.0f us, p99 %.0f us, max %.0f us, "
                 "late > half a period %d/%d\n",
                 during.median_us, during.p99_us, during.max_us, during.missed, during.n);
  }
  // Expected visibility flags over the run (+ margins), from the firmware's own
  // [visibility] config, by the schedule's independent `scan` method.
  bins::bench::FlagSchedule schedule;
  const bool judge_flags = fw.visibility.enabled && std::isfinite(rec.utc_at_t0_s);
  if (judge_flags) {
    std::string serr;
    std::vector<std::string> warns;
    const double t0 = rec.utc_at_t0_s - 60.0, t1 = rec.utc_at_t0_s + sc.pad_s + sc.flight_s + 60.0;
    if (!bins::bench::compute_flag_schedule(fw.visibility, t0, t1, schedule, serr, warns)) {
      std::fprintf(stderr, "bins-bench: visibility schedule: %s\n", serr.c_str());
      return 2;
    }
    for (const auto& w : warns) std::fprintf(stderr, "bins-bench: visibility schedule: warning: %s\n", w.c_str());
  }
  const bins::bench::Verdict v =
      bins::bench::judge({sc, rec, fw.program, fw.executive, floor, judge_flags ? &schedule : nullptr});
  std::string err;
  if (!bins::bench::write_report(out_dir, meta, sc, rec, floor, v, err))
    std::fprintf(stderr, "bins-bench: %s\n", err.c_str());
  for (const auto& c : v.checks) {
    std::printf("%s: %s figure=%g %s limit=%s%g  (%s)\n", c.pass ? "OK" : "FAIL", c.name.c_str(), c.figure,
                c.unit.c_str(), c.relation.c_str(), c.limit, c.what.c_str());
  }
  std::printf("BENCH %s: %zu checks, %d failed%s%s\n", v.failed() == 0 ? "PASS" : "FAIL", v.checks.size(), v.failed(),
              rec.abort_reason.empty() ? "" : "; aborted: ", rec.abort_reason.c_str());
  if (!rec.abort_reason.empty()) return 2;
  return v.failed() == 0 ? 0 : 1;
}
