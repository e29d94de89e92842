#pragma once
// Executive modes and health bits. The numbers are the wire values: Mode goes
// into the status frame's 2-bit Mode signal (values 0..3: a fifth mode needs
// a wider signal), HealthBit n is bit n of the status frame's 18-bit Health
// field (see firmware/protocol/bins.dbc) and of hal::EstimateMessage::health.
// Never renumber; append. All 18 wire bits are assigned: a new bit needs a
// wider Health signal.
#include <cstdint>

namespace bins {

enum class Mode : std::uint8_t {
  kInit = 0,      // no valid sample yet
  kAlign = 1,     // on the pad: vehicle still, bias/drift being estimated
  kNavigate = 2,  // in flight, estimates valid
  kDegraded = 3,  // sensor silent or persistently rejected; estimates coast
};

constexpr const char* to_string(Mode m) {
  switch (m) {
    case Mode::kInit: return "INIT";
    case Mode::kAlign: return "ALIGN";
    case Mode::kNavigate: return "NAVIGATE";
    case Mode::kDegraded: return "DEGRADED";
  }
  return "?";
}

enum HealthBit : std::uint32_t {
  kHealthSensorSilent = 0,     // no valid sample for >= executive.silence_limit_samples
  kHealthRejecting = 1,        // >= executive.reject_limit_samples consecutive rejections
  kHealthOutlierRejected = 2,  // a sample failed the innovation gate this tick
  kHealthSequenceError = 3,    // gap, duplicate or out-of-order sequence this tick
  kHealthTransportError = 4,   // CRC / DLC / bus error frames seen this tick
  kHealthOverrun = 5,          // previous cycle took longer than the period
  kHealthSlip = 6,             // a deadline was missed (one or more ticks skipped)
  kHealthTxError = 7,          // previous publish failed (tx full / down)
  kHealthBusDown = 8,          // gyro interface down or gone
  kHealthFilterReopened = 9,   // filter re-opened its covariance (step detected / restart)
  kHealthNotAligned = 10,      // pad alignment not yet complete (informational)
  kHealthScheduleStale = 11,   // visibility schedule does not cover now
  kHealthInvalidSample = 12,   // non-finite or out-of-range sample this tick
  kHealthFilterFault = 13,     // numerical repair (non-SPD covariance) this tick
  kHealthDroppedFrames = 14,   // receive queue overflow seen this tick
  kHealthTleStale = 15,        // a mapped satellite's TLE epoch is beyond visibility.max_tle_age_h (informational)
  kHealthManoeuvre = 16,       // the flight filter sees the vehicle off its programme (informational)
  kHealthRestarted = 17,       // in flight since start-up without seeing lift-off: resumed from the restart
                               // record, or (with not_aligned) lift-off time unknown (informational)
  kNumHealthBits = 18,
};
inline constexpr std::uint32_t kHealthWireBits = 18;  // BinsStatus.Health width
static_assert(kNumHealthBits <= kHealthWireBits, "every health bit must fit the status frame");

constexpr std::uint32_t health_mask(HealthBit b) { return 1u << static_cast<std::uint32_t>(b); }

// Bits that make the "healthy" discrete output go low.
inline constexpr std::uint32_t kHealthFaultMask = health_mask(kHealthSensorSilent) | health_mask(kHealthRejecting) |
                                                  health_mask(kHealthBusDown) | health_mask(kHealthFilterFault) |
                                                  health_mask(kHealthSlip) | health_mask(kHealthOverrun);

constexpr const char* health_bit_name(std::uint32_t bit) {
  constexpr const char* kNames[kNumHealthBits] = {
      "sensor_silent",  "rejecting",    "outlier_rejected", "sequence_error",  "transport_error", "overrun",
      "slip",           "tx_error",     "bus_down",         "filter_reopened", "not_aligned",     "schedule_stale",
      "invalid_sample", "filter_fault", "dropped_frames",   "tle_stale",       "manoeuvre",       "restarted"};
  return bit < kNumHealthBits ? kNames[bit] : "?";
}

}  // namespace bins
