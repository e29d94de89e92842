// FlightFilter (the IMM flight rate filter): black-box behaviour, one case
// per path: alignment, programme events, the models' switching, the gate and
// the persistent-motion re-open (never locking out), honest sigma, the
// numerical repair, bad parameters; and its update arithmetic against a plain
// dense Kalman filter.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "bins/estimation/flight_filter.hpp"
#include "support/fp_traps.hpp"
#include "support/sample_period.hpp"

namespace bins {
namespace {

using test_consts::kT;
constexpr double kPad = 60.0;

struct Rig {
  explicit Rig(FlightFilterParams p = {}, FlightProgram prog = FlightProgram::paper2012(), GyroCalibration cal = {})
      : program(prog) {
    status = f.configure(p, prog, cal);
  }
  // Truth: still on the pad, the programme plus `dev` in flight; gyro: bias + white noise.
  StepResult step(int k, const Vec3& dev = Vec3::Zero(), const Vec3& err = Vec3::Zero(), bool noise = true) {
    FilterInput in;
    in.t_s = k * kT;
    in.flight_time_s = in.t_s - kPad;
    in.in_flight = in.flight_time_s >= 0.0;
    truth = in.in_flight ? Vec3(program.nominal_rate_dps(in.flight_time_s) + dev) : Vec3::Zero();
    in.z_dps = truth + bias + err;
    if (noise) in.z_dps += Vec3(n(rng), n(rng), n(rng));
    last_z = in.z_dps;
    return f.step(in);
  }
  Vec3 last_z = Vec3::Zero();
  Vec3 sigma() const { return f.sigma_dps(); }
  FlightFilter f;
  FlightProgram program;
  FilterConfigStatus status;
  Vec3 bias = Vec3(0.31, -0.42, 0.17);  // a turn-on bias of the default sensor's size
  Vec3 truth = Vec3::Zero();
  std::mt19937_64 rng{11};
  std::normal_distribution<double> n{0.0, 0.2};
};

int pad_samples() { return static_cast<int>(kPad / kT); }
int tick_at(double flight_s) { return static_cast<int>(std::lround((kPad + flight_s) / kT)); }

TEST(FlightFilter, PadAlignmentEstimatesTheTurnOnBias) {
  Rig r;
  ASSERT_EQ(r.status, FilterConfigStatus::kOk);
  EXPECT_FALSE(r.f.aligned());
  for (int k = 1; k < pad_samples(); ++k) ASSERT_EQ(r.step(k), StepResult::kAccepted);
  EXPECT_TRUE(r.f.aligned());
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(r.f.axis_state(i)[kStateBias] - r.bias[i]), 4.0 * 0.2 / std::sqrt(pad_samples() - 1.0));
    EXPECT_EQ(r.f.rate_dps()[i], 0.0);  // still: the rate is known on the pad
    EXPECT_EQ(r.sigma()[i], 0.0);
  }
}

TEST(FlightFilter, FollowsTheProgrammeAndItsStepsWithoutLag) {
  Rig r;
  for (int k = 1; k <= tick_at(360.0); ++k) {
    ASSERT_NE(r.step(k), StepResult::kRejectedGate);
    const double tf = k * kT - kPad;
    // At each programme event the step is applied at once (no lag: far less
    // than the step left), the error within the sigma the step's doubt gives.
    for (double ev : {0.0, 110.0, 354.0}) {
      if (tf >= ev && tf < ev + kT) {
        const Vec3 step =
            r.program.nominal_rate_dps(ev) - (ev > 0.0 ? r.program.nominal_rate_dps(ev - 1.0) : Vec3::Zero());
        for (int i = 0; i < 3; ++i) {
          const double err = std::abs(r.f.rate_dps()[i] - r.truth[i]);
          EXPECT_LT(err, 3.0 * r.sigma()[i]) << tf << " axis " << i;
          if (step[i] != 0.0) { EXPECT_LT(err, 0.25 * std::abs(step[i])) << tf << " axis " << i; }
        }
      }
      if (tf >= ev + 2.0 && tf < ev + 2.0 + kT) {
        // The paper's settled band (max 0.035 deg/s); gcc -O2 gives 0.029 here,
        // clang -O1 (the sanitized tree) 0.031.
        EXPECT_LT((r.f.rate_dps() - r.truth).cwiseAbs().maxCoeff(), 0.035) << tf;
      }
    }
  }
  // The quiet model dominates while the data agree with the programme.
  EXPECT_GT(r.f.model_probabilities(2)[kModelQuiet], 0.9);
  EXPECT_FALSE(r.f.manoeuvre());
  EXPECT_LT((r.f.rate_dps() - r.truth).cwiseAbs().maxCoeff(), 0.02);
}

// At a programme event the quiet model takes the step exactly and a share of
// its probability goes to the turn model, which carries the step's doubt; the
// data then decide. Without the share the doubt would sit in models that
// weigh 1e-12 and be mixed away.
TEST(FlightFilter, AtAProgrammeEventTheDataDecideWhetherTheVehicleFollowedTheStep) {
  for (const double share : {0.2, 0.0}) {
    FlightFilterParams p;
    p.stage_step_turn_probability = share;
    Rig r(p);
    double turn_after_liftoff = -1.0;
    for (int k = 1; k <= tick_at(20.0); ++k) {
      ASSERT_EQ(r.step(k), StepResult::kAccepted);
      if (turn_after_liftoff < 0.0 && k * kT - kPad >= 0.0) turn_after_liftoff = r.f.model_probabilities(2)[kModelTurn];
    }
    if (share > 0.0) {
      EXPECT_GT(turn_after_liftoff, 0.5 * share) << "the share moved at lift-off";
    } else {
      EXPECT_LT(turn_after_liftoff, 1e-3) << "nothing moved";
    }
    // The vehicle followed the programme: the quiet model is back, the
    // estimate on it.
    EXPECT_GT(r.f.model_probabilities(2)[kModelQuiet], 0.9) << share;
    EXPECT_LT((r.f.rate_dps() - r.truth).cwiseAbs().maxCoeff(), 0.035) << share;
  }
}

TEST(FlightFilter, ARealDeviationFromTheProgrammeIsFollowedWithAnHonestSigma) {
  // 0.15 deg/s off the programme on z from t = 30 s: within a few seconds the
  // estimate follows the truth, and its sigma covers the error.
  Rig r;
  const Vec3 dev(0.0, 0.0, 0.15);
  int misses = 0, n = 0;
  for (int k = 1; k <= tick_at(80.0); ++k) {
    const double tf = k * kT - kPad;
    (void)r.step(k, tf >= 30.0 ? dev : Vec3::Zero());
    if (tf > 40.0) {
      ++n;
      const double e = std::abs(r.f.rate_dps()[2] - r.truth[2]);
      if (e > 3.0 * r.sigma()[2]) ++misses;
      EXPECT_LT(e, 0.1) << tf;
    }
  }
  EXPECT_LT(misses, n / 50) << "error beyond 3 sigma in " << misses << " of " << n;
}

TEST(FlightFilter, ItsSigmaIsExactlyThatOfItsPublishedCovariance) {
  // sigma_dps() is computed from the axes' variances, not from the 3x3: the
  // same numbers, bit for bit, on the pad and through the programme's steps.
  Rig r;
  int compared = 0;
  for (int k = 1; k <= tick_at(12.0); k += (k < pad_samples() - 5 ? 50 : 1)) {
    r.step(k, Vec3(0.3, -0.2, 0.1));
    const Vec3 want = RateFilter::sigma_of(r.f.rate_covariance_dps2().diagonal());
    for (int i = 0; i < 3; ++i) ASSERT_EQ(r.sigma()[i], want[i]) << "step " << k << " axis " << i;
    ++compared;
  }
  EXPECT_GT(compared, 300);
}

TEST(FlightFilter, IsolatedOutlierIsGatedAndCountedOutliersBurstStaysRejected) {
  Rig r;
  for (int k = 1; k < tick_at(20.0); ++k) (void)r.step(k);
  const Vec3 x = r.f.rate_dps();
  EXPECT_EQ(r.step(tick_at(20.0), Vec3::Zero(), Vec3(5.0, -5.0, 5.0)), StepResult::kRejectedGate);
  EXPECT_EQ(r.f.counters().rejected_gate, 1u);
  EXPECT_LT((r.f.rate_dps() - x).cwiseAbs().maxCoeff(), 1e-4) << "a gated sample only predicts (and mixes)";
  // Random-signed outliers in a row never look like motion.
  std::mt19937_64 g(3);
  for (int k = tick_at(20.0) + 1; k < tick_at(20.0) + 10; ++k) {
    const Vec3 o((g() & 1 ? 5.0 : -5.0), (g() & 2 ? 5.0 : -5.0), (k & 1) ? 5.0 : -5.0);
    EXPECT_EQ(r.step(k, Vec3::Zero(), o), StepResult::kRejectedGate);
  }
  EXPECT_EQ(r.f.counters().reopenings, 1u) << "only lift-off's event";
}

TEST(FlightFilter, NeverLocksOutOnALargeRealStep) {
  // 1.5 deg/s off the programme at the first staging (beyond the gate on its
  // own): after persistent_gate_samples samples the motion is taken, the
  // estimate follows, the manoeuvre flag shows it.
  Rig r;
  const Vec3 dev(0.0, 0.0, 1.5);
  int gated = 0;
  bool flagged = false;
  for (int k = 1; k <= tick_at(140.0); ++k) {
    const double tf = k * kT - kPad;
    if (r.step(k, tf >= 110.0 ? dev : Vec3::Zero()) == StepResult::kRejectedGate && tf >= 110.0) ++gated;
    flagged = flagged || (tf >= 110.0 && r.f.manoeuvre());
  }
  EXPECT_LE(gated, 2) << "taken after 3 gated samples in a row";
  EXPECT_TRUE(flagged);
  // Lift-off and staging at least; the persistent motion is taken either by
  // staging's own re-opening or by one of its own (rounding decides which).
  EXPECT_GE(r.f.counters().reopenings, 2u) << "lift-off, staging";
  EXPECT_GE(r.f.counters().manoeuvre_entries, 1u);
  EXPECT_LT(std::abs(r.f.rate_dps()[2] - r.truth[2]), 0.05);
  EXPECT_LT(std::abs(r.f.rate_dps()[2] - r.truth[2]), 3.0 * r.sigma()[2] + 1e-9);
}

TEST(FlightFilter, PredictOnlyGrowsTheSigmaInFlight) {
  Rig r;
  for (int k = 1; k <= tick_at(10.0); ++k) (void)r.step(k);
  const double s0 = r.sigma()[0];
  FilterInput in;
  in.in_flight = true;
  in.has_measurement = false;
  for (int k = 1; k <= 50; ++k) {
    in.t_s = kPad + 10.0 + k * kT;
    in.flight_time_s = in.t_s - kPad;
    EXPECT_EQ(r.f.step(in), StepResult::kPredictOnly);
  }
  EXPECT_GT(r.sigma()[0], s0);
}

TEST(FlightFilter, NonFiniteInputIsRejectedAndLeavesTheStateAlone) {
  Rig r;
  for (int k = 1; k < 100; ++k) (void)r.step(k);
  const Vec3 b = r.f.axis_state(1);
  FilterInput in;
  in.t_s = 100 * kT;
  in.z_dps = Vec3(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_EQ(r.f.step(in), StepResult::kRejectedInvalid);
  in.z_dps = Vec3::Zero();
  in.t_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(r.f.step(in), StepResult::kRejectedInvalid);
  EXPECT_EQ(r.f.counters().rejected_invalid, 2u);
  EXPECT_EQ(r.f.axis_state(1), b);
}

}  // namespace

// Reaches inside to corrupt one model the way a numerical fault would.
class FlightFilterProbe {
 public:
  static void poison(FlightFilter& f, int model, int axis, bool nan) {
    FlightModels& m = f.m_[FlightFilter::half(axis)];
    m.pww[model][FlightFilter::lane(axis)] = nan ? std::numeric_limits<double>::quiet_NaN() : -1.0;
  }
  // Sets the element of `axis` in a model array of its half (e.g.
  // &FlightModels::pdd). A setter, not a reference: Clang binds no reference
  // to an element of a vector-extension type.
  using Field = std::array<FlightModels::V, kFlightModels> FlightModels::*;
  static void set(FlightFilter& f, Field e, int model, int axis, double value) {
    (f.m_[FlightFilter::half(axis)].*e)[model][FlightFilter::lane(axis)] = value;
  }
};

namespace {

TEST(FlightFilter, ACorruptedCovarianceIsRepairedAndCounted) {
  for (bool nan : {true, false}) {
    Rig r;
    for (int k = 1; k <= tick_at(5.0); ++k) (void)r.step(k);
    {
      const test::ScopedFpTrapsOff traps_off;  // until the filter's check repairs it
      FlightFilterProbe::poison(r.f, kModelTurn, 1, nan);
      for (int k = tick_at(5.0) + 1; k <= tick_at(6.0); ++k) (void)r.step(k);
    }
    for (int k = tick_at(6.0) + 1; k <= tick_at(7.0); ++k) (void)r.step(k);
    EXPECT_GE(r.f.counters().covariance_repairs, 1u) << (nan ? "NaN" : "negative variance");
    EXPECT_TRUE(std::isfinite(r.f.rate_dps()[1]));
    EXPECT_TRUE(std::isfinite(r.sigma()[1]));
    EXPECT_LT(std::abs(r.f.rate_dps()[1] - r.truth[1]), 0.1);
  }
}

TEST(FlightFilter, EveryKindOfCorruptionIsFoundWithinASecond) {
  // What check() tests (a non-finite element, a negative variance, unsound
  // probabilities), on every axis: found and repaired within its period.
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const std::pair<FlightFilterProbe::Field, double> kinds[] = {{&FlightModels::xb, inf},   {&FlightModels::pbb, -1.0},
                                                               {&FlightModels::pdd, -1.0}, {&FlightModels::pwb, nan},
                                                               {&FlightModels::mu, nan},   {&FlightModels::mu, -0.5}};
  for (const auto& [field, value] : kinds) {
    for (int axis = 0; axis < 3; ++axis) {
      Rig r;
      for (int k = 1; k <= tick_at(5.0); ++k) (void)r.step(k);
      {
        const test::ScopedFpTrapsOff traps_off;
        FlightFilterProbe::set(r.f, field, kModelKick, axis, value);
        for (int k = tick_at(5.0) + 1; k <= tick_at(6.0); ++k) (void)r.step(k);
      }
      EXPECT_GE(r.f.counters().covariance_repairs, 1u) << "axis " << axis << " value " << value;
      for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(r.sigma()[i]));
    }
  }
}

TEST(FlightFilter, AbsurdInputIsRefusedBeforeTheArithmetic) {
  Rig r;
  for (int k = 1; k <= tick_at(5.0); ++k) (void)r.step(k);
  FilterInput in;
  in.t_s = kPad + 5.04;
  in.flight_time_s = 5.04;
  in.in_flight = true;
  in.z_dps = Vec3(1e160, 0.0, 0.0);  // finite, but nu^2 would overflow
  EXPECT_EQ(r.f.step(in), StepResult::kRejectedInvalid);
  EXPECT_TRUE(std::isfinite(r.f.rate_dps()[0]));
}

TEST(FlightFilter, BadParametersAreRefusedAndTheOldConfigurationKept) {
  Rig r;
  ASSERT_EQ(r.status, FilterConfigStatus::kOk);
  FlightFilterParams p;
  p.measurement_noise_dps2 = -1.0;
  EXPECT_EQ(r.f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kBadNoise);
  p = FlightFilterParams{};
  p.quiet_stay_probability = 1.5;
  EXPECT_EQ(r.f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kBadNoise);
  p = FlightFilterParams{};
  p.persistent_gate_samples = 2.5;
  EXPECT_EQ(r.f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kBadThreshold);
  p = FlightFilterParams{};
  p.earth_rate_dps = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_EQ(r.f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kBadRate);
  GyroCalibration cal;
  cal.matrix = Mat3::Zero();
  EXPECT_EQ(r.f.configure(FlightFilterParams{}, FlightProgram::paper2012(), cal), FilterConfigStatus::kBadCalibration);
  FlightProgram bad = FlightProgram::paper2012();
  bad.stages[1].start_s = -1.0;
  EXPECT_EQ(r.f.configure(FlightFilterParams{}, bad, GyroCalibration{}), FilterConfigStatus::kBadProgram);
  EXPECT_EQ(r.f.params().measurement_noise_dps2, FlightFilterParams{}.measurement_noise_dps2);
}

TEST(FlightFilter, EveryRangeInTheParameterTableIsEnforced) {
  // The table is the one owner of the ranges: each bound, just outside, is refused.
  for (const NumberSpec<FlightFilterParams>& s : kFlightFilterNumbers) {
    for (double v : {s.lo - (std::abs(s.lo) + 1.0) * 1e-6, s.hi + (std::abs(s.hi) + 1.0) * 1e-6}) {
      FlightFilterParams p;
      p.*(s.field) = v;
      FlightFilter f;
      EXPECT_NE(f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kOk)
          << s.key << " = " << v;
    }
  }
}

// The packed, per-lane arithmetic against a plain dense Kalman filter: with
// every stay probability 1 the models never mix, and the published rate is
// the quiet model's (the others weigh 1e-12, and no probability moves at
// the lift-off event), so pad and flight must match the textbook KF on [w, b]
// with the same models: the pad (w known, bias random walk), the lift-off step
// taken exactly (the quiet model's), then rate random walk q and the
// Gauss-Markov bias about its lift-off value, updates in the dense Joseph form.
TEST(FlightFilter, UpdateAgreesWithTheDenseJosephFormula) {
  FlightFilterParams p;
  p.quiet_stay_probability = 1.0;
  p.turn_stay_probability = 1.0;
  p.kick_stay_probability = 1.0;
  p.scale_factor_sigma = 0.0;
  p.misalignment_sigma_rad = 0.0;
  p.stage_step_sigma_dps = 0.01;  // the manoeuvre models' doubt: not in the quiet model
  p.stage_step_fraction = 0.0;
  p.stage_step_turn_probability = 0.0;
  p.quiet_rate_noise_dps2 = 1e-6;  // large enough that the rate moves
  p.manoeuvre_unmodelled_sigma_dps = 0.0;
  Rig r(p);
  using M2 = Eigen::Matrix2d;
  using V2 = Eigen::Vector2d;
  const double R = p.measurement_noise_dps2, T = 0.04;
  const double phi = std::exp(-T / p.bias_gm_tau_s);
  const double gq = p.bias_gm_sigma_dps * p.bias_gm_sigma_dps * (1 - phi * phi) +
                    p.bias_rw_dps_per_sqrt_s * p.bias_rw_dps_per_sqrt_s * T;
  const double qpad = p.bias_rw_dps_per_sqrt_s * p.bias_rw_dps_per_sqrt_s * T;
  const Eigen::RowVector2d H(1.0, 1.0);
  const int axis = 2;  // z: the lift-off step is -0.59 deg/s
  V2 x(0.0, 0.0);
  M2 P = M2::Zero();
  P(1, 1) = p.turn_on_bias_sigma_dps * p.turn_on_bias_sigma_dps;
  double bref = 0.0;
  bool flight = false;
  double worst = 0.0, worst_var = 0.0;
  for (int k = 1; k <= tick_at(20.0); ++k) {
    ASSERT_EQ(r.step(k), StepResult::kAccepted);
    const double tf = k * kT - kPad;
    if (tf >= 0.0 && !flight) {
      flight = true;
      bref = x[1];
      x[0] += r.program.nominal_rate_dps(0.0)[axis];
    }
    if (flight) {
      x[1] = bref + phi * (x[1] - bref);
      P(0, 1) *= phi;
      P(1, 0) *= phi;
      P(1, 1) = phi * phi * P(1, 1) + gq;
      P(0, 0) += p.quiet_rate_noise_dps2;
    } else {
      P(1, 1) += qpad;
    }
    // The measurement the rig gave the filter: truth + bias + noise (recover it
    // from the filter's own input: the rig keeps the last truth; replay the noise).
    const double z = r.last_z[axis];
    const double S = (H * P * H.transpose())(0, 0) + R;
    const V2 K = P * H.transpose() / S;
    x += K * (z - (H * x)(0, 0));
    const M2 A = M2::Identity() - K * H;
    P = A * P * A.transpose() + K * R * K.transpose();
    if (!flight) P(0, 0) = P(0, 1) = P(1, 0) = 0.0;  // the pad pins the rate
    worst = std::max(worst, std::abs(r.f.rate_dps()[axis] - x[0]));
    worst_var = std::max(worst_var, std::abs(r.f.rate_covariance_dps2()(axis, axis) - P(0, 0)) / (P(0, 0) + 1e-30));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_var, 1e-6);
}

}  // namespace
}  // namespace bins
