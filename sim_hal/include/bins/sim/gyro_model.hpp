#pragma once
// Truth and rate-gyro error model of the paper (Manoilenko & Tikhonov 2012,
// eq. 1, 3-4, Table 1-2): Z = (I + H0) X + dOmega + domega/sqrt(t) + r, with
// the truth X from the vehicle-motion model sim.dynamics (vehicle_dynamics.hpp;
// "paper": the program flown exactly) and, when configured, the in-run bias
// terms and output quantisation of bias_model.hpp added to Z.
// One object per simulated sensor; start_run() draws the per-run constants
// (scale factor, non-orthogonality, bias, random drift, the motion's
// parameters) from the seed, then sample() is called once per sample, in time
// order. Deterministic: the same (seed, run) gives the same bits on amd64 and
// aarch64 (IEEE doubles, no fused multiply-add, glibc's libm; armhf's libm
// differs in the last bit of rare values: sim_hal/README.md "Determinism",
// tests/sim_hal/src/paper_bit_identity_test.cpp). Each part draws from its own stream,
// so the paper's terms (and the sensor noise) are the same bits whatever the
// dynamics model and the in-run terms. No heap after construction.
#include <array>
#include <cstdint>
#include <random>

#include "bins/config/params.hpp"
#include "bins/core/types.hpp"
#include "bins/estimation/flight_program.hpp"
#include "bins/sim/bias_model.hpp"
#include "bins/sim/vehicle_dynamics.hpp"

namespace bins::sim {

struct GyroTruthSample {
  double t_s = 0.0;                  // time since power-on, s
  double flight_time_s = 0.0;        // time from lift-off, s (negative on the pad)
  Vec3 truth_dps = Vec3::Zero();     // true rate, instrument axes
  Vec3 measured_dps = Vec3::Zero();  // gyro output
  Vec3 nominal_dps = Vec3::Zero();   // the [program] rate the firmware knows (pad: the Earth rate)
};

class GyroModel {
 public:
  // pad_s = sim.pad_s: lift-off happens at power-on time pad_s.
  GyroModel(const SimParams& sim, const FlightProgram& program);
  // Draws the constant error terms for run `run` of seed `seed` and resets
  // the truth random walk. Must be called before the first sample().
  void start_run(std::uint64_t seed, std::uint32_t run);
  // Next sample at power-on time t_s (strictly increasing between calls).
  GyroTruthSample sample(double t_s);

  // The drawn constants of the current run (for tests, consider analysis).
  const Mat3& h0() const { return h0_; }
  const Vec3& bias_dps() const { return bias_dps_; }
  const Vec3& drift_deg_per_sqrt_s() const { return drift_; }
  const Vec3& stage_dispersion_dps(std::size_t stage) const { return dispersion_dps_[stage]; }
  const VehicleDynamics& dynamics() const { return dyn_; }
  // In-run bias terms (turn-on + GM + flicker + random walk) in the last sample.
  const InRunBias& in_run_bias() const { return inrun_; }

 private:
  SimParams sim_;
  FlightProgram program_;
  VehicleDynamics dyn_;
  InRunBias inrun_;
  std::mt19937_64 rng_;
  std::mt19937_64 bias_rng_;
  Mat3 h0_ = Mat3::Zero();
  Vec3 bias_dps_ = Vec3::Zero();
  Vec3 drift_ = Vec3::Zero();
  Vec3 walk_dps_ = Vec3::Zero();
  std::array<Vec3, FlightProgram::kMaxStages> dispersion_dps_{};  // per stage, true - nominal
  double last_t_s_ = -1.0;
};

}  // namespace bins::sim
