// bins-bench judge on synthetic records: a clean run passes every check, and
// each requirement's violation fails exactly the check that owns it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bench_judge.hpp"
#include "bins/core/mode.hpp"

namespace bins::bench {
namespace {

constexpr double kP = 0.04;

FlightProgram short_program() {
  FlightProgram p;
  p.stages[0] = {0.0, Vec3(0.0, 0.0, -0.59)};
  p.stages[1] = {15.0, Vec3(0.0, 0.0, -0.11)};
  p.stages[2] = {30.0, Vec3(0.0, 0.0, 0.1)};
  p.num_stages = 3;
  p.end_s = 45.0;
  return p;
}

struct Fixture {
  Scenario sc;
  FlightProgram prog = short_program();
  ExecutiveParams ex;
  Record rec;
  PlatformFloor floor;

  Fixture() {
    sc.pad_s = 10.0;
    sc.flight_s = 45.0;
    sc.flags = FlagSenseMethod::kDebugfs;
    sc.flag_lines = {{0, 0}, {32, 4}, {33, 5}, {34, 6}};
    build();
  }
  // Clean firmware: publishes 5 ms after each sample, exact truth, honest sigma.
  void build() {
    rec = Record{};
    rec.liftoff_request_t_s = sc.pad_s;
    const int n = static_cast<int>((sc.pad_s + sc.flight_s) / kP);
    for (int k = 0; k < n; ++k) {
      SentSample s;
      s.t_s = k * kP;
      s.flight_time_s = s.t_s - sc.pad_s;
      const Vec3 r = s.flight_time_s >= 0 ? prog.nominal_rate_dps(s.flight_time_s) : Vec3::Zero();
      for (int a = 0; a < 3; ++a) s.truth_dps[static_cast<std::size_t>(a)] = r[a];
      s.seq = static_cast<std::uint8_t>(k);
      rec.sent.push_back(s);
      FwTick t;
      t.t_s = s.t_s + 0.005;
      t.counter = static_cast<std::uint8_t>(k % 16);
      t.has_rate = t.has_sigma = t.has_status = t.has_counters = true;
      t.rate_dps = s.truth_dps;
      t.rate_dps[2] += 0.01;
      t.sigma_dps = {0.02, 0.02, 0.02};
      t.valid = true;
      const bool flying = t.t_s >= sc.pad_s + 0.1;
      t.mode = static_cast<std::uint8_t>(k == 0 ? Mode::kInit : flying ? Mode::kNavigate : Mode::kAlign);
      t.visibility = (k / 100) % 2;  // flag 0 toggles every 4 s
      rec.ticks.push_back(t);
      FlagSample f;
      f.t_s = t.t_s + 0.01;
      f.ok = true;
      f.consumer = "bins-fw";
      f.known = (1ull << 0) | (1ull << 32) | (1ull << 33) | (1ull << 34);
      f.word = (t.visibility & 1u) | (static_cast<std::uint64_t>(k & 1) << 32) |
               (static_cast<std::uint64_t>(flying) << 33) | (1ull << 34);
      rec.flags.push_back(f);
    }
    rec.bus.fw_frames = rec.ticks.size() * 4;
    rec.end_t_s = sc.pad_s + sc.flight_s;
  }
  const FlagSchedule* schedule = nullptr;
  Verdict run() const { return judge({sc, rec, prog, ex, floor, schedule}); }
};

const Check* find(const Verdict& v, const std::string& name) {
  for (const auto& c : v.checks)
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<std::string> failed(const Verdict& v) {
  std::vector<std::string> out;
  for (const auto& c : v.checks)
    if (!c.pass) out.push_back(c.name);
  return out;
}

TEST(BenchJudge, CleanRunPassesEveryCheck) {
  Fixture f;
  const Verdict v = f.run();
  EXPECT_EQ(v.failed(), 0) << ::testing::PrintToString(failed(v));
  EXPECT_GE(v.checks.size(), 25U);
  ASSERT_NE(find(v, "accuracy.stage2.z.settled_max"), nullptr);
  EXPECT_NEAR(find(v, "accuracy.stage2.z.settled_max")->figure, 0.01, 1e-9);
  EXPECT_NEAR(find(v, "latency.p99_ms")->figure, 5.0, 1e-6);
  EXPECT_NEAR(find(v, "liftoff.latency_ms")->figure, 125.0, 1e-6);  // first tick >= request + 0.1 s
}

TEST(BenchJudge, AbortedRunFailsRunCompleted) {
  Fixture f;
  f.rec = Record{};
  f.rec.abort_reason = "no firmware answering";
  const Verdict v = f.run();
  EXPECT_FALSE(find(v, "run.completed")->pass);
  EXPECT_FALSE(find(v, "link.firmware_frames")->pass);
  EXPECT_EQ(find(v, "run.completed")->what, "no firmware answering");
}

TEST(BenchJudge, ErrorFramesFail) {
  Fixture f;
  f.rec.bus.error_frames = 3;
  EXPECT_EQ(failed(f.run()), std::vector<std::string>{"link.error_frames"});
}

TEST(BenchJudge, MissedTicksBeyondThePlatformFloorFail) {
  Fixture f;
  for (int k : {300, 600, 900}) f.rec.ticks.erase(f.rec.ticks.begin() + k);  // three lost ticks
  const Verdict v = f.run();
  EXPECT_FALSE(find(v, "cadence.missed_ticks")->pass);
  EXPECT_EQ(find(v, "cadence.missed_ticks")->figure, 3);
  // The same run on a platform whose own sleep test misses 1 in 250 wake-ups.
  f.floor = {true, 250, 800, 2500, 45000, 1};
  const Verdict w = f.run();
  EXPECT_TRUE(find(w, "cadence.missed_ticks")->pass);
  EXPECT_EQ(find(w, "cadence.missed_ticks")->limit, std::ceil(1.0 / 250 * static_cast<double>(f.rec.ticks.size())));
}

// One stall of the machine as the HIL bench saw it: a tick arrives 63 ms after
// the one before and the next 17 ms after it, the counter stepping by one.
// Nothing was lost: that is jitter for the period percentiles, not a miss.
TEST(BenchJudge, ADelayedTickFollowedByAnEarlyOneIsNotAMissedTick) {
  Fixture f;
  f.rec.ticks[500].t_s += 0.023;
  const Verdict v = f.run();
  EXPECT_EQ(v.failed(), 0) << ::testing::PrintToString(failed(v));
  EXPECT_EQ(find(v, "cadence.missed_ticks")->figure, 0);
  EXPECT_EQ(find(v, "cadence.counter_jumps")->figure, 0);
}

// A stall the firmware slips over: three periods pass, one tick arrives, the
// counter steps by one (it counts ticks run). Two deadlines had no tick.
TEST(BenchJudge, ASlipIsTwoMissedTicksButNoCounterJump) {
  Fixture f;
  f.rec.ticks.erase(f.rec.ticks.begin() + 500, f.rec.ticks.begin() + 502);
  for (std::size_t i = 500; i < f.rec.ticks.size(); ++i)
    f.rec.ticks[i].counter = static_cast<std::uint8_t>((f.rec.ticks[i].counter + 14) % 16);
  const Verdict v = f.run();
  EXPECT_EQ(find(v, "cadence.missed_ticks")->figure, 2);
  EXPECT_FALSE(find(v, "cadence.missed_ticks")->pass);
  EXPECT_EQ(find(v, "cadence.counter_jumps")->figure, 0);
}

// Frames lost on the way: 20 ticks in a row (more than the counter's wrap).
TEST(BenchJudge, TicksLostOnTheBusAreCounterJumpsAcrossTheWrap) {
  Fixture f;
  f.rec.ticks.erase(f.rec.ticks.begin() + 500, f.rec.ticks.begin() + 520);
  const Verdict v = f.run();
  EXPECT_EQ(find(v, "cadence.counter_jumps")->figure, 20);
  EXPECT_EQ(find(v, "cadence.missed_ticks")->figure, 20);
}

TEST(BenchJudge, SlowMedianPeriodFails) {
  Fixture f;
  for (std::size_t i = 0; i < f.rec.ticks.size(); ++i) f.rec.ticks[i].t_s = 0.005 + static_cast<double>(i) * 0.0415;
  EXPECT_FALSE(find(f.run(), "cadence.period_median_ms_error")->pass);
}

TEST(BenchJudge, CounterJumpFails) {
  Fixture f;
  f.rec.ticks[500].counter = static_cast<std::uint8_t>((f.rec.ticks[500].counter + 3) % 16);
  EXPECT_FALSE(find(f.run(), "cadence.counter_jumps")->pass);
}

TEST(BenchJudge, IncompleteTickFails) {
  Fixture f;
  f.rec.ticks[400].has_sigma = false;
  EXPECT_FALSE(find(f.run(), "cadence.incomplete_ticks")->pass);
}

TEST(BenchJudge, LatencyOverLimitFails) {
  Fixture f;
  for (auto& t : f.rec.ticks) t.t_s += 0.020;  // 25 ms after each sample
  const Verdict v = f.run();
  EXPECT_FALSE(find(v, "latency.p99_ms")->pass);
  EXPECT_NEAR(find(v, "latency.p99_ms")->figure, 25.0, 1e-6);
}

TEST(BenchJudge, ErrorOutsideTheBandFailsThatStageAndAxis) {
  Fixture f;
  for (std::size_t i = 0; i < f.rec.ticks.size(); ++i) {
    const double ft = f.rec.sent[i].flight_time_s;
    if (ft > 20 && ft < 21) f.rec.ticks[i].rate_dps[0] += 0.1;  // stage 1, settled, x
  }
  const auto fl = failed(f.run());
  EXPECT_NE(std::find(fl.begin(), fl.end(), "accuracy.stage1.x.settled_max"), fl.end());
  EXPECT_EQ(std::find(fl.begin(), fl.end(), "accuracy.stage0.x.settled_max"), fl.end());
  EXPECT_EQ(std::find(fl.begin(), fl.end(), "accuracy.stage1.z.settled_max"), fl.end());
}

TEST(BenchJudge, ErrorRightAfterAStageStartIsNotJudged) {
  Fixture f;
  for (std::size_t i = 0; i < f.rec.ticks.size(); ++i) {
    const double ft = f.rec.sent[i].flight_time_s;
    if (ft >= 15 && ft < 16) f.rec.ticks[i].rate_dps[2] += 0.3;  // within settle_s = 2 s
  }
  EXPECT_TRUE(find(f.run(), "accuracy.stage1.z.settled_max")->pass);
}

TEST(BenchJudge, OverconfidentSigmaFails) {
  Fixture f;
  for (auto& t : f.rec.ticks) t.sigma_dps = {0.001, 0.001, 0.001};
  EXPECT_FALSE(find(f.run(), "accuracy.sigma_coverage")->pass);
}

TEST(BenchJudge, NavigateOnThePadFails) {
  Fixture f;
  f.rec.ticks[100].mode = static_cast<std::uint8_t>(Mode::kNavigate);
  EXPECT_FALSE(find(f.run(), "modes.no_navigate_on_pad")->pass);
}

TEST(BenchJudge, LateLiftoffFails) {
  Fixture f;
  for (auto& t : f.rec.ticks)
    if (t.t_s < f.sc.pad_s + 1.5 && t.t_s > f.sc.pad_s) t.mode = static_cast<std::uint8_t>(Mode::kAlign);
  const Verdict v = f.run();
  EXPECT_FALSE(find(v, "liftoff.latency_ms")->pass);
  EXPECT_GT(find(v, "liftoff.latency_ms")->figure, 1000.0);
}

TEST(BenchJudge, DroppingOutOfNavigateOutsideAFaultFails) {
  Fixture f;
  f.rec.ticks[900].mode = static_cast<std::uint8_t>(Mode::kDegraded);
  EXPECT_FALSE(find(f.run(), "modes.navigate_held")->pass);
}

// A 10-sample silence at flight time 20 s; the firmware reacts as specified or not.
void silence(Fixture& f, bool reacts) {
  f.sc.faults = {{FaultKind::kSilence, 20.0, 10, 0}};
  const double t0 = f.sc.pad_s + 20.0;
  for (auto& s : f.rec.sent)
    if (s.t_s >= t0 && s.t_s < t0 + 0.4 - 1e-9) s.sent = false;
  for (auto& t : f.rec.ticks) {
    if (t.t_s >= t0 && t.t_s < t0 + 0.6) t.valid = false;
    if (reacts && t.t_s >= t0 + 0.2 && t.t_s < t0 + 0.5) {
      t.mode = static_cast<std::uint8_t>(Mode::kDegraded);
      t.health = static_cast<std::uint16_t>(health_mask(kHealthSensorSilent));
    }
  }
  for (auto& fl : f.rec.flags)
    if (reacts && fl.t_s >= t0 + 0.2 && fl.t_s < t0 + 0.5) fl.word &= ~((1ull << 33) | (1ull << 34));
}

TEST(BenchJudge, SilenceWithTheSpecifiedReactionPasses) {
  Fixture f;
  silence(f, true);
  const Verdict v = f.run();
  EXPECT_EQ(v.failed(), 0) << ::testing::PrintToString(failed(v));
  EXPECT_NEAR(find(v, "fault0.silence.degraded_after_ms")->figure, 205.0, 1.0);
}

TEST(BenchJudge, SilenceWithoutDegradingFails) {
  Fixture f;
  silence(f, false);
  const auto fl = failed(f.run());
  EXPECT_NE(std::find(fl.begin(), fl.end(), "fault0.silence.degraded_after_ms"), fl.end());
  EXPECT_NE(std::find(fl.begin(), fl.end(), "fault0.silence.sensor_silent_bit_ms"), fl.end());
}

TEST(BenchJudge, ShortSilenceMustNotDegrade) {
  Fixture f;
  silence(f, true);
  f.sc.faults[0].count = 2;  // below silence_limit_samples = 5
  EXPECT_FALSE(find(f.run(), "fault0.silence.no_degrade")->pass);
}

TEST(BenchJudge, OutlierNeedsTheHealthBitTheRejectionCountAndAnUnmovedEstimate) {
  Fixture f;
  f.sc.faults = {{FaultKind::kOutlier, 25.0, 1, 50}};
  const double t0 = f.sc.pad_s + 25.0;
  for (auto& t : f.rec.ticks) {
    if (t.t_s > t0 && t.t_s < t0 + 0.05) t.health = static_cast<std::uint16_t>(health_mask(kHealthOutlierRejected));
    if (t.t_s > t0) t.rejected = 1;
  }
  EXPECT_EQ(f.run().failed(), 0) << ::testing::PrintToString(failed(f.run()));
  Fixture g = f;
  for (auto& t : g.rec.ticks) t.rejected = 0;
  EXPECT_FALSE(find(g.run(), "fault0.outlier.rejected_count")->pass);
  Fixture h = f;
  for (auto& t : h.rec.ticks) t.health = 0;
  EXPECT_FALSE(find(h.run(), "fault0.outlier.health_bit_ms")->pass);
  Fixture e = f;
  for (auto& t : e.rec.ticks)
    if (t.t_s > t0 && t.t_s < t0 + 1) t.rate_dps[2] += 2.0;  // the spike leaked into the estimate
  EXPECT_FALSE(find(e.run(), "fault0.outlier.estimate_unaffected")->pass);
}

TEST(BenchJudge, GpioFlagDisagreeingWithCanFails) {
  Fixture f;
  for (int i = 150; i < 160; ++i) f.rec.flags[static_cast<std::size_t>(i)].word ^= 1u;
  const Verdict v = f.run();
  EXPECT_FALSE(find(v, "gpio.visibility_vs_can")->pass);
  EXPECT_EQ(find(v, "gpio.visibility_vs_can")->figure, 10);
}

TEST(BenchJudge, GpioReadAtAFlagTransitionIsNotAMismatch) {
  Fixture f;
  // Tick 100 switches flag 0 on; a read just after it still sees the old level.
  f.rec.flags[100].word &= ~1ull;
  EXPECT_TRUE(find(f.run(), "gpio.visibility_vs_can")->pass);
}

TEST(BenchJudge, GpioNavigateLineWrongFails) {
  Fixture f;
  for (int i = 800; i < 810; ++i) f.rec.flags[static_cast<std::size_t>(i)].word &= ~(1ull << 33);
  EXPECT_FALSE(find(f.run(), "gpio.navigate_vs_mode")->pass);
}

TEST(BenchJudge, GpioHeldBySomeoneElseFails) {
  Fixture f;
  for (auto& s : f.rec.flags) s.consumer = "gpioset";
  const Verdict v = f.run();
  EXPECT_FALSE(find(v, "gpio.consumer_mismatch")->pass);
  EXPECT_NE(find(v, "gpio.consumer_mismatch")->what.find("gpioset"), std::string::npos);
}

TEST(BenchJudge, StuckHeartbeatFails) {
  Fixture f;
  for (auto& s : f.rec.flags) s.word &= ~(1ull << 32);
  EXPECT_FALSE(find(f.run(), "gpio.heartbeat_toggle_fraction")->pass);
}

TEST(BenchJudge, UnheldLinesAreReadErrors) {
  Fixture f;
  f.rec.flags[10].ok = false;
  EXPECT_FALSE(find(f.run(), "gpio.read_errors")->pass);
}

}  // namespace
}  // namespace bins::bench

namespace bins::bench {
namespace {
TEST(BenchJudge, SigmaBelowTheWireResolutionIsNotOverconfidence) {
  Fixture f;
  // The filter is certain (sigma 1e-6, published as 0) and right to 1e-5.
  for (auto& t : f.rec.ticks) {
    t.sigma_dps = {0.0, 0.0, 0.0};
    t.rate_dps[2] -= 0.01 - 1e-5;
  }
  EXPECT_TRUE(find(f.run(), "accuracy.sigma_coverage")->pass);
  // ... but an error of 1 mdeg/s with sigma 0 is.
  for (auto& t : f.rec.ticks) t.rate_dps[2] += 0.001;
  EXPECT_FALSE(find(f.run(), "accuracy.sigma_coverage")->pass);
}
// --- visibility flags vs the bench-side schedule -----------------------------------
// The fixture's flag 0 is on for ticks [100, 200), [300, 400), ...: a schedule
// with those intervals (UTC = t + 1e9 s) is what a correct firmware shows.
constexpr double kUtc0 = 1.0e9;
FlagSchedule fixture_schedule(double shift_s = 0.0) {
  FlagSchedule s;
  s.mask = 1u;
  s.start_utc_s = kUtc0 - 60;
  s.stop_utc_s = kUtc0 + 120;
  for (int k = 100; k < 1400; k += 200) s.on.push_back({0, kUtc0 + k * kP + shift_s, kUtc0 + (k + 100) * kP + shift_s});
  return s;
}

TEST(BenchJudge, FlagsFollowingTheScheduleAreJudgedAndPass) {
  Fixture f;
  f.rec.utc_at_t0_s = kUtc0;
  const FlagSchedule s = fixture_schedule();
  f.schedule = &s;
  const Verdict v = f.run();
  EXPECT_EQ(v.failed(), 0) << ::testing::PrintToString(failed(v));
  ASSERT_NE(find(v, "visibility.schedule_edges"), nullptr);
  EXPECT_EQ(find(v, "visibility.schedule_edges")->figure, 13);              // edges at 4, 8, ..., 52 s
  EXPECT_NEAR(find(v, "visibility.edge_delay_max_ms")->figure, 5.0, 1e-3);  // UTC ~1e9 s: 0.1 us resolution
  EXPECT_EQ(find(v, "gpio.flags_vs_schedule")->figure, 0);
}

TEST(BenchJudge, FlagsStuckOffFailAgainstTheSchedule) {
  Fixture f;
  f.rec.utc_at_t0_s = kUtc0;
  for (auto& t : f.rec.ticks) t.visibility = 0;
  for (auto& r : f.rec.flags) r.word &= ~1ull;
  const FlagSchedule s = fixture_schedule();
  f.schedule = &s;
  const Verdict v = f.run();
  EXPECT_FALSE(find(v, "visibility.can_vs_schedule")->pass);
  EXPECT_FALSE(find(v, "visibility.edge_delay_max_ms")->pass);  // rising edges never shown
  EXPECT_FALSE(find(v, "gpio.flags_vs_schedule")->pass);
}

TEST(BenchJudge, FlagEdgesShownLateFail) {
  Fixture f;
  f.rec.utc_at_t0_s = kUtc0;
  const FlagSchedule s = fixture_schedule(-0.2);  // the firmware switches 200 ms after the schedule
  f.schedule = &s;
  const Verdict v = f.run();
  EXPECT_FALSE(find(v, "visibility.edge_delay_max_ms")->pass);
  EXPECT_NEAR(find(v, "visibility.edge_delay_max_ms")->figure, 205.0, 1e-3);
  EXPECT_FALSE(find(v, "visibility.can_vs_schedule")->pass);  // ticks 100-200 ms after each edge
}

TEST(BenchJudge, FlagLineDisagreeingWithTheScheduleFails) {
  Fixture f;
  f.rec.utc_at_t0_s = kUtc0;
  for (int i = 150; i < 160; ++i) f.rec.flags[static_cast<std::size_t>(i)].word ^= 1u;
  const FlagSchedule s = fixture_schedule();
  f.schedule = &s;
  const Verdict v = f.run();
  EXPECT_TRUE(find(v, "visibility.can_vs_schedule")->pass);
  EXPECT_FALSE(find(v, "gpio.flags_vs_schedule")->pass);
  EXPECT_EQ(find(v, "gpio.flags_vs_schedule")->figure, 10);
}

TEST(BenchJudge, RunWithoutTheRequiredScheduledEdgesFails) {
  Fixture f;
  f.rec.utc_at_t0_s = kUtc0;
  f.sc.limits.min_schedule_edges = 14;
  const FlagSchedule s = fixture_schedule();
  f.schedule = &s;
  EXPECT_EQ(failed(f.run()), std::vector<std::string>{"visibility.schedule_edges"});
}

TEST(BenchJudge, VisibilityEnabledWithoutAnyLoadedMappedSatelliteFails) {
  Fixture f;
  f.rec.utc_at_t0_s = kUtc0;
  FlagSchedule s;  // mask 0
  f.schedule = &s;
  EXPECT_EQ(failed(f.run()), std::vector<std::string>{"visibility.mapped_bits"});
}

}  // namespace
}  // namespace bins::bench
