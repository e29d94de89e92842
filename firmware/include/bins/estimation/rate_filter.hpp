#pragma once
// Common interface of the angular-rate filters (paper, flight).
//
// Contract:
//  - step() is one predict followed by one update with the given sample (paper
//    eq. 1-5 order); a sample that is rejected (non-finite, gated) leaves the
//    state predicted only. step() with has_measurement=false is predict only.
//  - Units: deg/s for rates, s for time. Frames: instrument axes.
//  - No heap, no exceptions, bounded work. Objects are created at init.
#include <cstdint>

#include "bins/core/types.hpp"

namespace bins {

enum class FilterKind : std::uint8_t { kPaper = 0, kFlight = 1 };

constexpr const char* to_string(FilterKind k) {
  switch (k) {
    case FilterKind::kPaper: return "paper";
    case FilterKind::kFlight: return "flight";
  }
  return "?";
}

struct FilterInput {
  double t_s = 0.0;            // sample time since the sensor's power-on (first sample: one period), s
  double flight_time_s = 0.0;  // time from lift-off, s; meaningful only if in_flight
  bool in_flight = false;      // lift-off has happened
  bool has_measurement = true;
  Vec3 z_dps = Vec3::Zero();  // measured rate (raw; calibration is the filter's job)
};

enum class StepResult : std::uint8_t {
  kAccepted = 0,
  kRejectedInvalid = 1,  // non-finite or out-of-range input
  kRejectedGate = 2,     // chi-square innovation gate
  kPredictOnly = 3,      // no measurement given
};

struct FilterCounters {
  std::uint64_t steps = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected_invalid = 0;
  std::uint64_t rejected_gate = 0;
  std::uint64_t reopenings = 0;          // covariance re-opened (stage restart / step detected)
  std::uint64_t covariance_repairs = 0;  // bounding/non-finite/negative-variance fixes
  std::uint64_t manoeuvre_entries = 0;   // flight: times manoeuvre() became true
};

// What a filter keeps from the pad alignment, per instrument axis (the
// quiet model's state at lift-off; flight_filter.hpp): the gyro bias (after
// the calibration's nominal bias), the drift coefficient and their
// covariance. Saved in the restart record (executive/restart_record.hpp).
struct AlignmentState {
  Vec3 bias_dps = Vec3::Zero();
  Vec3 drift = Vec3::Zero();  // deg/sqrt(s)
  Vec3 bias_var_dps2 = Vec3::Zero();
  Vec3 drift_var = Vec3::Zero();       // (deg/sqrt(s))^2
  Vec3 bias_drift_cov = Vec3::Zero();  // deg^2/s^1.5
};

// Start in flight without having seen lift-off (a restarted firmware).
struct FlightResume {
  // true: lift-off time and alignment known (restart record): the programme
  // is followed from flight time flight_time_s on. false: lift-off time
  // unknown: the programme's steps are not applied, the bias is the
  // calibration's nominal with the turn-on and in-run uncertainty.
  bool liftoff_known = false;
  double flight_time_s = 0.0;  // lift-off to the resume, s (liftoff_known)
  bool has_alignment = false;  // align is the pad alignment (liftoff_known)
  AlignmentState align{};
};

class RateFilter {
 public:
  virtual ~RateFilter() = default;
  virtual FilterKind kind() const = 0;
  // Back to the initial state (power-on). Counters are kept.
  virtual void reset() = 0;
  // Lift-off seen (flight time 0 at the given power-on time).
  virtual void on_liftoff(double t_s) = 0;
  virtual StepResult step(const FilterInput& in) = 0;
  // Estimated rate and its published covariance (consider terms included).
  virtual Vec3 rate_dps() const = 0;
  virtual Mat3 rate_covariance_dps2() const = 0;
  // The published sigma: sqrt of the covariance's diagonal (a negative as 0).
  // A filter that keeps its variances may override it with sigma_of() of them
  // (the same values without building the 3x3 on every publish).
  virtual Vec3 sigma_dps() const { return sigma_of(rate_covariance_dps2().diagonal()); }
  static Vec3 sigma_of(const Vec3& variance_dps2) { return variance_dps2.cwiseMax(0.0).cwiseSqrt(); }
  // True when the pad alignment has converged (flight filters); paper: always.
  virtual bool aligned() const = 0;
  // True if the last step re-opened the covariance (restart / persistent motion).
  virtual bool reopened_last_step() const = 0;
  // True while the filter sees the vehicle manoeuvring (off its programme).
  virtual bool manoeuvre() const { return false; }
  virtual const FilterCounters& counters() const = 0;
  // The alignment the filter took into flight at lift-off: false (out
  // unchanged) before lift-off or for a filter without one (paper).
  virtual bool liftoff_alignment(AlignmentState& out) const {
    (void)out;
    return false;
  }
  // Back to power-on, then in flight as `r` says; the next step()s carry
  // in_flight. Init-time (start-up), no heap. Default: reset() only (the
  // steps' in_flight/flight_time_s do the rest).
  virtual void resume_in_flight(const FlightResume& r) {
    (void)r;
    reset();
  }
};

}  // namespace bins
