#pragma once
// The flight rate filter (kind "flight"): an interacting multiple-model (IMM)
// estimator per instrument axis i, three models of the vehicle's rate that
// share one sensor model.
//
//   state   x = [w, b, d]: rate (deg/s), gyro bias (deg/s), drift coefficient
//           of the paper's domega/sqrt(t) term (deg/sqrt(s)); FlightState.
//   measurement z_i = w_i + b_i + d_i / sqrt(max(t_d, drift_time_floor_s)) + r,
//           R = measurement_noise_dps2, after the known calibration
//           (z = M^-1 (z_raw - bias_cal)); t_d: drift_time_origin.
//   sensor  on the pad (before lift-off) the vehicle is still: w = earth rate
//           exactly, b and d are observable (alignment, prior
//           turn_on_bias_sigma_dps, drift_sigma_deg_per_sqrt_s); b a random walk
//           (bias_rw_dps_per_sqrt_s). In flight b is the lift-off estimate plus
//           a first-order Gauss-Markov wander (bias_gm_sigma_dps, bias_gm_tau_s):
//           bounded, so a slow vehicle turn is not taken for bias.
//   vehicle the nominal programme is a known input, its steps applied at
//           each programme event: exactly in the quiet model, with
//           stage_step_sigma_dps + fraction x |step| of uncertainty in the
//           others, and stage_step_turn_probability of P(quiet) moved to the
//           turn model (so the data decide whether the vehicle followed the
//           step; doubt in an unlikely model alone would not survive the next
//           mixing). The deviation from the programme is a random walk whose
//           variance per sample depends on the model (FlightModel): quiet
//           (follows the programme), turn (slow manoeuvres), kick (fast ones:
//           pitch-over, roll programme, oscillations, tip-offs; a step beyond
//           the gate is taken by the re-open below). The models' transitions are a Markov
//           chain (each model's stay probability, the rest spread evenly).
//   consider the residual scale factor and misalignment (scale_factor_sigma,
//           misalignment_sigma_rad) are not estimated: their error, sf * w and
//           misalignment x the other rates, grows as the rates move away from
//           their values at alignment, and enters the bias's variance by that
//           much, so the published sigma covers it.
//
// Per sample (step): validate; programme event; per axis IMM mixing; predict;
// innovate (each model, and their mixture); gate; update; mode probabilities;
// combine (published rate and variance: the mixture's mean and moment-matched
// variance). Gate: d2 = sum_i nu_i^2 / S_i of the mixture (3 dof) > gate_chi2
// rejects the sample (predicted only), counted. Never locks out: after
// persistent_gate_samples consecutive gated samples whose large innovations
// keep their signs, the motion is real: those axes' rate variance is re-opened
// by nu^2 in every model, the kick model made likely, the sample taken
// (counted in counters().reopenings). An isolated
// outlier, or a burst of random-signed ones, stays rejected.
// manoeuvre(): P(not quiet) > manoeuvre_probability on some axis, or a re-open
// this sample (the executive's health bit 'manoeuvre'); counters().manoeuvre_entries
// counts its rising edges.
// Covariance: every model's P symmetric by construction (its three or six
// elements), checked every second and at once when the published value is
// not finite or negative: variances bounded to [0, max_variance_dps2], a
// negative variance or a non-finite element repaired (the model restarts from
// the quiet model's state with its bounded diagonal) and counted in
// counters().covariance_repairs (health bit filter_fault).
// Costs: no heap, no exceptions, fixed work per sample (3 models x 3 axes).
#include <array>
#include <cstdint>

#include "bins/estimation/filter_common.hpp"
#include "bins/estimation/filter_params.hpp"
#include "bins/estimation/flight_program.hpp"
#include "bins/estimation/rate_filter.hpp"

namespace bins {

// Named indices of the per-axis state.
enum FlightState : int { kStateRate = 0, kStateBias = 1, kStateDrift = 2 };
inline constexpr int kFlightStates = 3;

namespace est_detail {
// Two doubles, one per axis (GCC/Clang vector extension: one SSE2 or NEON
// register): the filter's per-model arithmetic runs on two axes at once, in
// two halves (x, y) and (z, spare; the spare lane mirrors z and is never
// published).
using Lanes = double __attribute__((vector_size(16)));
}  // namespace est_detail

// The models of two axes (structure of arrays, lane = axis): [w, b, d] and the
// symmetric P of each model, the model probabilities, the bias's
// Gauss-Markov mean in flight. Internal to FlightFilter.
struct FlightModels {
  using V = est_detail::Lanes;
  std::array<V, kFlightModels> xw{}, xb{}, xd{};
  std::array<V, kFlightModels> pww{}, pwb{}, pwd{}, pbb{}, pbd{}, pdd{};
  std::array<V, kFlightModels> mu{};
  V bias_ref{};  // the bias estimate at lift-off
};
// This sample's innovations of two axes, per model and of the mixture (lane = axis).
struct FlightInnovation {
  using V = est_detail::Lanes;
  std::array<V, kFlightModels> nu, s, cbar;
  V nu_mix, s_mix;
};

// The per-sample constants of the models, as lanes (built by configure():
// they change only with the parameters): measurement noise r, the bias's
// Gauss-Markov phi, phi^2 and noise gq, the pad's bias noise padq, per model
// the rate noise q, the Markov chain's stay - off (keep) and off.
struct FlightConsts {
  using V = est_detail::Lanes;
  V r{}, phi{}, phi2{}, gq{}, padq{};
  std::array<V, kFlightModels> q{}, keep{}, off{};
};

class FlightFilterProbe;  // tests: corrupts one model as a numerical fault would

class FlightFilter final : public RateFilter {
 public:
  FlightFilter();
  FilterConfigStatus configure(const FlightFilterParams& p, const FlightProgram& program, const GyroCalibration& cal);

  FilterKind kind() const override { return FilterKind::kFlight; }
  void reset() override;
  void on_liftoff(double t_s) override;
  StepResult step(const FilterInput& in) override;
  Vec3 rate_dps() const override;
  Mat3 rate_covariance_dps2() const override;  // diagonal: each axis' mixture variance
  Vec3 sigma_dps() const override { return sigma_of(Vec3(ax_[0].pw, ax_[1].pw, ax_[2].pw)); }
  bool aligned() const override { return aligned_; }
  bool reopened_last_step() const override { return reopened_; }
  bool manoeuvre() const override { return manoeuvre_; }
  const FilterCounters& counters() const override { return counters_; }
  // The quiet model's bias and drift at lift-off (apply_event of stage 0).
  bool liftoff_alignment(AlignmentState& out) const override;
  // Resume in flight (restarted firmware). Both cases: the rate unknown
  // (variance max_variance_dps2: the first sample sets it) and the three
  // models equally likely (the vehicle may be manoeuvring). Lift-off known:
  // the bias and drift from the recorded alignment, the bias variance grown
  // by the Gauss-Markov wander over r.flight_time_s (what the uninterrupted
  // filter's predictions added), the programme followed from its stage at
  // r.flight_time_s on. Lift-off unknown: the programme is not followed (no
  // events), the bias starts at the calibration's nominal with variance
  // turn_on_bias_sigma^2 + bias_gm_sigma^2 and is a random constant (+ its
  // random walk), not a wander about a lift-off estimate: in flight the rate
  // and a constant bias are one observable, so the rate's variance keeps the
  // bias's doubt instead of the Gauss-Markov decay forgetting it; aligned()
  // stays false.
  void resume_in_flight(const FlightResume& r) override;

  // Diagnostics/tests: model probabilities and the mixture's state of an axis.
  std::array<double, kFlightModels> model_probabilities(int axis) const {
    std::array<double, kFlightModels> p{};
    for (int j = 0; j < kFlightModels; ++j) p[j] = m_[half(axis)].mu[j][lane(axis)];
    return p;
  }
  Vec3 axis_state(int axis) const;
  double last_gate_chi2() const { return last_d2_; }
  const FlightFilterParams& params() const { return params_; }

 private:
  friend class FlightFilterProbe;
  // One axis: the three models' states and covariances (structure of arrays:
  // the per-model loops are straight-line code), their probabilities and the
  // published mixture.
  struct Axis {
    double w = 0.0, pw = 0.0;   // published mixture rate and variance
    double w_ref = 0.0;         // the rate at alignment (consider excursions)
    double w_good = 0.0;        // the last finite published rate (numerical repair)
    double consider_var = 0.0;  // consider variance already given to the bias
  };

  // resume_in_flight's model state.
  void resume_models(const AlignmentState& a, double bias_decay, const Vec3& w);
  void set_consts();  // consts_, consider_*_ from params_ and the members above (configure, constructor)
  void apply_event(int stage);
  void add_consider();
  // D: the drift coefficient is estimated (a third state per model).
  template <bool D>
  StepResult step_models(const FilterInput& in);
  template <bool D>
  bool reopen_for_motion(std::array<FlightInnovation, 2>& v, const double (&d2a)[3], const Vec3& zc, double hd);
  void finish_step(bool motion);
  bool persistent_motion(const std::array<FlightInnovation, 2>& v);
  bool agrees_with_run(int axis, double nu) const;
  // Lane of `axis` in the halves: (half, lane).
  static constexpr int half(int axis) { return axis / 2; }
  static constexpr int lane(int axis) { return axis % 2; }
  void combine();
  void check();
  // check()'s tests on all models and axes at once: true if none needs a repair.
  bool models_sound() const;
  double drift_regressor(const FilterInput& in) const;

  FlightFilterParams params_{};
  FlightProgram program_ = FlightProgram::paper2012();
  Mat3 cal_inv_ = Mat3::Identity();
  Vec3 cal_bias_ = Vec3::Zero();
  std::array<double, kFlightModels> q_{};             // rate variance per sample, per model
  std::array<double, kFlightModels> stay_{}, off_{};  // Markov chain: stay, and to each other model
  double gm_phi_ = 1.0, gm_q_ = 0.0, pad_bias_q_ = 0.0;
  bool drift_ = false;                  // the drift term is modelled
  est_detail::Lanes unmodelled_var_{};  // manoeuvre_unmodelled_sigma_dps^2
  FlightConsts consts_{};
  double consider_sf2_ = 0.0, consider_ma2_ = 0.0;  // the consider terms' scale_factor_sigma^2, misalignment^2 (rad^2)
  std::array<FlightModels, 2> m_{};                 // axes (x, y) and (z, spare)
  std::array<Axis, 3> ax_{};
  est_detail::StageTracker stages_{};
  Vec3 applied_nominal_ = Vec3::Zero();  // programme rate already applied to the state
  AlignmentState liftoff_align_{};       // the quiet model's bias/drift at lift-off
  bool in_flight_ = false;
  bool aligned_ = false;
  bool reopened_ = false;
  bool manoeuvre_ = false;
  double last_d2_ = 0.0;
  int gated_run_ = 0;                 // consecutive gated samples
  int check_countdown_ = 1;           // samples to the next full covariance check
  std::array<int, 3> gated_sign_{};   // signs of the run's large innovations (0: small)
  std::array<double, 3> gated_nu_{};  // the run's last innovations (deg/s; 0: no run)
  FilterCounters counters_{};
};

}  // namespace bins
