#include "posix_clock.hpp"

#include <cerrno>
#include <ctime>

namespace bins::hal_linux {

hal::MonoNs PosixClock::now() {
  timespec t{};
  if (clock_gettime(CLOCK_MONOTONIC, &t) != 0) {
    ++c_.errors;
    c_.last_errno = errno;
    return last_now_;
  }
  const hal::MonoNs v = to_ns(t);
  if (v > last_now_) last_now_ = v;
  return last_now_;
}

hal::UtcNs PosixClock::utc_now() {
  timespec t{};
  if (clock_gettime(CLOCK_REALTIME, &t) != 0) {
    ++c_.errors;
    c_.last_errno = errno;
    return last_utc_;
  }
  last_utc_ = to_ns(t);
  return last_utc_;
}

hal::Status PosixClock::sleep_until(hal::MonoNs deadline) {
  ++c_.sleeps;
  if (deadline <= now()) {
    ++c_.past_deadlines;
    return hal::Status::kOk;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(deadline % kNsPerSecond);
  for (;;) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) return hal::Status::kOk;
    if (rc == EINTR) continue;  // absolute deadline: retrying cannot drift
    ++c_.errors;
    c_.last_errno = rc;
    return hal::Status::kError;
  }
}

}  // namespace bins::hal_linux
