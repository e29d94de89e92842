#pragma once
// hal::Clock on Linux: CLOCK_MONOTONIC for now()/sleep_until(), CLOCK_REALTIME
// for utc_now(). sleep_until() uses clock_nanosleep(TIMER_ABSTIME) and
// retries on EINTR, so a signal never shortens a tick; a deadline already
// past returns at once and is counted. No heap; not thread-safe (counters).
#include "bins/hal/clock.hpp"

namespace bins::hal_linux {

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
