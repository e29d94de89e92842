#pragma once
// Virtual clock: time advances only when the loop sleeps, so a whole flight
// runs deterministically and as fast as the CPU allows.
#include "bins/hal/clock.hpp"

namespace bins::sim {

class SimClock final : public hal::Clock {
 public:
  explicit SimClock(hal::MonoNs start_ns = 0, hal::UtcNs utc_at_start_ns = 0)
      : now_(start_ns), utc_offset_(utc_at_start_ns - start_ns) {}
  hal::MonoNs now() override { return now_; }
  hal::UtcNs utc_now() override { return now_ + utc_offset_; }
  hal::Status sleep_until(hal::MonoNs deadline) override {
    ++c_.sleeps;
    if (deadline < now_) ++c_.past_deadlines;
    else now_ = deadline;
    return hal::Status::kOk;
  }
  const hal::ClockCounters& counters() const override { return c_; }
  // Tests: let time pass without a sleep (e.g. to model a long cycle).
  void advance(std::int64_t ns) { now_ += ns; }

 private:
  hal::MonoNs now_;
  std::int64_t utc_offset_;
  hal::ClockCounters c_{};
};

}  // namespace bins::sim
