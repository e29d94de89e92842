#pragma once
// The real-time part of bins-bench: plays the scenario on a CAN interface.
// At every period on absolute deadlines (CLOCK_MONOTONIC) it sends one gyro
// sample of the sim sensor model (sim_hal GyroModel, the firmware config's
// [sim] error model and [program]), with the scenario's faults; requests
// lift-off at pad_s; samples the firmware's discrete outputs once per tick;
// and records every frame the firmware sends (kernel receive timestamps).
// Bounded: the run takes pad_s + flight_s (+0.5 s drain) at most, and stops
// early, with Record::abort_reason saying what it saw, when the interface is
// missing or down, no firmware frame arrives within startup_timeout_s, error
// frames arrive without firmware frames for error_frame_abort_s, or the
// firmware falls silent for more than 2 s.
#include <cstdio>
#include <string>

#include "bench_types.hpp"
#include "bins/config/params.hpp"

namespace bins::bench {

struct RunOptions {
  std::string iface = "can0";
  bool progress = true;  // one line per second of play on stderr
  std::FILE* log = stderr;
};

// Plays the scenario; always returns a Record (possibly aborted).
Record run_scenario(const Scenario& sc, const Params& fw, const RunOptions& opt);

}  // namespace bins::bench
