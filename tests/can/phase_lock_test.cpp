// Phase lock arithmetic in simulated time: acquisition, tracking under jitter,
// wrap-around, and no drift of the grid when the sensor keeps its phase.
#include <gtest/gtest.h>

#include <random>

#include "phase_lock.hpp"

using bins::app::PhaseLock;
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
    if (k > 50) { sum_e += static_cast<double>(l.last_error_ns()); ++n; }
    deadline += kP;
  }
  // Locked: the mean phase error stays well inside the jitter.
  EXPECT_LT(std::abs(sum_e / n), 300'000.0);
}
