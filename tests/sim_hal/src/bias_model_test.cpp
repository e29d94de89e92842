// Gyro error model beyond the paper: turn-on bias, Gauss-Markov variance and
// correlation, random-walk growth, the flicker sum's Allan floor, output
// quantisation, the adis16350 preset, and that none of it touches the
// paper's draws. Cost: ~0.3 s.
#include "bins/sim/bias_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bins/sim/gyro_model.hpp"
#include "bins/sim/sim_random.hpp"
#include "support/sample_period.hpp"

namespace bins::sim {
namespace {

using test_consts::kT;

SimErrorModelParams only(void (*set)(SimErrorModelParams&)) {
  SimErrorModelParams e;
  e.scale_factor_sigma = 0;
  e.misalignment_sigma_deg = 0;
  e.bias_sigma_dps = 0;
  e.random_drift_deg_per_sqrt_h = 0;
  e.noise_sigma_dps = 0;
  e.truth_process_noise_dps2 = 0;
  set(e);
  return e;
}

TEST(InRunBias, GaussMarkovVarianceAndCorrelation) {
  const SimErrorModelParams e = only([](SimErrorModelParams& p) {
    p.bias_gm_sigma_dps = 0.1;
    p.bias_gm_tau_s = 10.0;
  });
  InRunBias b(e);
  std::mt19937_64 rng(1);
  b.start(rng);
  const int n = 200000, lag = 250;  // 8000 s = 800 tau; lag = tau
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[static_cast<std::size_t>(k)] = b.step(rng, kT).x();
  double m = 0, v = 0, c = 0;
  for (double y : x) m += y / n;
  for (int k = 0; k < n; ++k) v += (x[k] - m) * (x[k] - m) / n;
  for (int k = 0; k + lag < n; ++k) c += (x[k] - m) * (x[k + lag] - m) / (n - lag);
  EXPECT_NEAR(std::sqrt(v), 0.1, 0.015);     // sd of the estimate ~0.0035 (800 correlation times)
  EXPECT_NEAR(c / v, std::exp(-1.0), 0.06);  // correlation e^(-lag T / tau)
}

TEST(InRunBias, RandomWalkVarianceGrowsAsKSquaredT) {
  const SimErrorModelParams e = only([](SimErrorModelParams& p) { p.bias_rw_dps_per_sqrt_s = 1e-3; });
  InRunBias b(e);
  double s2 = 0.0;
  const int runs = 300, steps = 2500;  // 100 s
  for (int r = 0; r < runs; ++r) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(r) + 1);
    b.start(rng);
    EXPECT_EQ(b.total_dps(), Vec3::Zero()) << "a walk starts at 0";
    for (int k = 0; k < steps; ++k) b.step(rng, kT);
    s2 += b.total_dps().squaredNorm() / (3.0 * runs);
  }
  EXPECT_NEAR(s2 / (1e-6 * steps * kT), 1.0, 0.15);  // 900 samples: sd of the ratio ~0.05
}

TEST(InRunBias, FlickerSumHasAFlatAllanFloorAtB) {
  const FlickerSum f = FlickerSum::make(0.015, 1.0, 1e4);
  EXPECT_EQ(f.n, 5u);
  EXPECT_LT(f.ripple(), 0.05) << "flat within 5 % from 3 s to 3300 s";
  for (double tau : {3.0, 30.0, 300.0, 3000.0}) EXPECT_NEAR(std::sqrt(f.avar(tau)), 0.015, 0.015 * 0.05);
  EXPECT_LT(std::sqrt(f.avar(0.04)), 0.25 * 0.015) << "rolls off below tau_min";
  EXPECT_NEAR(std::sqrt(f.avar(0.04) / f.avar(0.01)), 2.0, 0.05) << "as a random walk: sqrt(tau)";
  // A single GM peaks at 0.6174 sigma at 1.89 tau_c.
  double peak = 0.0, at = 0.0;
  for (double tau = 0.1; tau < 1000.0; tau *= 1.01) {
    const double a = std::sqrt(avar_gauss_markov(1.0, 10.0, tau));
    if (a > peak) {
      peak = a;
      at = tau;
    }
  }
  EXPECT_NEAR(peak, kGmPeakFactor, 1e-3);
  EXPECT_NEAR(at / 10.0, kGmPeakTau, 0.02);
  // The small-tau series joins the closed form.
  EXPECT_NEAR(avar_gauss_markov(1.0, 1.0, 0.0499999) / avar_gauss_markov(1.0, 1.0, 0.0500001), 1.0, 1e-5);
}

TEST(InRunBias, TurnOnBiasIsConstantInARunAndSpreadAcrossRuns) {
  SimParams s;
  s.error_model = only([](SimErrorModelParams& p) { p.turn_on_bias_sigma_dps = 0.5; });
  GyroModel m(s, FlightProgram::paper2012());
  double s2 = 0.0;
  const int runs = 400;
  for (std::uint32_t r = 0; r < runs; ++r) {
    m.start_run(3, r);
    const Vec3 first = m.sample(kT).measured_dps;
    EXPECT_LT((m.sample(100.0).measured_dps - Vec3(0, 0, -0.59) - first).norm(), 1e-15)
        << "constant (pad truth 0, flight -0.59)";
    s2 += first.squaredNorm() / (3.0 * runs);
  }
  EXPECT_NEAR(std::sqrt(s2), 0.5, 0.05);
}

TEST(InRunBias, QuantisedOutputIsOnTheLsbGridAndWithinHalfAnLsb) {
  SimParams s;
  SimParams q = s;
  q.error_model.quantisation_lsb_dps = 0.07326;
  GyroModel a(s, FlightProgram::paper2012()), b(q, FlightProgram::paper2012());
  a.start_run(4, 1);
  b.start_run(4, 1);
  double mean_err = 0.0;
  const int n = 20000;
  for (int k = 1; k <= n; ++k) {
    const Vec3 ma = a.sample(k * kT).measured_dps, mb = b.sample(k * kT).measured_dps;
    for (int i = 0; i < 3; ++i) {
      const double steps = mb[i] / 0.07326;
      EXPECT_NEAR(steps, std::round(steps), 1e-9);
      EXPECT_LE(std::abs(mb[i] - ma[i]), 0.5 * 0.07326 + 1e-12);
      mean_err += (mb[i] - ma[i]) / (3.0 * n);
    }
  }
  EXPECT_NEAR(mean_err, 0.0, 0.002) << "noise (0.2) dithers the 0.073 step: no bias";
}

TEST(InRunBias, PaperTermsKeepTheirBitsWhenInRunTermsAreOn) {
  SimParams p;
  SimParams r = p;
  r.error_model.bias_instability_dps = 0.015;
  r.error_model.bias_rw_dps_per_sqrt_s = 5e-4;
  r.error_model.turn_on_bias_sigma_dps = 0.5;
  r.error_model.bias_gm_sigma_dps = 0.01;
  GyroModel a(p, FlightProgram::paper2012()), b(r, FlightProgram::paper2012());
  a.start_run(6, 2);
  b.start_run(6, 2);
  EXPECT_EQ(a.bias_dps(), b.bias_dps());
  EXPECT_EQ(a.h0(), b.h0());
  for (int k = 1; k < 3000; ++k) {
    const GyroTruthSample ga = a.sample(k * kT), gb = b.sample(k * kT);
    EXPECT_EQ(ga.truth_dps, gb.truth_dps);
    EXPECT_NEAR((gb.measured_dps - b.in_run_bias().total_dps() - ga.measured_dps).norm(), 0.0, 1e-14);
  }
}

TEST(InRunBias, Adis16350PresetTheoryMatchesItsDataSheetFigures) {
  const SimErrorModelParams e = SimErrorModelParams::adis16350();
  const FlickerSum f =
      FlickerSum::make(e.bias_instability_dps, e.bias_instability_tau_min_s, e.bias_instability_tau_max_s);
  double min_adev = 1e9, at = 0.0;
  for (double tau = kT; tau < 1e4; tau *= 1.05) {
    const double a = std::sqrt(avar_white(e.noise_sigma_dps, kT, tau) + f.avar(tau) +
                               avar_random_walk(e.bias_rw_dps_per_sqrt_s, kT, tau));
    if (a < min_adev) {
      min_adev = a;
      at = tau;
    }
  }
  // The whole curve's minimum (what a data sheet calls in-run bias stability)
  // is within 10 % of B = 0.015 deg/s, at 10^1..10^3 s.
  EXPECT_NEAR(min_adev / 0.015, 1.0, 0.10);
  EXPECT_GT(at, 10.0);
  EXPECT_LT(at, 1000.0);
  // N = sigma sqrt(T) = 0.04 deg/sqrt(s) = 2.4 deg/sqrt(h).
  EXPECT_NEAR(e.noise_sigma_dps * std::sqrt(kT) * 60.0, 2.4, 1e-9);
}

}  // namespace
}  // namespace bins::sim
