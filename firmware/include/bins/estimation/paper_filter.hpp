#pragma once
// The 3-state filter of Manoilenko & Tikhonov (2012), exactly as printed:
//   X_k = F X_{k-1} + q,  F = I, Q = qe I          (eq. 1-2)
//   Z_k = H X_k + r,      R = re I                  (eq. 4, dOmega not modelled)
//   P(0) = p0 I, X(0) = initial_rate_dps, T = 0.04 s (eq. 5; T is the caller's
//   sample period: the filter is per sample, F = I does not depend on T).
//
// Order per sample k (from the first one the filter takes):
//   1. if the sample is the first of a new program stage (lift-off included)
//      and restart_at_stage: X <- program nominal rate of that stage, P <- P0;
//   2. predict: X <- X, P <- P + Q;
//   3. update with Z_k: K = P H^T (H P H^T + R)^-1, X += K (Z - H X),
//      P <- (I - K H) P (I - K H)^T + K R K^T (Joseph form).
// Settings for what the paper leaves open (filter_params.hpp):
//   measurement_matrix: identity -> H = I and Z used raw;
//                       calibrated -> H = calibration.matrix, Z - calibration.bias_dps;
//   restart_at_stage: see step 1;
//   start: power-on (first sample) or lift-off (samples before lift-off are
//          ignored, step() returns kPredictOnly without touching X or P).
// The paper filter has no innovation gate; non-finite or |Z| > 1e4 deg/s
// samples are rejected (kRejectedInvalid) after the predict.
// Units deg/s, deg^2/s^2; instrument axes. No heap, no exceptions.
#include "bins/estimation/filter_common.hpp"
#include "bins/estimation/filter_params.hpp"
#include "bins/estimation/flight_program.hpp"
#include "bins/estimation/rate_filter.hpp"

namespace bins {

class PaperFilter final : public RateFilter {
 public:
  PaperFilter();  // paper defaults, Table 1 program, identity calibration
  // Validates and applies; on error keeps the previous configuration.
  FilterConfigStatus configure(const PaperFilterParams& p, const FlightProgram& program, const GyroCalibration& cal);

  FilterKind kind() const override { return FilterKind::kPaper; }
  void reset() override;
  void on_liftoff(double t_s) override;
  StepResult step(const FilterInput& in) override;
  Vec3 rate_dps() const override { return x_; }
  Mat3 rate_covariance_dps2() const override { return p_; }
  bool aligned() const override { return true; }
  bool reopened_last_step() const override { return reopened_; }
  const FilterCounters& counters() const override { return counters_; }

  // Lift-off unknown: no programme restarts (stage times unknown); known:
  // the next sample's flight time selects the stage (reset() suffices).
  void resume_in_flight(const FlightResume& r) override;

  const PaperFilterParams& params() const { return params_; }

 private:
  void restart(const Vec3& x);
  void bound_covariance();

  PaperFilterParams params_{};
  FlightProgram program_ = FlightProgram::paper2012();
  Mat3 h_ = Mat3::Identity();
  Vec3 z_bias_dps_ = Vec3::Zero();
  Vec3 x_ = Vec3::Zero();
  Mat3 p_ = Mat3::Identity();
  est_detail::StageTracker stages_{};
  bool started_ = false;
  bool reopened_ = false;
  FilterCounters counters_{};
};

}  // namespace bins
