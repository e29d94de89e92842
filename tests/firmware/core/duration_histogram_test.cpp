// DurationHistogram: quantiles against a sorted reference, overflow, negatives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bins/core/duration_histogram.hpp"

using bins::DurationHistogram;

TEST(DurationHistogram, EmptyIsZero) {
  DurationHistogram<10> h(1000);
  EXPECT_EQ(h.count(), 0U);
  EXPECT_EQ(h.quantile_ns(0.99), 0);
  EXPECT_EQ(h.max_ns(), 0);
}

TEST(DurationHistogram, QuantilesBracketTheExactOrderStatistic) {
  DurationHistogram<4000> h(10'000);  // 10 us bins, 40 ms range
  std::mt19937 rng(3);
  std::exponential_distribution<double> d(1.0 / 300'000.0);  // mean 0.3 ms
  std::vector<std::int64_t> v;
  for (int i = 0; i < 1500; ++i) {
    const auto x = static_cast<std::int64_t>(d(rng));
    v.push_back(x);
    h.add(x);
  }
  std::sort(v.begin(), v.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const std::int64_t exact = v[static_cast<std::size_t>(std::ceil(q * 1500.0)) - 1];
    EXPECT_GE(h.quantile_ns(q), exact) << q;
    EXPECT_LT(h.quantile_ns(q), exact + 10'000) << q;
  }
  EXPECT_EQ(h.quantile_ns(1.0), v.back());
  EXPECT_EQ(h.max_ns(), v.back());
}

TEST(DurationHistogram, OverflowGivesTheMaxAndIsCounted) {
  DurationHistogram<10> h(1000);  // 10 us range
  for (int i = 0; i < 98; ++i) h.add(500);
  h.add(50'000);
  h.add(70'000);
  EXPECT_EQ(h.overflow(), 2U);
  EXPECT_EQ(h.quantile_ns(0.5), 1000);     // upper edge of the bin of 500
  EXPECT_EQ(h.quantile_ns(0.99), 70'000);  // the 99th sample is in the overflow
  EXPECT_EQ(h.max_ns(), 70'000);
}

TEST(DurationHistogram, NegativeDurationsCountAsZero) {
  DurationHistogram<10> h(1000);
  h.add(-5);
  h.add(-7);
  EXPECT_EQ(h.negatives(), 2U);
  EXPECT_EQ(h.count(), 2U);
  EXPECT_EQ(h.quantile_ns(1.0), 0);
}
