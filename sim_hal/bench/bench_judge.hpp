#pragma once
// Judges a bench Record against the requirements; pure function of its
// inputs (no I/O), so every check is unit-tested with synthetic records.
#include "bench_schedule.hpp"
#include "bench_types.hpp"
#include "bins/config/params.hpp"

namespace bins::bench {

struct JudgeInput {
  const Scenario& scenario;
  const Record& record;
  const FlightProgram& program;            // the firmware's program (its config)
  const ExecutiveParams& executive;        // the firmware's executive limits (its config)
  PlatformFloor floor;                     // optional timing floor, same boot
  const FlagSchedule* schedule = nullptr;  // expected visibility flags (firmware [visibility] enabled)
};

Verdict judge(const JudgeInput& in);

// Helpers exposed for the report and tests.
struct Windows {
  // [start, end) bench times where faults perturb the firmware, settle included.
  std::vector<std::array<double, 2>> fault;
};
Windows fault_windows(const Scenario& sc, const Record& rec, double period_s);
// Index of the last sample actually sent at or before t; -1 if none.
int sample_before(const Record& rec, double t_s);
double percentile(std::vector<double> v, double q);  // nearest rank, NaN if empty

}  // namespace bins::bench
