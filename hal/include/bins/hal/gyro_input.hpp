#pragma once
// Rate-gyro input. A backend delivers decoded samples; it never blocks, never
// allocates after init and keeps transport-level counters (SampleWait below is
// the one bounded wait, for the executive's capture window). Sequence checks,
// range checks and outlier rejection are the firmware's job (executive),
// so every backend gets the same validation.
#include <array>
#include <cstdint>

#include "bins/hal/status.hpp"

namespace bins::hal {

struct GyroSample {
  // Time of measurement (kernel receive timestamp for CAN; virtual time in sim),
  // on the Clock's monotonic base, ns.
  MonoNs t_ns = 0;
  // Sensor sequence counter as received (the CAN frame carries 8 bits; backends
  // widen it without loss of the low bits). Wraps.
  std::uint32_t seq = 0;
  // Angular rate, instrument axes x, y, z, deg/s, as measured (uncompensated).
  std::array<double, 3> rate_dps{};
};

struct GyroInputCounters {
  std::uint64_t frames_received = 0;  // every frame read for this input
  std::uint64_t samples_ok = 0;       // samples handed to the caller
  std::uint64_t bad_crc = 0;
  std::uint64_t bad_length = 0;        // wrong DLC
  std::uint64_t unknown_id = 0;        // frames not for us (user-space filter)
  std::uint64_t dropped_overflow = 0;  // lost in the kernel/ring (SO_RXQ_OVFL)
  std::uint64_t bus_errors = 0;        // error frames (bus-off, passive, ctrl)
  std::uint64_t io_errors = 0;
  std::uint64_t reopen_count = 0;  // ENODEV recoveries
  int last_errno = 0;
};

class GyroInput {
 public:
  virtual ~GyroInput() = default;
  // Returns kOk and one sample, kEmpty when none is waiting, kDown/kNoDevice
  // when the interface is gone (the backend keeps trying to recover on later
  // calls), kError otherwise. Samples come in arrival order.
  virtual Status poll(GyroSample& out) = 0;
  virtual const GyroInputCounters& counters() const = 0;
};

// Capture window of the phase-locked loop: right after its deadline the
// executive waits, bounded, for this period's sample, so the sample is folded
// in about one wake-up after it arrives instead of one period later. A backend
// that knows arrival times implements it; the executive phase-locks its tick
// grid only to an input wired with one.
class SampleWait {
 public:
  virtual ~SampleWait() = default;
  // Non-blocking: true when a sample stamped at or after t_min_ns is queued.
  virtual bool sample_waiting(MonoNs t_min_ns) = 0;
  // Blocks until input may have arrived or until the absolute monotonic
  // deadline until_ns, whichever is first; never beyond until_ns.
  virtual void wait_input(MonoNs until_ns) = 0;
};

}  // namespace bins::hal
