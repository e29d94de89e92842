#pragma once
// The visibility flags a firmware should show, computed on the bench side
// from the firmware's own [visibility] config (TLE files, stations, pair ->
// bit map) with the schedule's `scan` method: a fixed 1 s search plus root
// refinement, independent of the pruned `fast` method the firmware runs. The
// judge compares the firmware's CAN VisibilityFlags and its flag GPIO lines
// against it (bench_judge.cpp). Times are UTC, unix seconds. Bench-side code:
// allocates.
#include <cstdint>
#include <string>
#include <vector>

#include "bins/visibility/flag_source.hpp"

namespace bins::bench {

struct FlagSchedule {
  std::uint32_t mask = 0;  // bits some loaded (satellite, station) pair drives
  struct Interval {
    std::uint32_t bit = 0;
    double on_utc_s = 0, off_utc_s = 0;  // OR over the bit's pairs, merged
  };
  std::vector<Interval> on;
  double start_utc_s = 0, stop_utc_s = 0;  // span searched

  std::uint32_t word_at(double utc_s) const;
  // Seconds from utc_s to the nearest on/off edge of `bit` (inf if none).
  double edge_distance(std::uint32_t bit, double utc_s) const;
  struct Edge {
    double utc_s = 0;
    std::uint32_t bit = 0;
    bool rising = false;
  };
  // Edges strictly inside (a, b), in time order; span ends are not edges.
  std::vector<Edge> edges(double a_utc_s, double b_utc_s) const;
};

// false + `error` on unreadable/invalid input (same rules as the firmware's
// flag source, which would refuse to start on it); warnings (rejected TLE
// entries, unknown satellites) are appended to `warnings`.
bool compute_flag_schedule(const visibility::VisibilityParams& p, double start_utc_s, double stop_utc_s,
                           FlagSchedule& out, std::string& error, std::vector<std::string>& warnings);

}  // namespace bins::bench
