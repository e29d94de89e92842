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
//
// TLE updates in service (request_reload(); bins-fw calls it on SIGHUP): the
// files of p.tle_files are read again, parsed and checked, and the new set's
// schedule is built, all in service() slices: a read slice is one open(2) +
// fstat(2) or one read(2) of at most kReadChunkBytes from a regular file
// opened O_NONBLOCK (FIFOs and devices are refused: they could block); a
// parse slice parses and SGP4-initialises at most kParsePerSlice TLEs; then
// one mapping slice and the schedule slices above. The new set goes into a
// second element set and the inactive change list, both part of this object,
// and replaces the old one at the end of the service() call that completes it
// (a tick boundary: the next flags() sees the whole new set, never part of
// it). The update is all or nothing: a bad entry (checksum, field format or
// range, missing line), a duplicate name, an SGP4 epoch error, more than
// kMaxSatellites, a mapped satellite absent from the new files, a file that
// cannot be opened / is not regular / holds more than kMaxTleTextBytes in
// all, or a schedule that cannot be built (capacity, a mapped satellite that
// cannot be propagated over the horizon) rejects it: the old set stays in
// service, the error (file:line, TLE line and field) is kept in
// last_reload_error(), counted and warned. A request during an update is
// coalesced into one more update after it. Replace the files atomically
// (write a temporary file, rename(2) it over the old one), then request: a
// file caught half-written is rejected as a whole, never half-used.
//
// TLE age: the TLE of a mapped satellite whose epoch is more than
// max_tle_age_h away from now (older, or that far in the future) is stale:
// its flag bits are still published, stale_mask() names them, health()
// raises kHealthTleStale, and a warning is given (at most every
// kStaleWarnIntervalS). Checked once per second of `now` in service().
//
// Warnings (stale TLEs, TLE updates taken or rejected) go to the WarningSink
// given to init (none: counters only), rate-limited per kind.
// Fixed capacity, no heap after init (the object itself is large: allocate it
// once at init, e.g. static storage).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bins/executive/flag_source.hpp"
#include "bins/visibility/constellation.hpp"
#include "bins/visibility/schedule.hpp"

namespace bins {
class WarningSink;  // bins/executive/executive.hpp
}
namespace bins::config {
class TableReader;
}

namespace bins::visibility {

inline constexpr std::size_t kMaxFlagPairs = 128;
inline constexpr std::size_t kMaxFlagEvents = 16384;  // flag changes per horizon
inline constexpr double kSliceS = 3600.0;
inline constexpr std::size_t kMaxTleFiles = 16;
inline constexpr std::size_t kMaxTleTextBytes = std::size_t{256} * 1024;  // all files of one set together
inline constexpr std::size_t kReadChunkBytes = std::size_t{16} * 1024;    // per read slice
inline constexpr std::size_t kParsePerSlice = 16;  // TLEs per parse slice (~15 us each with SGP4 init)
inline constexpr double kStaleWarnIntervalS = 600.0;
inline constexpr double kReloadWarnIntervalS = 1.0;

struct VisibilityStationParams {
  std::string name;
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0, mask_deg = 5.0;
  bool operator==(const VisibilityStationParams&) const = default;
};
struct VisibilityFlagParams {
  std::string satellite;  // TLE name line (trimmed) or catalogue number
  std::string station;
  std::uint32_t bit = 0;  // 0..31
  bool operator==(const VisibilityFlagParams&) const = default;
};
struct VisibilityParams {
  bool enabled = false;
  std::vector<std::string> tle_files;
  std::vector<VisibilityStationParams> stations;
  std::vector<VisibilityFlagParams> flags;
  double horizon_h = 24.0;                           // [1, 168]
  double refresh_lead_h = 12.0;                      // start the next schedule this long before the end; (0, horizon)
  std::uint32_t max_propagations_per_service = 400;  // [10, 100000]
  double propagation_cost_ns = 5000.0;               // target estimate used to turn budget_ns into propagations
  double max_tle_age_h = 72.0;                       // [1, 8760]: a TLE whose epoch is farther from now is stale
  bool operator==(const VisibilityParams&) const = default;
};

// [visibility] section; keys: enabled, tle_files, horizon_h, refresh_lead_h,
// max_propagations_per_service, propagation_cost_ns, max_tle_age_h,
// [[visibility.station]] {name, lat_deg, lon_deg, alt_m, mask_deg},
// [[visibility.flag]] {satellite, station, bit}. Range-checked; unknown keys
// rejected. A relative tle_files entry is taken relative to the directory of
// the config file (the reader's source name), so a config and its TLE files
// can be installed side by side.
void load_visibility_section(bins::config::TableReader& root, VisibilityParams& out);

struct InitReport {
  bool ok = false;
  std::string error;                  // fatal (ok == false)
  std::vector<std::string> warnings;  // rejected entries (bad TLEs, SGP4 epoch errors)
};

struct FlagSourceCounters {
  std::uint64_t flag_calls = 0;
  std::uint64_t invalid_lookups = 0;  // now outside the active schedule
  std::uint64_t backward_seeks = 0;   // time went backwards: binary search
  std::uint64_t refreshes_started = 0;
  std::uint64_t refreshes_completed = 0;
  std::uint64_t service_calls = 0;
  std::uint64_t slices = 0;
  std::uint64_t propagations = 0;
  std::uint64_t max_slice_propagations = 0;    // worst single slice
  std::uint64_t max_service_propagations = 0;  // worst single service() call
  std::uint64_t sat_failures = 0;              // satellites that failed to propagate
  std::uint64_t capacity_errors = 0;
  std::uint64_t refreshes_aborted = 0;  // horizon refresh given up for a TLE update
  // TLE updates
  std::uint64_t reloads_requested = 0;
  std::uint64_t reloads_coalesced = 0;  // requests folded into a pending update
  std::uint64_t reloads_accepted = 0;
  std::uint64_t reloads_rejected = 0;
  std::uint64_t reload_read_slices = 0;
  std::uint64_t reload_parse_slices = 0;
  std::uint64_t reload_bytes = 0;
  std::uint64_t stale_checks = 0;
  std::uint64_t warnings = 0;
  std::uint64_t warnings_suppressed = 0;  // by the rate limit
};

// raw_, text_ and tables_[].ev are read only below their counts (never
// zero-filled: 1 MB of untouched pages until used).
class VisibilityFlagSource final : public FlagSource {  // NOLINT(cppcoreguidelines-pro-type-member-init)
 public:
  VisibilityFlagSource() = default;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  ~VisibilityFlagSource() override;  // closes a TLE file left open by an unfinished update
  VisibilityFlagSource(const VisibilityFlagSource&) = delete;
  VisibilityFlagSource& operator=(const VisibilityFlagSource&) = delete;

  // `tle_texts[i]` is the content of p.tle_files[i] (see read_tle_files).
  // Computes the first schedule from `now` (not sliced: start-up). `warnings`
  // (optional, must outlive the object) receives the rate-limited warnings of
  // service(); init's own findings are in the report.
  InitReport init(const VisibilityParams& p, const std::vector<std::string>& tle_texts, hal::UtcNs now,
                  WarningSink* warnings = nullptr);

  std::uint32_t flags(hal::UtcNs now, bool& valid) override;
  void service(hal::UtcNs now, std::int64_t budget_ns) override;
  // kHealthTleStale while stale_mask() != 0.
  std::uint32_t health() const override;

  // Re-reads p.tle_files in the coming service() calls (see above). Cheap,
  // non-blocking, async-signal-unsafe only in the sense that it must be
  // called from the loop thread (bins-fw: its SIGHUP handler sets a flag).
  void request_reload();
  bool reload_in_progress() const { return rl_ != Reload::kIdle || rl_pending_; }
  // Last rejected update's reason ("" if none was rejected).
  const char* last_reload_error() const { return rl_error_; }
  std::uint32_t stale_mask() const { return stale_mask_; }

  const FlagSourceCounters& counters() const { return c_; }
  bool refreshing() const { return building_; }
  double active_start_s() const { return act().start; }
  double active_stop_s() const { return act().stop; }
  std::size_t pair_count() const { return sets_[cur_].npairs; }
  const Constellation& constellation() const { return sets_[cur_].con; }

 private:
  struct Event {
    double t;
    std::uint32_t mask;  // flags from t on
  };
  struct Table {  // NOLINT(cppcoreguidelines-pro-type-member-init): ev read below n only
    Event ev[kMaxFlagEvents];
    std::size_t n = 0;
    double start = 0, stop = 0;
    std::size_t cursor = 0;
  };
  struct Pair {
    std::uint16_t sat, station;
    std::uint8_t bit;
  };
  // A TLE set with its mapping onto the flag bits.
  struct ElementSet {
    Constellation con;
    Pair pairs[kMaxFlagPairs]{};
    double epoch_s[kMaxFlagPairs]{};  // the pair's TLE epoch, UTC
    std::size_t npairs = 0;
  };
  enum class Reload : std::uint8_t { kIdle, kRead, kParse, kMap, kBuild };
  enum WarnKind : std::uint8_t { kWarnStale = 0, kWarnReload = 1, kWarnKinds = 2 };

  const Table& act() const { return tables_[active_]; }
  void begin_build(double start, int set);
  bool run_slice();  // false when the build is complete
  void finish_build();
  bool collect_events(const ElementSet& set, std::size_t& n);
  void fill_table(Table& t, std::size_t n);
  void run_build(std::uint64_t allowance);
  bool map_flag(const ElementSet& e, std::size_t i, Pair& out) const;  // i: index in p_.flags
  void check_age(double now_s);
  void reload_slice(double now_s, std::uint64_t allowance);
  void read_slice();
  void parse_slice();
  void map_slice(double now_s);
  void reject(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  void warn(WarnKind k, double now_s, const char* fmt, ...) __attribute__((format(printf, 4, 5)));

  VisibilityParams p_;
  WarningSink* sink_ = nullptr;
  Station st_[kMaxStations];
  std::size_t nst_ = 0;
  std::uint16_t flag_station_[kMaxFlagPairs] = {};  // station index of p_.flags[i]
  ElementSet sets_[2];
  int cur_ = 0;   // set in service
  int bset_ = 0;  // set the build is for (cur_: horizon refresh; 1 - cur_: TLE update)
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
  bool build_failed_ = false;
  std::size_t bpair_ = 0, bslice_ = 0, nslices_ = 0;
  bool prepared_ = false;
  double bstart_ = 0, bstop_ = 0;
  double now_s_ = 0;  // of the current init / service() call
  // TLE update
  Reload rl_ = Reload::kIdle;
  bool rl_pending_ = false;
  std::size_t rl_file_ = 0;
  int rl_fd_ = -1;
  TleCursor rl_cur_;
  char text_[kMaxTleTextBytes];
  std::size_t text_n_ = 0;
  std::size_t file_begin_[kMaxTleFiles + 1] = {};
  char rl_error_[320] = {};
  // TLE age
  std::uint32_t stale_mask_ = 0;
  double next_age_check_s_ = 0;
  double next_warn_s_[kWarnKinds] = {};
  std::uint64_t suppressed_[kWarnKinds] = {};
  char msg_[400] = {};
  FlagSourceCounters c_;
};

// Reads each file of p.tle_files (init only). False + message on failure.
bool read_tle_files(const VisibilityParams& p, std::vector<std::string>& texts, std::string& error);

}  // namespace bins::visibility
