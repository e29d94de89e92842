// Black-box tests of the executive on simulated time, one case per path.
#include "bins/executive/executive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bins/sim/sim_clock.hpp"
#include "support/fakes.hpp"

namespace bins {
namespace {

constexpr std::int64_t kT = 40'000'000;  // 40 ms

class CountingWarnings final : public WarningSink {
 public:
  void warn(const char* m) override {
    ++n;
    last = m;
  }
  int n = 0;
  std::string last;
};

class FixedFlags final : public FlagSource {
 public:
  std::uint32_t flags(hal::UtcNs, bool& valid) override {
    valid = ok;
    return value;
  }
  void service(hal::UtcNs, std::int64_t budget) override {
    ++services;
    last_budget = budget;
  }
  std::uint32_t value = 0xA5A5A5A5u;
  bool ok = true;
  int services = 0;
  std::int64_t last_budget = 0;
};

struct Rig {
  ExecutiveParams p{};
  sim::SimClock clock{0, 1'700'000'000'000'000'000};
  test::ScriptedGyro gyro{clock};
  test::RecordingOutput out;
  test::MeanFilter filter;
  test::ScriptedCommands cmds;
  test::ScriptedDiscretes disc;
  CountingWarnings warns;
  FixedFlags flags;
  ExecutiveWiring wiring() {
    ExecutiveWiring w;
    w.clock = &clock;
    w.gyro = &gyro;
    w.output = &out;
    w.filter = &filter;
    w.commands = &cmds;
    w.discretes = &disc;
    w.warnings = &warns;
    w.flags = &flags;
    return w;
  }
  // One sample per tick at k*T (k = 1..n), constant rate.
  void samples(int from, int to, double z = -0.59) {
    for (int k = from; k <= to; ++k) gyro.push(k * kT, static_cast<std::uint32_t>(k), 0.0, 0.0, z);
  }
};

TEST(Executive, RefusesToStartUnwiredOrWithBadParams) {
  Rig r;
  ExecutiveWiring w = r.wiring();
  w.gyro = nullptr;
  Executive a(r.p, w);
  EXPECT_EQ(a.start(), ExecStatus::kNotWired);
  EXPECT_EQ(a.tick(), ExecStatus::kNotStarted);
  ExecutiveParams bad = r.p;
  bad.max_samples_per_tick = 0;
  Executive b(bad, r.wiring());
  EXPECT_EQ(b.start(), ExecStatus::kBadParams);
}

TEST(Executive, PublishesOncePerTickOnAbsoluteDeadlines) {
  Rig r;
  r.samples(1, 100);
  Executive ex(r.p, r.wiring());
  ASSERT_EQ(ex.start_at(0), ExecStatus::kOk);
  for (int k = 0; k < 100; ++k) ex.tick();
  ASSERT_EQ(r.out.msgs.size(), 100u);
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(r.out.msgs[static_cast<std::size_t>(k)].t_ns, (k + 1) * kT);
    EXPECT_TRUE(r.out.msgs[static_cast<std::size_t>(k)].has_sample);
  }
  EXPECT_EQ(r.clock.now(), 100 * kT);
  EXPECT_EQ(ex.counters().slips, 0u);
  EXPECT_EQ(ex.counters().samples_accepted, 100u);
  EXPECT_EQ(ex.mode(), Mode::kAlign);
  EXPECT_EQ(r.out.msgs.back().visibility, 0xA5A5A5A5u);
  EXPECT_EQ(r.flags.services, 100);
  EXPECT_GT(r.flags.last_budget, 0);
}

TEST(Executive, InitUntilFirstGoodSample) {
  Rig r;
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 3; ++k) ex.tick();
  EXPECT_EQ(ex.mode(), Mode::kInit);
  EXPECT_EQ(r.out.msgs.size(), 3u);
  EXPECT_FALSE(r.out.msgs.back().has_sample);
  EXPECT_EQ(r.filter.predicts, 0) << "no coasting before the first sample";
}

TEST(Executive, TimeTriggeredLiftoffStartsFlightTimeAtTheTrigger) {
  Rig r;
  r.p.liftoff_time_s = 2.0;
  r.samples(1, 100);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 49; ++k) ex.tick();
  EXPECT_EQ(ex.mode(), Mode::kAlign);
  EXPECT_FALSE(ex.in_flight());
  ex.tick();  // t = 2.00 s: the sample at the trigger is the first flight sample
  EXPECT_EQ(ex.mode(), Mode::kNavigate);
  EXPECT_DOUBLE_EQ(r.filter.liftoff_t_s, 2.0);
  EXPECT_DOUBLE_EQ(r.out.msgs.back().flight_time_s, 0.0);
  EXPECT_TRUE(std::isnan(r.out.msgs[10].flight_time_s));
  ex.tick();
  EXPECT_NEAR(r.out.msgs.back().flight_time_s, 0.04, 1e-12);
  EXPECT_NEAR(r.filter.last_in.flight_time_s, 0.04, 1e-12);
  EXPECT_TRUE(r.filter.last_in.in_flight);
}

TEST(Executive, FilterTimeCountsFromTheSensorsPowerOnNotFromStart) {
  // bins-fw is up before the sensor: the filter's time (the drift term's
  // 1/sqrt(t)) must be the sensor's, one period before its first sample.
  Rig r;
  r.p.liftoff_time_s = 1.6;  // executive time
  r.samples(30, 45);         // the sensor's first sample at 1.20 s
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 1; k < 30; ++k) ex.tick();
  EXPECT_EQ(ex.mode(), Mode::kInit);
  ex.tick();
  EXPECT_NEAR(r.filter.last_in.t_s, 0.04, 1e-12) << "first sample: one period after the sensor's power-on";
  ex.tick();
  EXPECT_NEAR(r.filter.last_in.t_s, 0.08, 1e-12);
  for (int k = 32; k <= 40; ++k) ex.tick();
  EXPECT_TRUE(ex.in_flight());
  EXPECT_NEAR(r.filter.liftoff_t_s, 1.6 - 29 * 0.04, 1e-12) << "lift-off in the same time base";
  EXPECT_NEAR(r.out.msgs.back().flight_time_s, 0.0, 1e-12) << "flight time is not shifted";
  for (int k = 41; k <= 46; ++k) ex.tick();
  EXPECT_EQ(r.filter.predicts, 1);
  EXPECT_NEAR(r.filter.last_in.t_s, 46 * 0.04 - 29 * 0.04, 1e-12) << "coasting in the same time base";
}

TEST(Executive, LiftoffDiscreteEdgeTimeIsUsed) {
  Rig r;
  r.samples(1, 100);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 20; ++k) ex.tick();
  r.disc.raise_liftoff(19 * kT + kT / 2);  // between samples 19 and 20... already past 20
  ex.tick();                               // tick 21 sees it; sample 21 is the first in flight
  EXPECT_TRUE(ex.in_flight());
  EXPECT_DOUBLE_EQ(r.filter.liftoff_t_s, (19 * kT + kT / 2) / 1e9);
  EXPECT_NEAR(r.out.msgs.back().flight_time_s, (21 * kT - (19 * kT + kT / 2)) / 1e9, 1e-12);
  EXPECT_EQ(ex.mode(), Mode::kNavigate);
}

TEST(Executive, LiftoffDiscreteIgnoredWhenDisabled) {
  Rig r;
  r.p.liftoff_from_discrete = false;
  r.samples(1, 30);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 5; ++k) ex.tick();
  r.disc.raise_liftoff(5 * kT);
  for (int k = 0; k < 5; ++k) ex.tick();
  EXPECT_FALSE(ex.in_flight());
}

TEST(Executive, LiftoffCommandAndItsDisable) {
  for (bool enabled : {true, false}) {
    Rig r;
    r.p.liftoff_from_command = enabled;
    r.samples(1, 30);
    Executive ex(r.p, r.wiring());
    ex.start_at(0);
    for (int k = 0; k < 5; ++k) ex.tick();
    r.cmds.pending = {hal::Command::kLiftoff, 5 * kT};
    for (int k = 0; k < 3; ++k) ex.tick();
    EXPECT_EQ(ex.in_flight(), enabled);
    EXPECT_EQ(ex.counters().commands_accepted, enabled ? 1u : 0u);
    EXPECT_EQ(ex.counters().commands_ignored, enabled ? 0u : 1u);
  }
}

TEST(Executive, ResetToAlignOnPadResetsFilterButIsIgnoredInFlight) {
  Rig r;
  r.samples(1, 60);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 10; ++k) ex.tick();
  r.cmds.pending = {hal::Command::kResetToAlign, 10 * kT};
  ex.tick();
  EXPECT_EQ(r.filter.resets, 1);
  EXPECT_EQ(ex.mode(), Mode::kAlign);
  r.cmds.pending = {hal::Command::kLiftoff, 11 * kT};
  ex.tick();
  ex.tick();
  ASSERT_TRUE(ex.in_flight());
  const int resets = r.filter.resets;  // lift-off resets the fake
  r.cmds.pending = {hal::Command::kResetToAlign, 13 * kT};
  ex.tick();
  EXPECT_EQ(r.filter.resets, resets);
  EXPECT_EQ(ex.counters().commands_ignored, 1u);
  EXPECT_EQ(ex.mode(), Mode::kNavigate);
  EXPECT_GE(r.warns.n, 1);
}

TEST(Executive, SilenceDegradesAndRecovery) {
  Rig r;
  r.p.silence_limit_samples = 5;
  r.p.recover_good_samples = 3;
  r.p.liftoff_time_s = 0.2;
  r.samples(1, 50);
  r.samples(63, 120);  // 12 samples missing (0.48 s)
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  int degraded_at = -1, recovered_at = -1;
  for (int k = 1; k <= 120; ++k) {
    ex.tick();
    if (ex.mode() == Mode::kDegraded && degraded_at < 0) degraded_at = k;
    if (degraded_at > 0 && recovered_at < 0 && ex.mode() == Mode::kNavigate) recovered_at = k;
  }
  EXPECT_EQ(degraded_at, 55) << "5 missed samples";
  EXPECT_EQ(recovered_at, 65) << "3 good samples after data returns at tick 63";
  EXPECT_EQ(ex.counters().degraded_entries, 1u);
  EXPECT_EQ(ex.counters().silent_ticks, 12u);
  EXPECT_EQ(ex.counters().sequence_gaps, 12u);
  EXPECT_EQ(r.filter.predicts, 12) << "coasts once per silent tick";
  EXPECT_NE(r.out.msgs[55].health & health_mask(kHealthSensorSilent), 0u);
  EXPECT_FALSE(r.out.msgs[55].has_sample);
  EXPECT_EQ(r.out.msgs[100].health & health_mask(kHealthSensorSilent), 0u);
}

TEST(Executive, PersistentRejectionsDegrade) {
  Rig r;
  r.p.reject_limit_samples = 4;
  r.samples(1, 20, 0.0);
  for (int k = 21; k <= 30; ++k) r.gyro.push(k * kT, static_cast<std::uint32_t>(k), 50.0, 0.0, 0.0);
  r.samples(31, 40, 0.0);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 24; ++k) ex.tick();
  EXPECT_EQ(ex.mode(), Mode::kDegraded);
  EXPECT_NE(r.out.msgs.back().health & health_mask(kHealthRejecting), 0u);
  EXPECT_NE(r.out.msgs.back().health & health_mask(kHealthOutlierRejected), 0u);
  for (int k = 24; k < 40; ++k) ex.tick();
  EXPECT_EQ(ex.mode(), Mode::kAlign);
  EXPECT_EQ(ex.counters().rejected_gate, 10u);
  EXPECT_EQ(r.out.msgs.back().rejected_samples, 10u);
}

TEST(Executive, InvalidSamplesAreRejectedBeforeTheFilter) {
  Rig r;
  r.samples(1, 5, 0.0);
  r.gyro.push(6 * kT, 6, NAN, 0.0, 0.0);
  r.gyro.push(7 * kT, 7, 0.0, INFINITY, 0.0);
  r.gyro.push(8 * kT, 8, 0.0, 0.0, 301.0);
  r.samples(9, 12, 0.0);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 12; ++k) ex.tick();
  EXPECT_EQ(ex.counters().rejected_invalid, 3u);
  EXPECT_EQ(ex.counters().samples_accepted, 9u);
  EXPECT_EQ(r.filter.counters().steps - r.filter.counters().accepted, 3u)
      << "invalid samples only advance the prediction";
  for (int k = 5; k < 8; ++k) {
    EXPECT_NE(r.out.msgs[static_cast<std::size_t>(k)].health & health_mask(kHealthInvalidSample), 0u);
    EXPECT_FALSE(r.out.msgs[static_cast<std::size_t>(k)].has_sample)
        << "no estimate is published from a rejected sample";
    EXPECT_TRUE(std::isfinite(r.out.msgs[static_cast<std::size_t>(k)].rate_dps[0]));
  }
}

TEST(Executive, SequenceDuplicateGapAndOutOfOrder) {
  Rig r;
  r.gyro.push(1 * kT, 10, 0, 0, 0);
  r.gyro.push(2 * kT, 10, 0, 0, 0);  // duplicate
  r.gyro.push(3 * kT, 13, 0, 0, 0);  // gap of 2
  r.gyro.push(4 * kT, 12, 0, 0, 0);  // out of order
  r.gyro.push(5 * kT, 14, 0, 0, 0);
  r.gyro.push(6 * kT, 255 + 15 - 255, 0, 0, 0);  // 15: normal
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 6; ++k) ex.tick();
  EXPECT_EQ(ex.counters().rejected_sequence, 2u);
  EXPECT_EQ(ex.counters().sequence_gaps, 2u);
  EXPECT_EQ(ex.counters().samples_accepted, 4u);
  EXPECT_NE(r.out.msgs[1].health & health_mask(kHealthSequenceError), 0u);
  EXPECT_EQ(r.out.msgs[4].health & health_mask(kHealthSequenceError), 0u);
}

TEST(Executive, SequenceWrapsAt32Bits) {
  // Inputs widen the wire's 8 bits (CanGyroInput); the widened counter wraps.
  Rig r;
  for (int k = 1; k <= 600; ++k) r.gyro.push(k * kT, 0xFFFFFF00u + static_cast<std::uint32_t>(k), 0, 0, 0);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 600; ++k) ex.tick();
  EXPECT_EQ(ex.counters().rejected_sequence, 0u);
  EXPECT_EQ(ex.counters().sequence_gaps, 0u);
}

TEST(Executive, LateWakeupCountsSlipsAndKeepsTheGrid) {
  Rig r;
  r.samples(1, 50);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 10; ++k) ex.tick();
  r.clock.advance(3 * kT + kT / 4);  // stall: 3.25 periods
  ex.tick();
  EXPECT_EQ(ex.counters().slips, 2u) << "serves deadline 11, skips 12 and 13";
  EXPECT_EQ(ex.next_deadline() % kT, 0) << "deadlines stay on start + k*T";
  EXPECT_GT(ex.next_deadline(), r.clock.now());
  EXPECT_NE(r.out.msgs.back().health & health_mask(kHealthSlip), 0u);
  EXPECT_EQ(r.out.msgs.back().slips, 2u);
  EXPECT_EQ(ex.counters().max_lateness_ns, 2 * kT + kT / 4);
  EXPECT_EQ(ex.counters().samples_accepted, 13u) << "every sample that arrived is processed";
  ex.tick();
  EXPECT_EQ(r.clock.now(), 14 * kT);
}

// A gyro input that takes time: models a long cycle.
class SlowGyro final : public hal::GyroInput {
 public:
  explicit SlowGyro(sim::SimClock& c) : c_(c) {}
  hal::Status poll(hal::GyroSample&) override {
    c_.advance(delay_ns);
    return hal::Status::kEmpty;
  }
  const hal::GyroInputCounters& counters() const override { return k_; }
  std::int64_t delay_ns = 0;

 private:
  sim::SimClock& c_;
  hal::GyroInputCounters k_{};
};

TEST(Executive, OverrunIsCountedAndFlaggedNextTick) {
  Rig r;
  SlowGyro slow(r.clock);
  ExecutiveWiring w = r.wiring();
  w.gyro = &slow;
  Executive ex(r.p, w);
  ex.start_at(0);
  ex.tick();
  slow.delay_ns = kT + 1;
  ex.tick();
  EXPECT_EQ(ex.counters().overruns, 1u);
  EXPECT_EQ(ex.counters().max_cycle_ns, kT + 1);
  slow.delay_ns = 0;
  ex.tick();
  EXPECT_NE(r.out.msgs.back().health & health_mask(kHealthOverrun), 0u);
}

TEST(Executive, DrainIsBoundedPerTick) {
  Rig r;
  r.p.max_samples_per_tick = 4;
  for (int k = 1; k <= 10; ++k) r.gyro.push(k * 1'000'000, static_cast<std::uint32_t>(k), 0, 0, 0);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  ex.tick();
  EXPECT_EQ(ex.counters().samples_received, 4u);
  EXPECT_EQ(ex.counters().drain_limited, 1u);
  ex.tick();
  ex.tick();
  EXPECT_EQ(ex.counters().samples_received, 10u);
}

TEST(Executive, PublishFailureIsCountedAndReported) {
  Rig r;
  r.samples(1, 5);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  r.out.next_status = hal::Status::kTxFull;
  ex.tick();
  r.out.next_status = hal::Status::kOk;
  ex.tick();
  EXPECT_EQ(ex.counters().publish_errors, 1u);
  EXPECT_NE(r.out.msgs[1].health & health_mask(kHealthTxError), 0u);
  EXPECT_EQ(r.out.msgs[0].health & health_mask(kHealthTxError), 0u);
}

TEST(Executive, GyroInputDownSetsBusDown) {
  Rig r;
  r.samples(1, 5);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  ex.tick();
  r.gyro.set_failure(hal::Status::kDown);
  ex.tick();
  EXPECT_NE(r.out.msgs.back().health & health_mask(kHealthBusDown), 0u);
  EXPECT_EQ(ex.counters().input_errors, 1u);
  r.gyro.set_failure(hal::Status::kOk);
  ex.tick();
  EXPECT_EQ(r.out.msgs.back().health & health_mask(kHealthBusDown), 0u);
}

TEST(Executive, TransportErrorsRaiseHealthBit) {
  Rig r;
  r.samples(1, 5);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  ex.tick();
  r.gyro.mutable_counters().bad_crc = 1;
  ex.tick();
  ex.tick();
  EXPECT_NE(r.out.msgs[1].health & health_mask(kHealthTransportError), 0u);
  EXPECT_EQ(r.out.msgs[2].health & health_mask(kHealthTransportError), 0u);
}

TEST(Executive, DiscreteOutputsCarryFlagsHeartbeatAndMode) {
  Rig r;
  r.p.liftoff_time_s = 0.08;
  r.samples(1, 20);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  ex.tick();
  const std::uint64_t w1 = r.disc.last_word;
  ex.tick();
  const std::uint64_t w2 = r.disc.last_word;
  EXPECT_EQ(w1 & 0xFFFFFFFFu, 0xA5A5A5A5u);
  EXPECT_NE((w1 >> hal::kOutHeartbeat) & 1u, (w2 >> hal::kOutHeartbeat) & 1u);
  EXPECT_EQ((w2 >> hal::kOutNavigate) & 1u, 1u);
  EXPECT_EQ((w2 >> hal::kOutHealthy) & 1u, 1u);
}

TEST(Executive, StaleScheduleClearsFlags) {
  Rig r;
  r.flags.ok = false;
  r.samples(1, 3);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  ex.tick();
  EXPECT_EQ(r.out.msgs.back().visibility, 0u);
  EXPECT_NE(r.out.msgs.back().health & health_mask(kHealthScheduleStale), 0u);
}

TEST(Executive, WarningsAreThrottled) {
  Rig r;
  r.p.warn_interval_s = 1.0;
  for (int k = 1; k <= 100; ++k) r.gyro.push(k * kT, static_cast<std::uint32_t>(k), NAN, 0, 0);
  Executive ex(r.p, r.wiring());
  ex.start_at(0);
  for (int k = 0; k < 100; ++k) ex.tick();  // 4 s of invalid samples
  EXPECT_LE(r.warns.n, 4 * 2 + 2);
  EXPECT_GT(ex.counters().warnings_suppressed, 80u);
}

}  // namespace
}  // namespace bins
