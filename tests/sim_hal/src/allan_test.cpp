// bins-allan's analysis on static logs simulated through the sim's gyro model
// with known N, B, K: each figure is recovered within 3 sigma of its stated
// (bootstrap) uncertainty, the uncertainty is honest (coverage at 2 sigma),
// and a wrong model -- doubled N, doubled B, quadrupled K (K is the loosest:
// +-25-40 % from half an hour) -- is rejected at 3 sigma. Also the sampling
// checks and the candump path. Cost: ~3 s on the host (12 half-hour logs,
// 20 bootstrap replicas each); host only (see CMakeLists.txt).
#include "bins/sim/allan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bins/protocol/codec.hpp"
#include "bins/sim/gyro_model.hpp"
#include "replay_log.hpp"
#include "support/sample_period.hpp"

namespace bins::sim {
namespace {

using test_consts::kT;

struct Known {
  double n, b, k;  // deg/sqrt(s), deg/s, deg/s/sqrt(s)
};

// A static log (the pad: true rate 0) of `seconds` from GyroModel with only
// white noise (untruncated, sigma = N / sqrt(T)), the flicker sum B and the
// random walk K; the paper's constant terms stay (a constant does not change
// an Allan deviation), its decaying domega/sqrt(t) is off.
std::array<std::vector<double>, 3> static_log(const Known& k, double seconds, std::uint64_t seed, double lsb = 0.0) {
  SimParams s;
  s.pad_s = seconds + 1.0;
  SimErrorModelParams& e = s.error_model;
  e.random_drift_deg_per_sqrt_h = 0.0;
  e.truncate_at_3sigma = false;
  e.noise_sigma_dps = k.n / std::sqrt(kT);
  e.bias_instability_dps = k.b;
  e.bias_rw_dps_per_sqrt_s = k.k;
  e.quantisation_lsb_dps = lsb;
  GyroModel m(s, FlightProgram::paper2012());
  m.start_run(seed, 0);
  std::array<std::vector<double>, 3> y;
  const auto n = static_cast<std::size_t>(seconds / kT);
  for (std::size_t i = 1; i <= n; ++i) {
    const Vec3 v = m.sample(static_cast<double>(i) * kT).measured_dps;
    for (int a = 0; a < 3; ++a) y[static_cast<std::size_t>(a)].push_back(v[a]);
  }
  return y;
}

struct Tally {
  int checks = 0, within2 = 0;
};

void recover(const Known& k, std::uint64_t seed, Tally& t) {
  const auto y = static_log(k, 1800.0, seed);
  allan::Options opt;
  opt.bootstrap = 20;
  opt.seed = seed + 100;
  for (std::uint32_t a = 0; a < 3; ++a) {
    const allan::AxisResult r = allan::analyse(y[a].data(), y[a].size(), kT, opt, a);
    const struct {
      const allan::Figure& f;
      double truth, wrong;
      const char* name;
    } figs[] = {{r.n, k.n, 2.0 * k.n, "N"}, {r.b, k.b, 2.0 * k.b, "B"}, {r.k, k.k, 4.0 * k.k, "K"}};
    for (const auto& f : figs) {
      SCOPED_TRACE(std::string(f.name) + " axis " + std::to_string(a) + " seed " + std::to_string(seed));
      EXPECT_GT(f.f.sigma, 0.0);
      EXPECT_TRUE(f.f.consistent_with(f.truth, 3.0))
          << f.f.value << " +- " << f.f.sigma << " (raw " << f.f.raw << ") vs " << f.truth;
      EXPECT_FALSE(f.f.consistent_with(f.wrong, 3.0))
          << "a wrong model is detected: " << f.f.value << " +- " << f.f.sigma << " vs " << f.wrong;
      ++t.checks;
      t.within2 += f.f.consistent_with(f.truth, 2.0);
    }
  }
}

TEST(Allan, RecoversKnownFiguresWithinTheirUncertainty) {
  Tally t;
  for (std::uint64_t seed : {1, 2}) {
    recover({0.04, 0.01, 2e-3}, seed, t);        // K visible from ~75 s
    recover({0.02, 0.004, 1e-3}, seed + 10, t);  // quieter unit, K from ~50 s
  }
  // Honest uncertainty: about 95 % of the figures within 2 sigma (36 checks: at least 31).
  EXPECT_GE(t.within2, 31) << t.within2 << " of " << t.checks;
}

TEST(Allan, TheoryOfTheFitModelIsTheSimsOwn) {
  // The overlapping estimator on a long white log: sigma^2(tau) = N^2 / tau.
  const auto y = static_log({0.04, 0.0, 0.0}, 3600.0, 5);
  const allan::Curve c = allan::overlapping(y[0].data(), y[0].size(), kT, allan::cluster_sizes(y[0].size()));
  for (std::size_t j = 0; j < c.tau_s.size(); ++j) {
    if (c.edf[j] < 50) continue;
    EXPECT_NEAR(c.avar[j] / (0.04 * 0.04 / c.tau_s[j]), 1.0, 4.0 / std::sqrt(c.edf[j])) << "tau " << c.tau_s[j];
  }
  const allan::Coefficients f = allan::fit(c);
  EXPECT_NEAR(std::sqrt(f.n2), 0.04, 0.0005);
  EXPECT_LT(std::sqrt(f.b2), 0.002);
}

TEST(Allan, SamplingChecks) {
  const auto y = static_log({0.04, 0.0, 0.0}, 100.0, 7, 0.07326);
  std::vector<double> t;
  for (std::size_t i = 0; i < y[0].size(); ++i) t.push_back(static_cast<double>(i) * kT);
  allan::Sampling s;
  EXPECT_EQ(allan::check_sampling(t, y.data(), 1000, s), "");
  EXPECT_NEAR(s.period_s, kT, 1e-12);
  EXPECT_NEAR(s.lsb, 0.07326, 1e-9) << "the output grid is found";
  std::array<std::vector<double>, 3> requant = y;  // the LSB re-quantised to 0.01 (a CAN frame)
  for (auto& v : requant)
    for (double& x : v) x = 0.01 * std::round(x / 0.01);
  EXPECT_EQ(allan::check_sampling(t, requant.data(), 1000, s), "");
  EXPECT_NEAR(s.lsb, 0.01, 1e-9) << "steps of 0.07 and 0.08: the grid is their 0.01";
  std::array<std::vector<double>, 3> smooth = static_log({0.04, 0.0, 0.0}, 100.0, 7);
  EXPECT_EQ(allan::check_sampling(t, smooth.data(), 1000, s), "");
  EXPECT_EQ(s.lsb, 0.0) << "no grid in an unquantised log";
  EXPECT_EQ(s.gaps, 0u);
  EXPECT_NE(allan::check_sampling(t, y.data(), 5000, s).find("too short"), std::string::npos);
  auto t2 = t;
  t2[10] = t2[9];
  EXPECT_NE(allan::check_sampling(t2, y.data(), 1000, s).find("does not increase"), std::string::npos);
  auto y2 = y;
  y2[1][20] = NAN;
  EXPECT_NE(allan::check_sampling(t, y2.data(), 1000, s).find("non-finite"), std::string::npos);
  auto y3 = y;
  std::fill(y3[2].begin(), y3[2].end(), 0.5);
  EXPECT_NE(allan::check_sampling(t, y3.data(), 1000, s).find("axis z is constant"), std::string::npos);
  EXPECT_LT(allan::fit(allan::overlapping(y3[2].data(), y3[2].size(), kT, allan::cluster_sizes(y3[2].size()))).n2,
            1e-30)
      << "a constant log fits to (rounding-level) zero, no division by zero";
  auto t3 = t;  // 1 of 40 samples missing: 2.5 % gaps
  for (std::size_t i = 0; i < t3.size(); ++i) t3[i] += static_cast<double>(i / 40) * kT;
  EXPECT_NE(allan::check_sampling(t3, y.data(), 1000, s).find("gaps"), std::string::npos);
}

TEST(Allan, CandumpLogGivesTheSameSamplesToTheTransportGrid) {
  const auto y = static_log({0.04, 0.01, 0.0}, 60.0, 8);
  std::string log;
  for (std::size_t i = 0; i < y[0].size(); ++i) {
    protocol::GyroPayload g;
    for (std::size_t a = 0; a < 3; ++a) g.rate_dps[a] = y[a][i];
    g.seq = static_cast<std::uint8_t>(i);
    std::uint8_t d[8];
    protocol::encode_gyro(g, d, 8);
    char line[96];
    const double ts = 1700000000.0 + static_cast<double>(i) * kT;
    int w = std::snprintf(line, sizeof line, "(%.6f) vcan0 100#", ts);
    for (std::uint8_t b : d) w += std::snprintf(line + w, sizeof line - static_cast<std::size_t>(w), "%02X", b);
    log += std::string(line) + "\n";
  }
  const ReplayInput in = read_replay_input(log, "auto", Params{});
  ASSERT_TRUE(in.ok) << in.error;
  ASSERT_EQ(in.samples.size(), y[0].size());
  std::vector<double> t, ax[3];
  for (std::size_t i = 0; i < in.samples.size(); ++i) {
    t.push_back(static_cast<double>(in.samples[i].t_ns - in.samples[0].t_ns) * 1e-9);
    for (std::size_t a = 0; a < 3; ++a) {
      ax[a].push_back(in.samples[i].rate_dps[a]);
      EXPECT_NEAR(in.samples[i].rate_dps[a], y[a][i], 0.005 + 1e-9);
    }
  }
  allan::Sampling s;
  EXPECT_EQ(allan::check_sampling(t, ax, 1000, s), "");
  EXPECT_NEAR(s.period_s, kT, 1e-6);
  EXPECT_NEAR(s.lsb, 0.01, 1e-9) << "the CAN frame's 0.01 deg/s resolution";
  // Receive times jitter on a real bus (a frame 19 ms after the previous one
  // in a UML run): the sensor's sequence count gives its sample times.
  std::vector<hal::GyroSample> jit = in.samples;
  for (std::size_t i = 1; i + 1 < jit.size(); i += 7) jit[i].t_ns += 21000000;  // 21 ms late
  std::vector<double> tj = allan::sample_times(jit, false);
  EXPECT_NE(allan::check_sampling(tj, ax, 1000, s).find("not uniformly sampled"), std::string::npos);
  tj = allan::sample_times(jit, true);
  EXPECT_EQ(allan::check_sampling(tj, ax, 1000, s), "");
  EXPECT_NEAR(tj[100], 100 * kT, 1e-6);
  jit.erase(jit.begin() + 50, jit.begin() + 53);  // three frames lost
  tj = allan::sample_times(jit, true);
  EXPECT_NEAR(tj[60] - tj[49], 14 * kT, 1e-6);
  EXPECT_EQ(allan::check_sampling(tj, ax, 1000, s), "");
  EXPECT_EQ(s.gaps, 1u);
}

}  // namespace
}  // namespace bins::sim
