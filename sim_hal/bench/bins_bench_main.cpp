// bins-bench: hardware-in-the-loop bench runner (see bench.hpp).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "platform_jitter.hpp"

int main(int argc, char** argv) {
  CLI::App app{"bins-bench: HIL bench runner for bins-fw over a CAN interface"};
  app.require_subcommand(1);

  auto* jit = app.add_subcommand("jitter", "Measure the platform's clock_nanosleep lateness at the loop rate");
  int n = 250;
  double period_ms = 40.0;
  bool fifo = false;
  jit->add_option("-n,--count", n, "Wake-ups to measure")->check(CLI::Range(10, 1000000));
  jit->add_option("--period-ms", period_ms, "Period, ms")->check(CLI::Range(1.0, 1000.0));
  jit->add_flag("--fifo", fifo, "SCHED_FIFO 80 + mlockall");

  CLI11_PARSE(app, argc, argv);

  if (*jit) {
    const auto s = bins::bench::measure_platform_jitter(n, static_cast<std::int64_t>(period_ms * 1e6), fifo);
    std::printf("JITTER %s n=%d period_ms=%.1f lateness_us min=%.0f median=%.0f p99=%.0f max=%.0f missed=%d\n",
                fifo ? "SCHED_FIFO" : "SCHED_OTHER", s.n, period_ms, s.min_us, s.median_us, s.p99_us,
                s.max_us, s.late_over_period);
    return 0;
  }
  return 0;
}
