#include "bins/sim/gyro_model.hpp"

#include <cmath>
#include <numbers>

#include "bins/sim/sim_random.hpp"

namespace bins::sim {

namespace {
// The drift term domega/sqrt(t) is singular at t = 0; the sensor's first
// output comes one sample period after its time origin, so t is clamped to it.
constexpr double kMinDriftTimeS = 0.04;
using rnd::draw;

// H0 X in plain scalar arithmetic: Eigen's NEON product kernels fuse it (vfma)
// whatever -ffp-contract says. The sums are grouped as Eigen 3.4's SSE2 kernel
// groups them (rows 0-1 as one packet, column by column; row 2 reduced from
// the right), so the amd64 bits of the original model are kept.
Vec3 times(const Mat3& m, const Vec3& v) {
  Vec3 r;
  for (int i = 0; i < 2; ++i) r[i] = (m(i, 0) * v[0] + m(i, 1) * v[1]) + m(i, 2) * v[2];
  r[2] = m(2, 0) * v[0] + (m(2, 1) * v[1] + m(2, 2) * v[2]);
  return r;
}
}  // namespace

GyroModel::GyroModel(const SimParams& sim, const FlightProgram& program)
    : sim_(sim), program_(program), dyn_(sim.dynamics, program), inrun_(sim.error_model) {}

void GyroModel::start_run(std::uint64_t seed, std::uint32_t run) {
  // Distinct, well-mixed stream per (seed, run).
  rnd::seed_stream(rng_, seed, run, rnd::kSensor);
  const SimErrorModelParams& e = sim_.error_model;
  const bool tr = e.truncate_at_3sigma;
  const double sa = e.misalignment_units == AngleUnits::kRadians ? e.misalignment_sigma_deg * std::numbers::pi / 180.0
                                                                 : e.misalignment_sigma_deg;
  Vec3 mu;
  for (int i = 0; i < 3; ++i) mu[i] = draw(rng_, e.scale_factor_sigma, tr);
  const double a_xy = draw(rng_, sa, tr), a_xz = draw(rng_, sa, tr), a_yx = draw(rng_, sa, tr);
  const double a_yz = draw(rng_, sa, tr), a_zx = draw(rng_, sa, tr), a_zy = draw(rng_, sa, tr);
  // eq. 3 sign pattern
  h0_ << mu[0], a_xy, -a_xz, -a_yx, mu[1], a_yz, a_zx, -a_zy, mu[2];
  const double drift_sigma = e.random_drift_deg_per_sqrt_h / 60.0;  // deg/sqrt(h) -> deg/sqrt(s)
  for (int i = 0; i < 3; ++i) bias_dps_[i] = draw(rng_, e.bias_sigma_dps, tr);
  for (int i = 0; i < 3; ++i) drift_[i] = draw(rng_, drift_sigma, tr);
  walk_dps_.setZero();
  for (Vec3& d : dispersion_dps_) d.setZero();
  if (e.stage_rate_dispersion_dps > 0.0) {
    std::mt19937_64 drng;
    rnd::seed_stream(drng, seed, run, rnd::kDispersion);
    for (Vec3& d : dispersion_dps_) {
      for (int i = 0; i < 3; ++i) d[i] = draw(drng, e.stage_rate_dispersion_dps, tr);
    }
  }
  if (inrun_.enabled()) {
    rnd::seed_stream(bias_rng_, seed, run, rnd::kInRunBias);
    inrun_.start(bias_rng_);
  }
  dyn_.start_run(seed, run);
  last_t_s_ = -1.0;
}

GyroTruthSample GyroModel::sample(double t_s) {
  const SimErrorModelParams& e = sim_.error_model;
  GyroTruthSample s;
  s.t_s = t_s;
  s.flight_time_s = t_s - sim_.pad_s;
  const bool in_flight = s.flight_time_s >= 0.0;
  if (in_flight && e.truth_process_noise_dps2 > 0.0) {
    const double q = std::sqrt(e.truth_process_noise_dps2);
    for (int i = 0; i < 3; ++i) walk_dps_[i] += draw(rng_, q, e.truncate_at_3sigma);
  }
  const int stage = program_.stage_at(s.flight_time_s);
  s.nominal_dps = in_flight ? program_.nominal_rate_dps(s.flight_time_s) : sim_.earth_rate_dps;
  s.truth_dps = in_flight ? Vec3(dyn_.rate_dps(s.flight_time_s) + walk_dps_ +
                                 (stage >= 0 ? dispersion_dps_[static_cast<std::size_t>(stage)] : Vec3::Zero()))
                          : sim_.earth_rate_dps;

  double t_drift = t_s;
  if (e.drift_time_origin == DriftTimeOrigin::kLiftoff) {
    t_drift = in_flight ? s.flight_time_s : t_s;
  } else if (e.drift_time_origin == DriftTimeOrigin::kStageStart) {
    const int st = program_.stage_at(s.flight_time_s);
    t_drift = (in_flight && st >= 0) ? s.flight_time_s - program_.stages[static_cast<std::size_t>(st)].start_s : t_s;
  }
  t_drift = std::max(t_drift, kMinDriftTimeS);

  Vec3 noise;
  for (int i = 0; i < 3; ++i) noise[i] = draw(rng_, e.noise_sigma_dps, e.truncate_at_3sigma);
  s.measured_dps = s.truth_dps + times(h0_, s.truth_dps) + bias_dps_ + drift_ / std::sqrt(t_drift) + noise;
  if (inrun_.enabled()) s.measured_dps += inrun_.step(bias_rng_, last_t_s_ >= 0.0 ? t_s - last_t_s_ : 0.0);
  if (e.quantisation_lsb_dps > 0.0) {
    const double q = e.quantisation_lsb_dps;
    for (int i = 0; i < 3; ++i) s.measured_dps[i] = q * std::round(s.measured_dps[i] / q);
  }
  last_t_s_ = t_s;
  return s;
}

}  // namespace bins::sim
