#pragma once
// The platform's own timing floor: a fixed-rate clock_nanosleep(TIMER_ABSTIME)
// loop on CLOCK_MONOTONIC, measuring wake-up lateness. The bench compares the
// firmware's cadence with this figure taken in the same boot, so timing limits
// in emulation stay functional rather than fiction.
#include <cstdint>
#include <vector>

namespace bins::bench {

struct LatenessStats {
  int n = 0;
  double min_us = 0, median_us = 0, p99_us = 0, max_us = 0;
  // Wake-ups later than half a period: a loop woken that late shows a tick gap
  // over 1.5 periods, which is how the bench counts a missed firmware tick.
  int missed = 0;
};

// Percentiles of a sample set (sorted copy; nearest rank).
LatenessStats lateness_stats(std::vector<double> late_us, double period_us);

// Blocks for about n * period_ns. fifo: SCHED_FIFO prio 80 + mlockall (warns
// on stderr and continues at normal priority when not permitted).
LatenessStats measure_platform_jitter(int n, std::int64_t period_ns, bool fifo);

}  // namespace bins::bench
