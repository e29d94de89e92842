#pragma once
// Visibility flags for the executive loop (bins::FlagSource).
//
// Config (VisibilityParams, [visibility] in the TOML): TLE files, stations,
// and which (satellite, station) pairs drive which of the 32 flag bits
// (several pairs may drive one bit: OR). At start-up (init) the schedule of
// the mapped pairs over [now, now + horizon] is computed with the fast
// method. When less than `refresh_lead_h` of it remains, service() builds the
// next one in bounded slices — one slice is one (pair, 1 h) search, and a
// call runs slices until its propagation allowance (min of
// max_propagations_per_service and budget_ns / propagation_cost_ns) is used,
// then returns — and swaps it in when complete. flags() is O(1) amortised
// (a cursor over the active change list; a backwards time step re-seeks by
// binary search, counted), allocation-free and never blocks.
// Bad input at init (unreadable file, bad TLE entries, unknown names in the
// mapping, SGP4 epoch errors) is reported in InitReport; bad TLE entries and
// SGP4-rejected satellites are skipped (their pairs stay 0), unknown names
// and a schedule that cannot be built fail init. A satellite that cannot be
// propagated during a refresh is reported (counters) and its flags stay 0.
// Fixed capacity, no heap after init (the object itself is large: allocate it
// once at init, e.g. static storage).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bins/executive/flag_source.hpp"
#include "bins/visibility/constellation.hpp"
#include "bins/visibility/schedule.hpp"

namespace bins::config {
class TableReader;
}

namespace bins::visibility {

inline constexpr std::size_t kMaxFlagPairs = 128;
inline constexpr std::size_t kMaxFlagEvents = 16384;  // flag changes per horizon
inline constexpr double kSliceS = 3600.0;

struct VisibilityStationParams {
  std::string name;
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0, mask_deg = 5.0;
};
struct VisibilityFlagParams {
  std::string satellite;  // TLE name line (trimmed) or catalogue number
  std::string station;
  std::uint32_t bit = 0;  // 0..31
};
struct VisibilityParams {
  bool enabled = false;
  std::vector<std::string> tle_files;
  std::vector<VisibilityStationParams> stations;
  std::vector<VisibilityFlagParams> flags;
  double horizon_h = 24.0;            // [1, 168]
  double refresh_lead_h = 12.0;       // start the next schedule this long before the end; (0, horizon)
  std::uint32_t max_propagations_per_service = 400;  // [10, 100000]
  double propagation_cost_ns = 5000.0;  // target estimate used to turn budget_ns into propagations
};

// [visibility] section; keys: enabled, tle_files, horizon_h, refresh_lead_h,
// max_propagations_per_service, propagation_cost_ns, [[visibility.station]]
// {name, lat_deg, lon_deg, alt_m, mask_deg}, [[visibility.flag]]
// {satellite, station, bit}. Range-checked; unknown keys rejected.
void load_visibility_section(bins::config::TableReader& root, VisibilityParams& p);

struct InitReport {
  bool ok = false;
  std::string error;                  // fatal (ok == false)
  std::vector<std::string> warnings;  // rejected entries (bad TLEs, SGP4 epoch errors)
};

struct FlagSourceCounters {
  std::uint64_t flag_calls = 0;
  std::uint64_t invalid_lookups = 0;     // now outside the active schedule
  std::uint64_t backward_seeks = 0;      // time went backwards: binary search
  std::uint64_t refreshes_started = 0;
  std::uint64_t refreshes_completed = 0;
  std::uint64_t service_calls = 0;
  std::uint64_t slices = 0;
  std::uint64_t propagations = 0;
  std::uint64_t max_slice_propagations = 0;    // worst single slice
  std::uint64_t max_service_propagations = 0;  // worst single service() call
  std::uint64_t sat_failures = 0;              // satellites that failed to propagate
  std::uint64_t capacity_errors = 0;
};

class VisibilityFlagSource final : public FlagSource {
 public:
  // `tle_texts[i]` is the content of p.tle_files[i] (see read_tle_files).
  // Computes the first schedule from `now` (not sliced: start-up).
  InitReport init(const VisibilityParams& p, const std::vector<std::string>& tle_texts, hal::UtcNs now);

  std::uint32_t flags(hal::UtcNs now, bool& valid) override;
  void service(hal::UtcNs now, std::int64_t budget_ns) override;

  const FlagSourceCounters& counters() const { return c_; }
  bool refreshing() const { return building_; }
  double active_start_s() const { return act().start; }
  double active_stop_s() const { return act().stop; }
  std::size_t pair_count() const { return npairs_; }
  const Constellation& constellation() const { return con_; }

 private:
  struct Event {
    double t;
    std::uint32_t mask;  // flags from t on
  };
  struct Table {
    Event ev[kMaxFlagEvents];
    std::size_t n = 0;
    double start = 0, stop = 0;
    std::size_t cursor = 0;
  };
  struct Pair {
    std::uint16_t sat, station;
    std::uint8_t bit;
  };
  const Table& act() const { return tables_[active_]; }
  void begin_build(double start);
  bool run_slice();  // false when the build is complete
  void finish_build();

  VisibilityParams p_;
  Constellation con_;
  Station st_[kMaxStations];
  std::size_t nst_ = 0;
  Pair pairs_[kMaxFlagPairs];
  std::size_t npairs_ = 0;
  Scheduler sched_;
  WindowList build_;
  std::size_t build_win_start_[kMaxFlagPairs] = {};
  struct RawEvent {
    double t;
    std::uint8_t bit;
    std::int8_t delta;
  };
  RawEvent raw_[kMaxFlagEvents];
  Table tables_[2];
  int active_ = 0;
  bool have_active_ = false;
  bool building_ = false;
  std::size_t bpair_ = 0, bslice_ = 0, nslices_ = 0;
  bool prepared_ = false;
  double bstart_ = 0, bstop_ = 0;
  FlagSourceCounters c_;
};

// Reads each file of p.tle_files (init only). False + message on failure.
bool read_tle_files(const VisibilityParams& p, std::vector<std::string>& texts, std::string& error);

}  // namespace bins::visibility
