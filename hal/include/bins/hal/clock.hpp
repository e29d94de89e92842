#pragma once
// Time source of the executive. All firmware time comes through here: no
// firmware code reads a system clock directly, so the sim backend can run the
// loop deterministically and faster than real time.
#include <cstdint>

#include "bins/hal/status.hpp"

namespace bins::hal {

struct ClockCounters {
  std::uint64_t sleeps = 0;          // sleep_until calls
  std::uint64_t past_deadlines = 0;  // sleep_until called with a deadline already past
  std::uint64_t errors = 0;          // clock_nanosleep/clock_gettime failures
  int last_errno = 0;
};

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic time, ns. Never goes backwards. Does not block.
  virtual MonoNs now() = 0;
  // UTC, ns since the Unix epoch (used for visibility flags only). Does not block.
  virtual UtcNs utc_now() = 0;
  // Blocks until the absolute monotonic deadline (TIMER_ABSTIME semantics;
  // EINTR is retried internally). Returns kOk, also when the deadline has
  // already passed (counted in past_deadlines); kError on clock failure.
  virtual Status sleep_until(MonoNs deadline) = 0;
  virtual const ClockCounters& counters() const = 0;
};

}  // namespace bins::hal
