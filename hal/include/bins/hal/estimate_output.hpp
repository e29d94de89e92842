#pragma once
// Where the executive publishes one estimate per tick (CAN frames, a recorder
// in sim). publish() never blocks: a full transmit queue drops and counts.
#include <array>
#include <cstdint>

#include "bins/hal/status.hpp"

namespace bins::hal {

struct EstimateMessage {
  MonoNs t_ns = 0;                    // time of the newest sample folded in (or tick time)
  std::uint32_t tick = 0;             // executive tick counter
  double flight_time_s = 0.0;         // time from lift-off (negative on the pad; NaN before)
  std::array<double, 3> rate_dps{};   // estimated rate, instrument axes, deg/s
  std::array<double, 3> sigma_dps{};  // published 1-sigma per axis, deg/s
  std::uint8_t mode = 0;              // bins::Mode
  std::uint32_t health = 0;           // bins::HealthBit bitfield
  std::uint32_t visibility = 0;       // 32 ground-station visibility flags
  std::uint32_t slips = 0;            // loop counters (saturating copies)
  std::uint32_t overruns = 0;
  std::uint32_t rejected_samples = 0;
  std::uint32_t dropped_frames = 0;
  bool has_sample = false;  // a sample was folded in this tick
  // The tick's replay record (BinsTick/BinsStart, firmware/protocol/README.md):
  MonoNs start_ns = 0;               // the executive's time origin (of every filter time), Clock base
  std::uint32_t frames_read = 0;     // GyroInputCounters::frames_received at publish (wrapping copy)
  std::uint32_t drain_frames = 0;    // of which read during this tick's drain (after the command poll)
  std::uint32_t samples_polled = 0;  // samples the gyro input returned since start (wrapping copy)
};

struct EstimateOutputCounters {
  std::uint64_t published = 0;
  std::uint64_t tx_full = 0;  // ENOBUFS/EAGAIN: frame dropped
  std::uint64_t tx_down = 0;  // ENETDOWN/ENODEV
  std::uint64_t tx_errors = 0;
  int last_errno = 0;
};

class EstimateOutput {
 public:
  virtual ~EstimateOutput() = default;
  virtual Status publish(const EstimateMessage& msg) = 0;
  virtual const EstimateOutputCounters& counters() const = 0;
};

}  // namespace bins::hal
