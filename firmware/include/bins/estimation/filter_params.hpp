#pragma once
// Parameters of the rate filters and of the gyro error model they assume.
// TOML sections: [filter], [filter.paper], [filter.flight], [calibration],
// [sim.error_model]. Defaults reproduce the paper (see README "Paper filter").
#include <cstdint>

#include "bins/core/param_spec.hpp"
#include "bins/core/types.hpp"
#include "bins/estimation/rate_filter.hpp"

namespace bins {

enum class MeasurementMatrix : std::uint8_t {
  kIdentity = 0,    // filter uses H = I (paper as printed, eq. 4 with H0 unknown)
  kCalibrated = 1,  // filter uses H = calibration.matrix (I + known H0)
};

// When the paper's filter takes its first sample (the paper is silent):
// kPowerOn: from the first gyro sample (on the pad); kLiftoff: samples before
// lift-off are ignored and x(0), P0 are applied at lift-off.
enum class PaperFilterStart : std::uint8_t { kPowerOn = 0, kLiftoff = 1 };

struct PaperFilterParams {
  double process_noise_dps2 = 0.36e-13;     // qe
  double measurement_noise_dps2 = 0.04;     // re
  double initial_variance_dps2 = 0.225e-3;  // p0
  Vec3 initial_rate_dps = Vec3::Zero();     // x(0)
  MeasurementMatrix measurement_matrix = MeasurementMatrix::kIdentity;
  bool restart_at_stage = true;                         // x <- program rate, P <- P0 at each stage start
  PaperFilterStart start = PaperFilterStart::kPowerOn;  // when the paper filter begins
  bool operator==(const PaperFilterParams&) const = default;
};

// Time origin of the drift term domega/sqrt(t) (the paper is silent; the sim
// and the flight filters share the setting): power-on; the start of the current
// program stage (power-on before lift-off); lift-off (power-on before it).
enum class DriftTimeOrigin : std::uint8_t { kPowerOn = 0, kStageStart = 1, kLiftoff = 2 };
enum class AngleUnits : std::uint8_t { kRadians = 0, kDegreesAsNumber = 1 };

// The flight filter's vehicle models (flight_filter.hpp): the rate's
// deviation from the programme is a random walk of a per-model variance.
enum FlightModel : int { kModelQuiet = 0, kModelTurn = 1, kModelKick = 2 };
inline constexpr int kFlightModels = 3;

// Flight filter ([filter.flight]). Sensor keys describe the gyro unit
// (bins-allan prints them from a static log); vehicle keys the motion models.
// Defaults: an ADIS16350-class gyro (sim_hal/README.md) on a launch vehicle.
// Ranges: kFlightFilterNumbers below (the one declaration).
struct FlightFilterParams {
  // Sensor
  double measurement_noise_dps2 = 0.04;     // white noise variance per sample (angle random walk N^2 / T)
  double turn_on_bias_sigma_dps = 0.5;      // pad prior on the turn-on bias
  double bias_rw_dps_per_sqrt_s = 5e-4;     // bias random walk K (on the pad; in flight within the GM)
  double bias_gm_sigma_dps = 0.04;          // in-run bias wander in flight: Gauss-Markov 1-sigma
  double bias_gm_tau_s = 100.0;             // ... and correlation time
  double drift_sigma_deg_per_sqrt_s = 0.0;  // prior on the paper's domega/sqrt(t) coefficient (0: none)
  double drift_time_floor_s = 0.04;         // 1/sqrt(t) uses max(t, floor)
  DriftTimeOrigin drift_time_origin = DriftTimeOrigin::kLiftoff;  // t of the drift term (as the sim's)
  double scale_factor_sigma = 0.01;                               // residual scale factor after calibration (consider)
  double misalignment_sigma_rad = 0.25 * 3.14159265358979323846 / 180.0;  // residual misalignment (consider)
  // Vehicle: rate random walk per sample and stay probability of each model
  double quiet_rate_noise_dps2 = 1e-12;  // follows the programme
  // Turn walk measured with tests/sim_hal/app/acceptance.py (200 runs): 3e-4
  // left gravity-turn z overconfident (NEES 2.08 > 2). Quiet stay and the share
  // moved at events with tests/sim_hal/app/event_tuning.sh: with 0.05 moved, a
  // quiet stay of 0.99999 put the paper gyro's settled NEES at 4.1 (above the
  // chi-square band), 0.99995 at 2.39 (below), and stays from 0.99995 to
  // 0.99999 left paper truth with the realistic gyro below it (2.55-2.58);
  // 0.2 moved and a stay of 0.999975: 3.08 and 2.82, inside. Turn/kick stays
  // of 0.999/0.998 (with quiet 0.99997, unmodelled 0.08, bias GM 0.035) meet
  // the 0.020 p99 and fail the gust RMS check (firmware/estimation/README.md).
  double turn_rate_noise_dps2 = 1.5e-4;      // gravity turn, slow programme deviations
  double kick_rate_noise_dps2 = 3e-3;        // pitch-over, roll programme, oscillations, tip-offs
  double quiet_stay_probability = 0.999975;  // a manoeuvre onset about every 1,600 s per axis
  double turn_stay_probability = 0.995;
  double kick_stay_probability = 0.99;
  // Programme event: the quiet model takes the nominal step exactly; the turn
  // and kick models' rate gets this 1-sigma on every axis ...
  double stage_step_sigma_dps = 0.03;
  double stage_step_fraction = 0.2;          // ... plus this fraction of |nominal step| per axis,
  double stage_step_turn_probability = 0.2;  // and this share of P(quiet) moves to the turn model
  double manoeuvre_probability = 0.5;        // manoeuvre() when P(not quiet) exceeds this on an axis
  // Motion faster than any model follows at 25 Hz (bending modes, slosh):
  // 1-sigma added to the published rate's, weighted by P(not quiet).
  double manoeuvre_unmodelled_sigma_dps = 0.05;
  // Robustness
  double gate_chi2 = 30.0;               // 3-dof innovation gate
  double persistent_gate_samples = 3.0;  // consecutive same-sign gated samples taken as real motion
  double max_variance_dps2 = 100.0;      // covariance diagonal bound
  double align_bias_sigma_dps = 0.01;    // aligned() once every bias 1-sigma is below this
  Vec3 earth_rate_dps = Vec3::Zero();    // true rate on the pad (Earth-rate projection)
  bool operator==(const FlightFilterParams&) const = default;
};

// The ranges of [filter.flight] (config loader, FlightFilter::configure, docs).
inline constexpr NumberSpec<FlightFilterParams> kFlightFilterNumbers[] = {
    {"measurement_noise_dps2", &FlightFilterParams::measurement_noise_dps2, 1e-8, 100.0,
     "(deg/s)^2: white noise variance per sample"},
    {"turn_on_bias_sigma_dps", &FlightFilterParams::turn_on_bias_sigma_dps, 1e-6, 10.0,
     "deg/s: pad prior on the turn-on bias"},
    {"bias_rw_dps_per_sqrt_s", &FlightFilterParams::bias_rw_dps_per_sqrt_s, 0.0, 0.1,
     "deg/s/sqrt(s): bias random walk K"},
    {"bias_gm_sigma_dps", &FlightFilterParams::bias_gm_sigma_dps, 0.0, 10.0,
     "deg/s: in-flight bias wander, Gauss-Markov 1-sigma"},
    {"bias_gm_tau_s", &FlightFilterParams::bias_gm_tau_s, 1.0, 1e6, "s: its correlation time"},
    {"drift_sigma_deg_per_sqrt_s", &FlightFilterParams::drift_sigma_deg_per_sqrt_s, 0.0, 10.0,
     "deg/sqrt(s): prior on the domega/sqrt(t) coefficient (0: not modelled)"},
    {"drift_time_floor_s", &FlightFilterParams::drift_time_floor_s, 1e-6, 1e3, "s: floor of t in 1/sqrt(t)"},
    {"scale_factor_sigma", &FlightFilterParams::scale_factor_sigma, 0.0, 0.5, "1: residual scale factor"},
    {"misalignment_sigma_rad", &FlightFilterParams::misalignment_sigma_rad, 0.0, 0.5, "rad: residual misalignment"},
    {"quiet_rate_noise_dps2", &FlightFilterParams::quiet_rate_noise_dps2, 0.0, 1.0,
     "(deg/s)^2 per sample: quiet model's rate random walk"},
    {"turn_rate_noise_dps2", &FlightFilterParams::turn_rate_noise_dps2, 0.0, 1.0, "(deg/s)^2 per sample: turn model"},
    {"kick_rate_noise_dps2", &FlightFilterParams::kick_rate_noise_dps2, 0.0, 10.0, "(deg/s)^2 per sample: kick model"},
    {"quiet_stay_probability", &FlightFilterParams::quiet_stay_probability, 0.5, 1.0, "1: per sample"},
    {"turn_stay_probability", &FlightFilterParams::turn_stay_probability, 0.5, 1.0, "1: per sample"},
    {"kick_stay_probability", &FlightFilterParams::kick_stay_probability, 0.5, 1.0, "1: per sample"},
    {"stage_step_sigma_dps", &FlightFilterParams::stage_step_sigma_dps, 0.0, 100.0,
     "deg/s: rate 1-sigma added to the manoeuvre models at each programme event"},
    {"stage_step_fraction", &FlightFilterParams::stage_step_fraction, 0.0, 10.0,
     "1: plus this fraction of |nominal step|"},
    {"stage_step_turn_probability", &FlightFilterParams::stage_step_turn_probability, 0.0, 0.5,
     "1: share of P(quiet) moved to the turn model at each programme event"},
    {"manoeuvre_probability", &FlightFilterParams::manoeuvre_probability, 0.0, 1.0,
     "1: manoeuvre flag threshold on P(not quiet)"},
    {"manoeuvre_unmodelled_sigma_dps", &FlightFilterParams::manoeuvre_unmodelled_sigma_dps, 0.0, 1.0,
     "deg/s: unmodelled fast motion, added to sigma by P(not quiet)"},
    {"gate_chi2", &FlightFilterParams::gate_chi2, 1.0, 1e6, "1: 3-dof chi-square innovation gate"},
    {"persistent_gate_samples", &FlightFilterParams::persistent_gate_samples, 2.0, 100.0,
     "samples: consecutive same-sign gated samples taken as real motion (integer)"},
    {"max_variance_dps2", &FlightFilterParams::max_variance_dps2, 1e-6, 1e6, "(deg/s)^2: covariance diagonal bound"},
    {"align_bias_sigma_dps", &FlightFilterParams::align_bias_sigma_dps, 0.0, 10.0,
     "deg/s: aligned once every bias 1-sigma is below this"},
};

struct FilterParams {
  FilterKind kind = FilterKind::kFlight;
  PaperFilterParams paper{};
  FlightFilterParams flight{};
  bool operator==(const FilterParams&) const = default;
};

// Known calibration of the gyro triad, compensated before filtering:
// z_comp = matrix^-1 (z - bias_dps). matrix = I + known H0 (scale factor on the
// diagonal, misalignment off it).
struct GyroCalibration {
  Mat3 matrix = Mat3::Identity();
  Vec3 bias_dps = Vec3::Zero();
  bool operator==(const GyroCalibration&) const = default;
};

// [sim.error_model] preset: the base every other key of the table overrides.
enum class ErrorModelPreset : std::uint8_t {
  kPaper = 0,      // eq. 3-4, Table 2 as the paper reads them (the defaults below)
  kAdis16350 = 1,  // a realistic ADIS16350-class gyro: SimErrorModelParams::adis16350()
};

// Paper eq. 3-4 and Table 2 (ADIS-16350). Each run draws the constant terms.
// The in-run terms after stage_rate_dispersion_dps are not in the paper (all
// off by default); sim_hal/README.md maps them to the Allan-deviation figures
// of a data sheet and gives the sources of the preset.
struct SimErrorModelParams {
  double scale_factor_sigma = 0.01;                      // dmu_i, 1-sigma, dimensionless
  double misalignment_sigma_deg = 0.25;                  // dalpha_ij, 1-sigma
  AngleUnits misalignment_units = AngleUnits::kRadians;  // how 0.25 deg enters H0
  double bias_sigma_dps = 0.015;                         // Domega_i, 1-sigma
  double random_drift_deg_per_sqrt_h = 4.2;              // domega_i (term domega/sqrt(t))
  DriftTimeOrigin drift_time_origin =
      DriftTimeOrigin::kLiftoff;               // reproduces the paper (tests/firmware/estimation/INTERPRETATIONS.md)
  double noise_sigma_dps = 0.2;                // r, white, per sample
  double truth_process_noise_dps2 = 0.36e-13;  // q of the truth random walk
  bool truncate_at_3sigma = true;              // paper: "normally distributed within +-3 sigma"
  // Not in the paper (whose truth flies the program exactly): each run draws,
  // per stage and axis, a constant offset of the true rate from the nominal
  // program, 1-sigma. 0 = the paper's truth. Drawn from its own stream, so
  // the other draws are the same bits whatever its value.
  double stage_rate_dispersion_dps = 0.0;

  // In-run bias and output terms (per axis, independent, from power-on; not
  // truncated). Their draws come from their own stream: the terms above keep
  // their bits whatever these are.
  double turn_on_bias_sigma_dps = 0.0;      // constant per run, 1-sigma
  double bias_instability_dps = 0.0;        // B: Allan-deviation floor of a flicker-like bias, a
                                            // sum of Gauss-Markov terms, one per decade of tau_c
  double bias_instability_tau_min_s = 1.0;  // from this correlation time
  double bias_instability_tau_max_s = 1e4;  // up to this one (>= 100 x min)
  double bias_gm_sigma_dps = 0.0;           // one first-order Gauss-Markov bias, stationary 1-sigma
  double bias_gm_tau_s = 100.0;             // its correlation time
  double bias_rw_dps_per_sqrt_s = 0.0;      // K: bias (rate) random walk
  double quantisation_lsb_dps = 0.0;        // output rounded to this step (0: not quantised)

  // ADIS16350-class gyro at 25 Hz (sources: sim_hal/README.md). Table 2's
  // 0.015 deg/s is the data sheet's in-run bias stability, so it becomes B
  // (not a constant); its 4.2 deg/sqrt(h) is the angle random walk, carried by
  // the white noise (no domega/sqrt(t) term); the turn-on bias is of the size
  // units of this class show; K is an assumption (not on the data sheet).
  // Physical noise: no 3-sigma truncation (N = 0.2 sqrt(0.04) exactly).
  static SimErrorModelParams adis16350() {
    SimErrorModelParams e;
    e.truncate_at_3sigma = false;
    e.bias_sigma_dps = 0.0;
    e.random_drift_deg_per_sqrt_h = 0.0;
    e.turn_on_bias_sigma_dps = 0.5;
    e.bias_instability_dps = 0.015;
    e.bias_rw_dps_per_sqrt_s = 5e-4;
    e.quantisation_lsb_dps = 0.07326;
    return e;
  }
  bool operator==(const SimErrorModelParams&) const = default;
};

}  // namespace bins
