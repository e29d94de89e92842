#pragma once
// The hindsight oracle of the acceptance matrix: per truth profile, the best
// of a family of linear Kalman filters chosen with the profile's truth.
//
// Family (per axis, scalar): the rate follows the [program] (its steps added
// to the state), a rate random walk of variance q per sample (log grid, with
// q = 0: "trust the programme") and a variance s^2 added at each programme
// step (grid, with s = 0); measurement variance R = the flight filter's
// measurement_noise_dps2. The gyro's bias (and the paper's drift term when
// the sensor has one, with the sensor's own time origin) is what pad
// alignment estimates: a least-squares fit on the pad, then frozen. The known
// calibration is applied as the firmware applies it.
//
// The figures are taken over the whole flight (lift-off to the programme's
// end, every sample, all axes pooled); the family member with the least RMS
// is the oracle, its p99 and max come from a second pass. The samples are the
// sim's own (GyroModel, same seed and run streams as bins-sim's runs).
#include <array>
#include <cstdint>
#include <vector>

#include "bins/config/params.hpp"

namespace bins::oracle {

struct Member {
  double q_dps2 = 0.0;        // rate random-walk variance per sample
  double step_sigma_dps = 0;  // 1-sigma added at each programme step
  double rms_dps = 0.0;       // whole flight, axes pooled
};

struct Result {
  Member best;
  std::array<double, 3> rms_axis_dps{};
  double p99_abs_error_dps = 0.0;
  double max_abs_error_dps = 0.0;
  std::vector<Member> grid;  // every member's RMS
};

// The grids (tests: the members are what the report says they are).
const std::vector<double>& q_grid_dps2();
const std::vector<double>& step_sigma_grid_dps();

Result run(const Params& p, std::uint64_t seed, std::uint32_t runs, unsigned jobs);

}  // namespace bins::oracle
