#pragma once
// Monte-Carlo runs of the executive on the simulated HAL in virtual time
// (bins-sim, benchmarks, tests). Each run: power-on, sim.pad_s on the pad,
// lift-off by the time trigger, the flight program to its end. Statistics are
// per stage and axis on flight time (the pad is excluded); "settled" excludes
// the first settle_s after each stage start. Deterministic for a given seed,
// whatever the number of worker threads.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "bins/config/params.hpp"
#include "bins/sim/sim_gyro_input.hpp"

namespace bins::sim {

// A statistic not computed (no samples in its window, or no such stage).
inline constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct McOptions {
  Params params{};
  FilterKind kind = FilterKind::kFlight;
  std::uint32_t runs = 1;
  std::uint64_t seed = 1;
  SimFaults faults{};
  unsigned jobs = 1;
  double settle_s = 2.0;
  bool record_run0 = true;  // keep run 0's per-tick rows and samples
  // Each run's filters get that run's true triad (calibration.matrix = I + the
  // drawn H0): the "perfectly calibrated H" interpretation of the paper.
  bool true_calibration = false;
  std::function<void(std::uint32_t done, std::uint32_t total)> progress;
};

// Fixed-bin histogram of |error| for percentiles (1e-5 deg/s bins up to 1 deg/s).
struct AbsErrorHistogram {
  static constexpr double kBin = 1e-5;
  static constexpr std::size_t kBins = 100000;
  std::vector<std::uint64_t> counts = std::vector<std::uint64_t>(kBins + 1, 0);
  std::uint64_t n = 0;
  double max = 0.0;
  void add(double v);
  void merge(const AbsErrorHistogram& o);
  double percentile(double p) const;  // upper bin edge; exact max beyond the range
};

struct StageAxisStats {
  AbsErrorHistogram all, settled;
};

struct StageStats {
  int stage = 0;  // 1-based
  double t_start_s = 0, t_end_s = 0;
  std::array<StageAxisStats, 3> axis;
  double nees_sum = 0.0;  // settled samples
  std::uint64_t nees_n = 0;
};

struct Run0Row {
  double t_s, flight_time_s;
  Vec3 truth, est, sigma;
  std::uint8_t mode;
  std::uint32_t health;
  double nees;  // e' P^-1 e of this estimate (3 dof); NaN if P is not positive definite
};

// The whole flight (lift-off to the programme's end, every sample, no
// settling window), all runs: what the acceptance matrix reports.
struct FlightStats {
  AbsErrorHistogram abs_all;       // |error| of every axis, pooled
  std::array<double, 3> sq_sum{};  // sum of error^2 per axis
  std::uint64_t n = 0;             // samples (per axis)
  double nees_sum = 0.0;           // 3 dof
  std::uint64_t nees_n = 0;
  std::array<double, 3> nees_axis_sum{};  // e_i^2 / P_ii (1 dof)
  double rms_dps() const;                 // over the axes
  double rms_axis_dps(int axis) const;
  double nees_mean() const;
  double nees_axis_mean(int axis) const;
};

struct DetectionStats {          // time from each program event to the filter's reaction
  int event = 0;                 // program stage index (1 = first staging)
  std::vector<double> delays_s;  // one per run that reacted within the stage
  std::uint32_t missed = 0;
};

struct McResult {
  std::vector<StageStats> stages;
  double nees_mean = 0.0;
  std::array<double, 2> nees_band95{};
  std::uint64_t ticks = 0, overruns = 0, slips = 0, rejected = 0, rejected_gate = 0;
  std::uint64_t outliers_injected = 0, samples_dropped = 0, degraded_entries = 0;
  std::uint64_t outliers_accepted = 0;            // injected outliers the filter took (should be 0)
  std::uint64_t good_samples_rejected = 0;        // clean samples rejected (false alarms)
  std::uint64_t heap_allocations_after_init = 0;  // filled by the caller if it counts
  std::vector<DetectionStats> detection;
  FlightStats flight;
  std::uint64_t manoeuvre_entries = 0, reopenings = 0, covariance_repairs = 0;  // filter counters, all runs
  std::uint32_t runs_degraded_in_flight = 0;  // runs that published DEGRADED after lift-off
  std::vector<Run0Row> run0;
  std::vector<hal::GyroSample> run0_samples;
  std::vector<GyroTruthSample> run0_truth;  // the model sample behind each of run0_samples
  double wall_time_s = 0.0;
  // Per run, in run order: first tick of DEGRADED and first tick back (flight), for fault tests.
  std::vector<double> first_degraded_s, first_recovered_s;
};

McResult run_monte_carlo(const McOptions& opt);

// Two-sided 95 % band of the ensemble-average NEES of `dof` states over `runs` runs.
std::array<double, 2> nees_band95(int dof, std::uint32_t runs);

}  // namespace bins::sim
