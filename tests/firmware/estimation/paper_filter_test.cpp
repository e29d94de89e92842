// PaperFilter: black-box behaviour of the paper's 3-state filter.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "bins/estimation/paper_filter.hpp"
#include "support/sample_period.hpp"

namespace bins {
namespace {

using test_consts::kT;

FilterInput sample(double t, const Vec3& z, double pad_s = 0.0) {
  FilterInput in;
  in.t_s = t;
  in.flight_time_s = t - pad_s;
  in.in_flight = t >= pad_s;
  in.z_dps = z;
  return in;
}

TEST(PaperFilter, ConvergesOnConstantRateLikeARunningMean) {
  PaperFilter f;
  PaperFilterParams p;
  p.restart_at_stage = false;
  ASSERT_EQ(f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kOk);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.2);
  const Vec3 truth(0.05, -0.02, 0.01);
  const int k = 20000;
  for (int i = 1; i <= k; ++i)
    ASSERT_EQ(f.step(sample(i * kT, truth + Vec3(n(rng), n(rng), n(rng)), 1e9)), StepResult::kAccepted);
  // P -> re / (k + re/p0) for Q ~ 0
  const double expect_var = 0.04 / (k + 0.04 / 0.225e-3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f.rate_covariance_dps2()(i, i), expect_var, 0.02 * expect_var);
    EXPECT_LT(std::abs(f.rate_dps()[i] - truth[i]), 5.0 * std::sqrt(expect_var));
  }
  EXPECT_EQ(f.counters().accepted, static_cast<std::uint64_t>(k));
}

TEST(PaperFilter, RestartAtEachStageSetsProgramRateAndP0) {
  PaperFilter f;
  PaperFilterParams p;
  p.restart_at_stage = true;
  const FlightProgram prog = FlightProgram::paper2012();
  ASSERT_EQ(f.configure(p, prog, GyroCalibration{}), FilterConfigStatus::kOk);
  const double pad = 10.0;
  int reopen_samples = 0;
  for (int i = 1; i <= static_cast<int>((pad + 400.0) / kT); ++i) {
    const double t = i * kT;
    const Vec3 truth = t >= pad ? prog.nominal_rate_dps(t - pad) : Vec3::Zero();
    (void)f.step(sample(t, truth + Vec3(0.01, 0.0, 0.0), pad));
    if (f.reopened_last_step()) {
      ++reopen_samples;
      // one update after the restart: x = nominal + K (z - nominal), K = p0/(p0+re) per axis
      const double kgain = (p.initial_variance_dps2 + p.process_noise_dps2) /
                           (p.initial_variance_dps2 + p.process_noise_dps2 + p.measurement_noise_dps2);
      EXPECT_NEAR(f.rate_dps()[0], kgain * 0.01, 1e-12);
      EXPECT_NEAR(f.rate_dps()[2], truth[2], 1e-12);
    }
  }
  EXPECT_EQ(reopen_samples, 3);  // lift-off (stage 1), 110 s, 354 s
  EXPECT_EQ(f.counters().reopenings, 3u);
}

TEST(PaperFilter, WithoutRestartTheStageStepLags) {
  PaperFilter f;
  PaperFilterParams p;
  p.restart_at_stage = false;
  const FlightProgram prog = FlightProgram::paper2012();
  ASSERT_EQ(f.configure(p, prog, GyroCalibration{}), FilterConfigStatus::kOk);
  for (int i = 1; i <= static_cast<int>(115.0 / kT); ++i)
    (void)f.step(sample(i * kT, prog.nominal_rate_dps(i * kT), 0.0));
  EXPECT_EQ(f.counters().reopenings, 0u);
  EXPECT_GT(std::abs(f.rate_dps()[2] - (-0.11)), 0.3);  // still near the stage-1 average
}

TEST(PaperFilter, NonFiniteInputIsRejectedAndCounted) {
  PaperFilter f;
  const Vec3 x0 = f.rate_dps();
  const double p0 = f.rate_covariance_dps2()(0, 0);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e300}) {
    EXPECT_EQ(f.step(sample(1.0, Vec3(0.0, bad, 0.0), 1e9)), StepResult::kRejectedInvalid);
  }
  EXPECT_EQ(f.counters().rejected_invalid, 3u);
  EXPECT_EQ(f.rate_dps(), x0);
  EXPECT_NEAR(f.rate_covariance_dps2()(0, 0), p0 + 3 * 0.36e-13, 1e-18);  // predicted only
}

TEST(PaperFilter, BadParametersAreRefusedAndThePreviousConfigurationKept) {
  PaperFilter f;
  PaperFilterParams good;
  good.initial_variance_dps2 = 1e-3;
  ASSERT_EQ(f.configure(good, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kOk);
  PaperFilterParams p = good;
  p.measurement_noise_dps2 = -1.0;
  EXPECT_EQ(f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kBadNoise);
  p = good;
  p.process_noise_dps2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kBadNoise);
  p = good;
  p.initial_rate_dps = Vec3(0.0, 1e6, 0.0);
  EXPECT_EQ(f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kBadRate);
  GyroCalibration cal;
  cal.matrix(2, 2) = 0.0;  // singular
  EXPECT_EQ(f.configure(good, FlightProgram::paper2012(), cal), FilterConfigStatus::kBadCalibration);
  FlightProgram prog = FlightProgram::paper2012();
  prog.stages[2].start_s = 50.0;  // not increasing
  EXPECT_EQ(f.configure(good, prog, GyroCalibration{}), FilterConfigStatus::kBadProgram);
  EXPECT_DOUBLE_EQ(f.params().initial_variance_dps2, 1e-3);
  EXPECT_DOUBLE_EQ(f.rate_covariance_dps2()(1, 1), 1e-3);
}

TEST(PaperFilter, StartAtLiftoffIgnoresThePad) {
  PaperFilter f;
  PaperFilterParams p;
  p.start = PaperFilterStart::kLiftoff;
  p.restart_at_stage = false;
  ASSERT_EQ(f.configure(p, FlightProgram::paper2012(), GyroCalibration{}), FilterConfigStatus::kOk);
  for (int i = 1; i < 100; ++i) EXPECT_EQ(f.step(sample(i * kT, Vec3(1.0, 1.0, 1.0), 10.0)), StepResult::kPredictOnly);
  EXPECT_EQ(f.rate_dps(), Vec3::Zero());
  EXPECT_EQ(f.step(sample(10.0, Vec3(1.0, 1.0, 1.0), 10.0)), StepResult::kAccepted);
  EXPECT_GT(f.rate_dps()[0], 0.0);
}

TEST(PaperFilter, CalibratedMeasurementMatrixRemovesKnownScaleFactor) {
  PaperFilter f;
  PaperFilterParams p;
  p.measurement_matrix = MeasurementMatrix::kCalibrated;
  p.restart_at_stage = false;
  p.initial_variance_dps2 = 1.0;
  GyroCalibration cal;
  cal.matrix = Vec3(1.1, 0.9, 1.05).asDiagonal();
  ASSERT_EQ(f.configure(p, FlightProgram::paper2012(), cal), FilterConfigStatus::kOk);
  const Vec3 x(0.5, -0.5, 0.2);
  for (int i = 1; i <= 5000; ++i) (void)f.step(sample(i * kT, cal.matrix * x, 1e9));
  EXPECT_LT((f.rate_dps() - x).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PaperFilter, SameInputSameBits) {
  auto run = [] {
    PaperFilter f;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0.0, 0.2);
    for (int i = 1; i <= 3000; ++i) (void)f.step(sample(i * kT, Vec3(n(rng), n(rng), n(rng)), 20.0));
    return std::make_pair(f.rate_dps(), f.rate_covariance_dps2());
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
}

}  // namespace
}  // namespace bins
