#pragma once
// Pieces shared by the rate filters: configuration status, the program-event
// tracker and small numeric guards. Header-only, no heap, no exceptions.
#include <Eigen/LU>
#include <cmath>
#include <cstdint>

#include "bins/core/types.hpp"
#include "bins/estimation/flight_program.hpp"

namespace bins {

// Result of RateFilter configure(); on anything but kOk the filter keeps its
// previous (valid) configuration.
enum class FilterConfigStatus : std::uint8_t {
  kOk = 0,
  kBadNoise = 1,        // a noise/variance parameter is non-finite, negative or zero where it must be > 0
  kBadRate = 2,         // an initial/Earth rate is non-finite or out of range
  kBadCalibration = 3,  // calibration matrix non-finite or |det| < 0.5, or bias non-finite
  kBadProgram = 4,      // program stages not increasing from 0, non-finite, or too many
  kBadThreshold = 5,    // gate/GLR/bound thresholds out of range
};

constexpr const char* to_string(FilterConfigStatus s) {
  switch (s) {
    case FilterConfigStatus::kOk: return "ok";
    case FilterConfigStatus::kBadNoise: return "bad noise parameter";
    case FilterConfigStatus::kBadRate: return "bad rate parameter";
    case FilterConfigStatus::kBadCalibration: return "bad calibration";
    case FilterConfigStatus::kBadProgram: return "bad flight program";
    case FilterConfigStatus::kBadThreshold: return "bad threshold";
  }
  return "?";
}

namespace est_detail {

inline bool finite_in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// Every element finite and within +-max_abs (finite): one quiet compare per
// element (false for NaN without raising FE_INVALID; inf is beyond max_abs).
inline bool finite_vec(const Vec3& v, double max_abs) {
  return std::islessequal(std::abs(v[0]), max_abs) && std::islessequal(std::abs(v[1]), max_abs) &&
         std::islessequal(std::abs(v[2]), max_abs);
}

inline bool program_ok(const FlightProgram& p) {
  if (p.num_stages == 0 || p.num_stages > FlightProgram::kMaxStages) return false;
  if (p.stages[0].start_s != 0.0) return false;
  for (std::size_t i = 0; i < p.num_stages; ++i) {
    if (!std::isfinite(p.stages[i].start_s) || !finite_vec(p.stages[i].rate_dps, 1e4)) return false;
    if (i > 0 && !(p.stages[i].start_s > p.stages[i - 1].start_s)) return false;
  }
  return true;
}

// Calibration matrix inverse; false if non-finite or |det| < 0.5.
inline bool calibration_inverse(const Mat3& m, const Vec3& bias, Mat3& inv) {
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(m.data()[i]) || std::abs(m.data()[i]) > 10.0) return false;
  }
  if (!finite_vec(bias, 1e3)) return false;
  const double det = m.determinant();
  if (!(std::abs(det) >= 0.5)) return false;
  inv = m.inverse();
  return true;
}

// Tracks the active program stage from the flight time of each sample and
// reports the first sample of each new stage (lift-off = entering stage 0).
class StageTracker {
 public:
  void reset() { stage_ = -1; }
  // As if every stage had been entered: no further events (the programme is
  // not followed, e.g. a flight resumed with its lift-off time unknown).
  void finish(const FlightProgram& p) { stage_ = static_cast<int>(p.num_stages) - 1; }
  // As if the stages up to the one at flight_time_s had been entered (a
  // resumed flight); returns that stage.
  int enter(const FlightProgram& p, double flight_time_s) {
    stage_ = p.stage_at(flight_time_s);
    return stage_;
  }
  // Returns true when `in_flight`/`flight_time_s` put the sample in a later
  // stage than the previous sample (new stage index in stage()).
  bool advance(const FlightProgram& p, bool in_flight, double flight_time_s) {
    if (!in_flight || !std::isfinite(flight_time_s)) return false;
    // Stage starts are strictly increasing (program_ok), so a later stage
    // begins only once the next start is reached: no scan before that.
    const auto next = static_cast<std::size_t>(stage_) + 1;
    if (next >= p.num_stages || !(flight_time_s >= p.stages[next].start_s)) return false;
    const int s = p.stage_at(flight_time_s);
    if (s > stage_) {
      stage_ = s;
      return true;
    }
    return false;
  }
  int stage() const { return stage_; }

 private:
  int stage_ = -1;
};

}  // namespace est_detail
}  // namespace bins
