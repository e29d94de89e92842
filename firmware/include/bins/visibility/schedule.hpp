#pragma once
// Visibility windows (AOS/LOS) of every (satellite, station) pair over a span.
//
// Two methods, same refinement:
//  - scan: every satellite propagated at a fixed 1 s step (one propagation
//    serves all stations); a sign change of (elevation - mask) is refined by
//    Brent's root finder to <= 1 ms; a sampled local maximum below the mask
//    is refined by Brent's minimiser (grazing windows shorter than the step).
//  - fast (Lurie & Labutkina 2012, made exact): for each plane family and
//    station, the intervals in which the reference plane's trajectory can be
//    seen (|angle(station, plane)| <= lambda_max + margin, evaluated from mean
//    elements, no propagation) are computed once and shifted in time by
//    dRAAN / (earth rate - node rate) for every other plane; each satellite is
//    then searched only inside its plane's intervals, with a step bounded by
//    the angular distance to the visibility cone divided by the largest
//    possible angular rate (so no entry into the cone can be stepped over;
//    far from the cone the step approaches half an orbital period), and a
//    fine step (period/200) near the cone, with the same refinement as scan.
//    Every bound used by the pruning (radius range, angular rate, out-of-plane
//    distance) is re-checked at every propagation; a violation is counted in
//    ScheduleCounters::margin_violations (the tests require zero).
// Windows open at the span's start / still open at its end are clipped and
// flagged. Each window carries the time and value of maximum elevation.
// Fixed capacity; no heap. See frames.hpp for the frame/time conventions.
#include <cstddef>
#include <cstdint>

#include "bins/visibility/constellation.hpp"
#include "bins/visibility/frames.hpp"

namespace bins::visibility {

inline constexpr std::size_t kMaxStations = 16;
inline constexpr std::size_t kMaxWindows = 32768;
inline constexpr std::size_t kMaxIntervalPool = 32768;
inline constexpr double kMaxSpanS = 31.0 * 86400.0;
inline constexpr double kRootTolS = 1e-3;  // AOS/LOS bracket width at the end of refinement
inline constexpr double kMaxTolS = 0.05;   // max-elevation time tolerance

struct Window {
  std::uint16_t sat = 0, station = 0;
  double aos_s = 0, los_s = 0;  // UTC, unix seconds
  double max_el_time_s = 0;
  double max_el_deg = 0;
  bool aos_clipped = false, los_clipped = false;
};

class WindowList {
 public:
  bool push(const Window& w);
  void clear() {
    n_ = 0;
    overflow_ = false;
  }
  void truncate(std::size_t n) {
    if (n < n_) n_ = n;
  }
  void sort();  // by aos, then sat, then station
  std::size_t size() const { return n_; }
  bool overflow() const { return overflow_; }
  const Window& operator[](std::size_t i) const { return w_[i]; }
  Window& operator[](std::size_t i) { return w_[i]; }

 private:
  Window w_[kMaxWindows];
  std::size_t n_ = 0;
  bool overflow_ = false;
};

struct ScheduleCounters {
  std::uint64_t propagations = 0;       // SGP4 calls
  std::uint64_t plane_evaluations = 0;  // mean-element plane-angle evaluations (no SGP4)
  std::uint64_t root_refinements = 0;
  std::uint64_t max_refinements = 0;
  std::uint64_t margin_violations = 0;  // a pruning bound was found exceeded
};

enum class ScheduleStatus : std::uint8_t {
  kOk = 0,
  kBadSpan,    // stop <= start, non-finite, or longer than kMaxSpanS
  kCapacity,   // window list or interval pool full (windows dropped)
  kSgp4Error,  // a satellite failed to propagate inside the span (decayed...)
  kNoInput,    // no satellites or no stations, or too many stations
};
const char* to_string(ScheduleStatus s);

struct ScheduleFault {
  std::uint16_t sat = 0;
  double t_s = 0;
  Sgp4Error error = Sgp4Error::kNone;
};

class Scheduler {  // NOLINT(cppcoreguidelines-pro-type-member-init): pool_ read below pool_n_ only
 public:
  // Both arrays must outlive the scheduler. `c` must be grouped (group()).
  ScheduleStatus bind(const Constellation* c, const Station* stations, std::size_t n_stations);

  ScheduleStatus scan(double start_s, double stop_s, WindowList& out);
  ScheduleStatus fast(double start_s, double stop_s, WindowList& out);

  // Sliced use (flag source): prepare the plane intervals for a span, then
  // search pairs one at a time. prepare_fast costs no propagation.
  ScheduleStatus prepare_fast(double start_s, double stop_s);
  ScheduleStatus fast_pair(std::size_t i, std::size_t k, WindowList& out);  // satellite i, station k
  // Only [lo, hi] (inside the prepared span); windows crossing lo or hi are
  // clipped there and flagged (the caller merges adjacent slices).
  ScheduleStatus fast_pair(std::size_t i, std::size_t k, WindowList& out, double lo, double hi);
  double span_start() const { return start_; }
  double span_stop() const { return stop_; }

  const ScheduleCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = {}; }
  const ScheduleFault& fault() const { return fault_; }

  struct Sample {
    double t = 0, el = 0, lam = 0, eld = 0;  // eld: d(el)/dt, rad/s
    double du = 0;                           // in-plane angle station-projection -> satellite, [0, 2pi)
  };
  struct Bounds {  // per satellite
    double r_min_km = 0, r_max_km = 0, omega_max = 0, h_near_s = 0, out_of_plane_rad = 0;
    double sin_incl = 0, cos_incl = 1, sin_out_of_plane = 0;  // precomputed for eval_state
  };

 private:
  struct Tracker;
  bool eval(std::size_t sat, std::size_t st, double t, Sample& s);
  // `h_ecef` (optional): the mean-plane normal, Earth-fixed.
  bool eval_state(std::size_t sat, double t, Vec3d& ecef, Vec3d& ve, Vec3d& r, Vec3d& v, Vec3d* h_ecef = nullptr);
  double lambda_limit(std::size_t sat, std::size_t st) const;
  ScheduleStatus plane_intervals(std::size_t fam, std::size_t st, double a, double b);
  void plane_normal_ecef(std::size_t sat, double t, Vec3d& h) const;

  const Constellation* c_ = nullptr;
  const Station* st_ = nullptr;
  std::size_t nst_ = 0;
  Bounds bounds_[kMaxSatellites];
  double start_ = 0, stop_ = 0;
  // Reference-plane intervals per (family, station): [off, off+count) in pool.
  struct Span {
    double a, b;
  };
  Span pool_[kMaxIntervalPool];
  std::size_t pool_n_ = 0;
  std::uint32_t ref_off_[kMaxSatellites][kMaxStations] = {};
  std::uint32_t ref_cnt_[kMaxSatellites][kMaxStations] = {};
  bool pool_overflow_ = false;
  bool sat_failed_[kMaxSatellites] = {};
  ScheduleCounters counters_;
  ScheduleFault fault_;
};

// "2026-12-14T08:24:47.739Z" (24 chars + NUL) from unix seconds.
void format_iso8601_ms(double unix_s, char out[25]);
// Parses "YYYY-MM-DDTHH:MM[:SS[.fff]][Z]" as UTC. False on any format/range error.
bool parse_iso8601(const char* s, double& unix_s);

}  // namespace bins::visibility
