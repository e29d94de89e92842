// The receive time base anchor (hal/linux/rx_time_anchor.hpp): measurement
// noise never moves it, a step of the realtime clock does, once.
#include <gtest/gtest.h>

#include "rx_time_anchor.hpp"

using bins::hal_linux::RxTimeAnchor;

TEST(RxTimeAnchor, FirstMeasurementSetsAWholeMicrosecondOffset) {
  RxTimeAnchor a;
  EXPECT_FALSE(a.anchored());
  // mono 1.000000000 .. 1.000000400 s, utc 1700000000.123456789 s: midpoint 1.0000002
  EXPECT_TRUE(a.update(1'000'000'000, 1'700'000'000'123'456'789, 1'000'000'400));
  EXPECT_TRUE(a.anchored());
  EXPECT_EQ(a.offset_ns(), 1'699'999'999'123'457'000);  // 1'699'999'999'123'456'589 rounded to µs
  EXPECT_EQ(a.generation(), 0u);
}

TEST(RxTimeAnchor, NoiseAndPreemptedMeasurementsDoNotMoveIt) {
  RxTimeAnchor a;
  ASSERT_TRUE(a.update(0, 5'000'000'000, 0));
  const std::int64_t off = a.offset_ns();
  for (std::int64_t jitter : {-900'000, -1'000, 0, 3'000, 999'000}) {  // up to 0.999 ms: not a step
    EXPECT_FALSE(a.update(1'000'000, 1'000'000 + off + jitter, 1'000'500));
  }
  // A measurement bracketed wider than kBracketNs (preempted between the reads) is discarded,
  // even when it looks like a step.
  EXPECT_FALSE(a.update(2'000'000, 2'000'000 + off + 50'000'000, 2'000'000 + RxTimeAnchor::kBracketNs + 1));
  EXPECT_EQ(a.offset_ns(), off);
  EXPECT_EQ(a.generation(), 0u);
}

TEST(RxTimeAnchor, AStepOfTheRealtimeClockReAnchorsItOnce) {
  RxTimeAnchor a;
  ASSERT_TRUE(a.update(0, 5'000'000'000, 0));
  const std::int64_t off = a.offset_ns();
  EXPECT_TRUE(a.update(10, 10 + off + 250'000'000, 20));  // realtime stepped +0.25 s
  EXPECT_EQ(a.generation(), 1u);
  EXPECT_EQ(a.offset_ns(), off + 250'000'000);
  EXPECT_FALSE(a.update(30, 30 + off + 250'000'400, 40));  // the same base: no further step
  EXPECT_TRUE(a.update(50, 50 + off - 2'000'000, 60));     // stepped back
  EXPECT_EQ(a.generation(), 2u);
}
