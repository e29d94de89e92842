// The paper's truth and gyro error model (eq. 3-4, Table 1-2).
#include "bins/sim/gyro_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace bins::sim {
namespace {

SimParams quiet() {
  SimParams s;
  s.error_model.scale_factor_sigma = 0;
  s.error_model.misalignment_sigma_deg = 0;
  s.error_model.bias_sigma_dps = 0;
  s.error_model.random_drift_deg_per_sqrt_h = 0;
  s.error_model.noise_sigma_dps = 0;
  s.error_model.truth_process_noise_dps2 = 0;
  return s;
}

TEST(GyroModel, TruthFollowsPadThenProgram) {
  SimParams s = quiet();
  s.earth_rate_dps = Vec3(0.001, 0.002, 0.003);
  GyroModel m(s, FlightProgram::paper2012());
  m.start_run(1, 0);
  EXPECT_EQ(m.sample(30.0).truth_dps, s.earth_rate_dps);
  EXPECT_DOUBLE_EQ(m.sample(60.0).truth_dps.z(), -0.59);
  EXPECT_DOUBLE_EQ(m.sample(60.0 + 110.0).truth_dps.z(), -0.11);
  EXPECT_DOUBLE_EQ(m.sample(60.0 + 354.0).truth_dps.z(), 0.1);
  EXPECT_DOUBLE_EQ(m.sample(60.0 + 354.04).measured_dps.z(), 0.1);
}

TEST(GyroModel, MeasurementEquationEq4) {
  SimParams s = quiet();
  s.error_model.scale_factor_sigma = 0.01;
  s.error_model.misalignment_sigma_deg = 0.25;
  s.error_model.bias_sigma_dps = 0.015;
  s.error_model.random_drift_deg_per_sqrt_h = 4.2;
  s.error_model.drift_time_origin = DriftTimeOrigin::kPowerOn;  // t below is from power-on
  GyroModel m(s, FlightProgram::paper2012());
  m.start_run(7, 3);
  const double t = 100.0;
  GyroTruthSample g = m.sample(t);
  const Vec3 expect =
      (Mat3::Identity() + m.h0()) * g.truth_dps + m.bias_dps() + m.drift_deg_per_sqrt_s() / std::sqrt(t);
  EXPECT_NEAR((g.measured_dps - expect).norm(), 0.0, 1e-15);
  // eq. 3 sign pattern: H0(1,0) = -dalpha_yx, so H0 is not symmetric in general.
  EXPECT_NE(m.h0()(0, 1), m.h0()(1, 0));
  // radians: |dalpha| <= 3 sigma = 0.75 deg
  EXPECT_LE(m.h0()(0, 1), 0.75 * M_PI / 180.0 + 1e-15);
}

TEST(GyroModel, DrawsAreTruncatedAt3SigmaAndSpreadAsConfigured) {
  SimParams s = quiet();
  s.error_model.bias_sigma_dps = 0.015;
  GyroModel m(s, FlightProgram::paper2012());
  double sum2 = 0, mx = 0;
  const int n = 4000;
  for (int r = 0; r < n; ++r) {
    m.start_run(1, static_cast<std::uint32_t>(r));
    for (int a = 0; a < 3; ++a) {
      sum2 += m.bias_dps()[a] * m.bias_dps()[a];
      mx = std::max(mx, std::abs(m.bias_dps()[a]));
    }
  }
  const double sd = std::sqrt(sum2 / (3.0 * n));
  EXPECT_NEAR(sd, 0.015 * 0.986, 0.0006);  // truncated normal sd = 0.9866 sigma
  EXPECT_LE(mx, 0.045);
}

TEST(GyroModel, DriftTimeOrigins) {
  SimParams s = quiet();
  s.error_model.random_drift_deg_per_sqrt_h = 4.2;
  for (DriftTimeOrigin o : {DriftTimeOrigin::kPowerOn, DriftTimeOrigin::kStageStart, DriftTimeOrigin::kLiftoff}) {
    s.error_model.drift_time_origin = o;
    GyroModel m(s, FlightProgram::paper2012());
    m.start_run(2, 0);
    const double t = 60.0 + 110.0 + 4.0;  // 4 s into stage 2
    const double tt = o == DriftTimeOrigin::kPowerOn ? t : o == DriftTimeOrigin::kLiftoff ? 114.0 : 4.0;
    GyroTruthSample g = m.sample(t);
    EXPECT_NEAR(g.measured_dps.x(), m.drift_deg_per_sqrt_s().x() / std::sqrt(tt), 1e-15);
  }
}

TEST(GyroModel, SameSeedSameBitsDifferentRunDifferentDraws) {
  SimParams s;
  GyroModel a(s, FlightProgram::paper2012()), b(s, FlightProgram::paper2012());
  a.start_run(5, 1);
  b.start_run(5, 1);
  for (int k = 1; k < 100; ++k) { EXPECT_EQ(a.sample(k * 0.04).measured_dps, b.sample(k * 0.04).measured_dps); }
  b.start_run(5, 2);
  EXPECT_NE(a.bias_dps(), b.bias_dps());
}

}  // namespace
}  // namespace bins::sim

namespace bins::sim {
namespace {
TEST(GyroModel, StageDispersionMovesTheTruthOffTheProgramOnly) {
  SimParams s;
  GyroModel a(s, FlightProgram::paper2012());
  s.error_model.stage_rate_dispersion_dps = 0.05;
  GyroModel b(s, FlightProgram::paper2012());
  a.start_run(3, 4);
  b.start_run(3, 4);
  EXPECT_EQ(a.bias_dps(), b.bias_dps()) << "own stream: the other draws are unchanged";
  const GyroTruthSample ga = a.sample(60.0 + 50.0), gb = b.sample(60.0 + 50.0);
  EXPECT_LT((gb.truth_dps - ga.truth_dps - b.stage_dispersion_dps(0)).norm(), 1e-15);
  EXPECT_GT(b.stage_dispersion_dps(0).norm(), 0.0);
  EXPECT_NE(b.stage_dispersion_dps(0), b.stage_dispersion_dps(1));
  EXPECT_NEAR(a.sample(60.0 + 200.0).truth_dps.z(), -0.11, 1e-5) << "no dispersion: the paper's truth";
  EXPECT_NEAR(b.sample(60.0 + 200.0).truth_dps.z(), -0.11 + b.stage_dispersion_dps(1).z(), 1e-5);
}
}  // namespace
}  // namespace bins::sim
