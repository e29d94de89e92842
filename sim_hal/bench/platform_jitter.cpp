#include "platform_jitter.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace bins::bench {

LatenessStats lateness_stats(std::vector<double> v, double period_us) {
  LatenessStats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))]; };
  s.min_us = v.front();
  s.median_us = at(0.5);
  s.p99_us = at(0.99);
  s.max_us = v.back();
  s.missed = static_cast<int>(std::count_if(v.begin(), v.end(), [&](double x) { return x > period_us / 2; }));
  return s;
}

LatenessStats measure_platform_jitter(int n, std::int64_t period_ns, bool fifo) {
  if (fifo) {
    sched_param sp{};
    sp.sched_priority = 80;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      std::fprintf(stderr, "jitter: SCHED_FIFO not permitted (%s); normal priority\n", std::strerror(errno));
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      std::fprintf(stderr, "jitter: mlockall failed (%s)\n", std::strerror(errno));
  }
  std::vector<double> late;
  late.reserve(static_cast<std::size_t>(n));
  timespec next{}, now{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (int i = 0; i < n; ++i) {
    next.tv_nsec += static_cast<long>(period_ns);
    while (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {}
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double d =
        static_cast<double>(now.tv_sec - next.tv_sec) * 1e6 + static_cast<double>(now.tv_nsec - next.tv_nsec) / 1e3;
    late.push_back(d);
  }
  if (fifo) {
    sched_param sp{};
    sched_setscheduler(0, SCHED_OTHER, &sp);
    munlockall();
  }
  return lateness_stats(std::move(late), static_cast<double>(period_ns) / 1e3);
}

}  // namespace bins::bench
