#pragma once
// Parameters of the rate filters and of the gyro error model they assume.
// TOML sections: [filter], [filter.paper], [filter.flight], [calibration],
// [sim.error_model]. Defaults reproduce the paper (see README "Paper filter").
#include <cstdint>

#include "bins/core/types.hpp"
#include "bins/estimation/rate_filter.hpp"

namespace bins {

enum class MeasurementMatrix : std::uint8_t {
  kIdentity = 0,    // filter uses H = I (paper as printed, eq. 4 with H0 unknown)
  kCalibrated = 1,  // filter uses H = calibration.matrix (I + known H0)
};

struct PaperFilterParams {
  double process_noise_dps2 = 0.36e-13;     // qe
  double measurement_noise_dps2 = 0.04;     // re
  double initial_variance_dps2 = 0.225e-3;  // p0
  Vec3 initial_rate_dps = Vec3::Zero();     // x(0)
  MeasurementMatrix measurement_matrix = MeasurementMatrix::kIdentity;
  bool restart_at_stage = false;            // x <- program rate, P <- P0 at each stage start
};

// Flight filter (rate + bias per axis, program as known input). Fields are
// defined by the estimation module; see flight_filter.hpp for meanings.
struct FlightFilterParams {
  double measurement_noise_dps2 = 0.04;     // white noise variance per sample
  double bias_sigma_dps = 0.015;            // prior on turn-on bias
  double rate_process_noise_dps2 = 1e-8;    // deviation from program per step
  double gate_chi2 = 16.27;                 // 3-dof chi-square gate (p = 0.999)
  double scale_factor_sigma = 0.01;         // consider term: scale-factor instability
  double misalignment_sigma_rad = 0.25 * 3.14159265358979323846 / 180.0;  // consider term
  double step_threshold = 25.0;             // agnostic: GLR/CUSUM detection threshold
};

struct FilterParams {
  FilterKind kind = FilterKind::kFlight;
  PaperFilterParams paper{};
  FlightFilterParams flight{};
};

// Known calibration of the gyro triad, compensated before filtering:
// z_comp = matrix^-1 (z - bias_dps). matrix = I + known H0 (scale factor on the
// diagonal, misalignment off it).
struct GyroCalibration {
  Mat3 matrix = Mat3::Identity();
  Vec3 bias_dps = Vec3::Zero();
};

enum class DriftTimeOrigin : std::uint8_t { kPowerOn = 0, kStageStart = 1, kLiftoff = 2 };
enum class AngleUnits : std::uint8_t { kRadians = 0, kDegreesAsNumber = 1 };

// Paper eq. 3-4 and Table 2 (ADIS-16350). Each run draws the constant terms.
struct SimErrorModelParams {
  double scale_factor_sigma = 0.01;           // dmu_i, 1-sigma, dimensionless
  double misalignment_sigma_deg = 0.25;       // dalpha_ij, 1-sigma
  AngleUnits misalignment_units = AngleUnits::kRadians;  // how 0.25 deg enters H0
  double bias_sigma_dps = 0.015;              // Domega_i, 1-sigma
  double random_drift_deg_per_sqrt_h = 4.2;   // domega_i (term domega/sqrt(t))
  DriftTimeOrigin drift_time_origin = DriftTimeOrigin::kPowerOn;
  double noise_sigma_dps = 0.2;               // r, white, per sample
  double truth_process_noise_dps2 = 0.36e-13; // q of the truth random walk
  bool truncate_at_3sigma = true;             // paper: "normally distributed within +-3 sigma"
};

}  // namespace bins
