// Phase lock arithmetic in simulated time: acquisition, tracking under jitter,
// wrap-around, and no drift of the grid when the sensor keeps its phase.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "bins/executive/phase_lock.hpp"

using bins::PhaseLock;
constexpr std::int64_t kP = 40'000'000, kM = 500'000;

TEST(PhaseLock, AcquiresInOneStep) {
  PhaseLock l(kP, kM, 0.3);
  // Sample arrived 13 ms before the deadline: move the grid 12.5 ms earlier.
  EXPECT_EQ(l.update(1'000'000'000, 1'000'000'000 - 13'000'000), -12'500'000);
  EXPECT_TRUE(l.locked());
}

TEST(PhaseLock, WrapsToTheNearestDirection) {
  PhaseLock l(kP, kM, 1.0);
  // Deadline 35 ms after the sample: the next sample comes 5 ms after the
  // deadline, so the grid moves 5.5 ms later rather than 34.5 ms earlier.
  EXPECT_EQ(l.update(1'035'000'000, 1'000'000'000), 5'500'000 - 0);
}

TEST(PhaseLock, TracksAJitteringSensorWithoutDrift) {
  PhaseLock l(kP, kM, 0.3);
  std::mt19937 rng(5);
  std::normal_distribution<double> jitter(0.0, 1'000'000.0);
  std::int64_t deadline = 7'000'000;  // arbitrary initial phase
  double sum_e = 0;
  int n = 0;
  for (int k = 1; k < 2000; ++k) {
    const std::int64_t sample = k * kP + static_cast<std::int64_t>(std::abs(jitter(rng)));
    while (deadline < sample - kP / 2) deadline += kP;
    deadline += l.update(deadline, sample);
    if (k > 50) {
      sum_e += static_cast<double>(l.last_error_ns());
      ++n;
    }
    deadline += kP;
  }
  // Locked: the mean phase error stays well inside the jitter.
  EXPECT_LT(std::abs(sum_e / n), 300'000.0);
}

// The loop as bins-fw runs it: wake at the deadline, wait up to `window` for a
// sample of this period, fold in everything that has arrived, lock on the
// newest. Returns the per-sample latency (fold-in time - arrival) of the last
// samples once settled.
static std::vector<std::int64_t> run_loop(std::int64_t sensor_phase_ns, std::int64_t window_ns, int ticks) {
  PhaseLock l(kP, -1'000'000, 0.3);
  std::int64_t deadline = 0;
  std::int64_t next_sample = sensor_phase_ns;
  std::vector<std::int64_t> pending, latency;
  for (int k = 0; k < ticks; ++k) {
    const std::int64_t until = deadline + window_ns;
    while (next_sample <= deadline) {
      pending.push_back(next_sample);
      next_sample += kP;
    }
    std::int64_t now = deadline;
    const bool fresh = !pending.empty() && pending.back() >= deadline - kP / 2;
    if (!fresh && next_sample <= until) {
      now = next_sample;
      pending.push_back(next_sample);
      next_sample += kP;
    } else if (!fresh) now = until;
    if (!pending.empty()) {
      for (std::int64_t t : pending)
        if (k > ticks - 50) latency.push_back(now - t);
      deadline += l.update(deadline, pending.back());
      pending.clear();
    }
    deadline += kP;
  }
  return latency;
}

TEST(PhaseLock, AcquiresASensorThatArrivesJustAfterTheCaptureWindow) {
  // Regression (vcan e2e): the first samples arrived 18.5 ms after the
  // deadline with a 15 ms window, were folded in one tick late, and a lock
  // that only took samples of the current half-period never moved: every
  // estimate for the whole run was one sample (~39.5 ms) late.
  for (std::int64_t phase : {16'000'000LL, 18'500'000LL, 25'000'000LL, 39'000'000LL}) {
    const auto lat = run_loop(phase, 15'000'000, 400);
    ASSERT_FALSE(lat.empty());
    for (std::int64_t x : lat) EXPECT_LT(x, 2'000'000) << "sensor phase " << phase;
  }
}

TEST(PhaseLock, IgnoresSamplesOlderThanOnePeriod) {
  PhaseLock l(kP, kM, 0.3);
  EXPECT_EQ(l.update(1'000'000'000, 1'000'000'000 - kP), 0);
  EXPECT_FALSE(l.locked());
  EXPECT_NE(l.update(1'000'000'000, 1'000'000'000 - kP + 1'000'000), 0);
  EXPECT_TRUE(l.locked());
}
