#pragma once
// hal::Clock on Linux: CLOCK_MONOTONIC for now()/sleep_until(), CLOCK_REALTIME
// for utc_now(). sleep_until() uses clock_nanosleep(TIMER_ABSTIME) and
// retries on EINTR, so a signal never shortens a tick; a deadline already
// past returns at once and is counted. No heap; not thread-safe (counters).
#include <cstdint>
#include <ctime>

#include "bins/hal/clock.hpp"

namespace bins::hal_linux {

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;
// ns of a timespec of any Linux clock (no overflow before the year 2262).
inline std::int64_t to_ns(const timespec& t) { return static_cast<std::int64_t>(t.tv_sec) * kNsPerSecond + t.tv_nsec; }

class PosixClock final : public hal::Clock {
 public:
  hal::MonoNs now() override;
  hal::UtcNs utc_now() override;
  hal::Status sleep_until(hal::MonoNs deadline) override;
  const hal::ClockCounters& counters() const override { return c_; }

 private:
  hal::MonoNs last_now_ = 0;
  hal::UtcNs last_utc_ = 0;
  hal::ClockCounters c_{};
};

}  // namespace bins::hal_linux
