// A bins-fw restarted in flight, on simulated time: the executive and filter
// are rebuilt (a new process) on the same clock, sensor and restart store
// (what survives a process restart) 40 s after lift-off, after a 1 s gap
// whose samples are lost (the dead process's socket). Flown with the
// realistic ADIS16350-class gyro (turn-on bias 0.5 deg/s RMS, the filter's
// prior) through the stage change at 110 s, to 160 s after lift-off.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "bins/config/params.hpp"
#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/sim/gyro_model.hpp"
#include "bins/sim/sim_clock.hpp"
#include "bins/sim/sim_gyro_input.hpp"
#include "bins/sim/sim_restart_store.hpp"
#include "bins/sim/sim_rig.hpp"
#include "support/fakes.hpp"

namespace bins {
namespace {

constexpr std::int64_t kP = 40'000'000;
constexpr double kRestartAfterLiftoffS = 40.0;
constexpr double kGapS = 1.0;
constexpr double kEndAfterLiftoffS = 160.0;
constexpr double kSettleS = 5.0;  // errors and NEES are judged from restart + kSettleS
constexpr int kRuns = 8;

class NullOutput final : public hal::EstimateOutput {
 public:
  hal::Status publish(const hal::EstimateMessage&) override { return hal::Status::kOk; }
  const hal::EstimateOutputCounters& counters() const override { return c_; }

 private:
  hal::EstimateOutputCounters c_{};
};

class CountingWarnings final : public WarningSink {
 public:
  void warn(const char* m) override {
    ++n;
    std::snprintf(last, sizeof last, "%s", m);
  }
  int n = 0;
  char last[256] = {};
};

enum class Restart { kNone, kWithRecord, kNoRecordDiscreteAsserted };

struct Window {
  double sq_err = 0.0, nees = 0.0;
  std::uint64_t n = 0;
  double rms() const { return std::sqrt(sq_err / (3.0 * static_cast<double>(n))); }
  double nees_mean() const { return nees / static_cast<double>(n); }
};

struct RunResult {
  Window w;                 // from restart + kSettleS to the end (same window without a restart)
  Window early;             // the restarted executive's first kSettleS (settling)
  int ticks_to_valid = -1;  // after the restart: first NAVIGATE estimate with a sample
  bool align_after_restart = false;
  bool restarted_bit_every_tick = true;
  bool not_aligned_bit_every_tick = true;
  FlightEntry entry = FlightEntry::kNone;
  ExecutiveCounters counters{};
};

Params flight_params(DynamicsModel dyn) {
  Params p;
  p.sim.dynamics.model = dyn;
  p.sim.error_model = SimErrorModelParams::adis16350();
  p.filter.kind = FilterKind::kFlight;
  return p;
}

struct Sim {
  explicit Sim(const Params& params, std::uint64_t seed)
      : p(params), clock(0, 0), model(p.sim, p.program), gyro(clock, model, kP) {
    gyro.start_run(seed, 0);
  }
  ExecutiveWiring wiring(RateFilter& f, hal::RestartStore* store, hal::DiscreteIo* disc) {
    ExecutiveWiring w;
    w.clock = &clock;
    w.gyro = &gyro;
    w.sample_wait = &gyro;
    w.output = &out;
    w.filter = &f;
    w.restart = store;
    w.discretes = disc;
    w.warnings = &warns;
    return w;
  }
  Params p;
  sim::SimClock clock;
  sim::GyroModel model;
  sim::SimGyroInput gyro;
  NullOutput out;
  CountingWarnings warns;
};

void accumulate(const Executive& ex, const sim::SimGyroInput& gyro, Window& w) {
  const hal::EstimateMessage& m = ex.last_published();
  if (!m.has_sample) return;
  const Vec3 e = Vec3(m.rate_dps[0], m.rate_dps[1], m.rate_dps[2]) - gyro.last_truth().truth_dps;
  for (int i = 0; i < 3; ++i) {
    w.sq_err += e[i] * e[i];
    w.nees += e[i] * e[i] / (m.sigma_dps[static_cast<std::size_t>(i)] * m.sigma_dps[static_cast<std::size_t>(i)]);
  }
  ++w.n;
}

RunResult fly(std::uint64_t seed, Restart how, DynamicsModel dyn) {
  Sim s(flight_params(dyn), seed);
  const auto liftoff_ns = static_cast<hal::MonoNs>(s.p.sim.pad_s * 1e9);
  const hal::MonoNs restart_ns = liftoff_ns + static_cast<hal::MonoNs>(kRestartAfterLiftoffS * 1e9);
  const hal::MonoNs judge_ns = restart_ns + static_cast<hal::MonoNs>((kGapS + kSettleS) * 1e9);
  const hal::MonoNs end_ns = liftoff_ns + static_cast<hal::MonoNs>(kEndAfterLiftoffS * 1e9);
  sim::SimRestartStore store;
  FilterBank bank1(s.p);
  Executive ex1(sim::sim_executive_params(s.p), s.wiring(bank1.get(FilterKind::kFlight), &store, nullptr));
  EXPECT_EQ(ex1.start_at(0), ExecStatus::kOk);
  RunResult r;
  while (s.clock.now() < (how == Restart::kNone ? end_ns : restart_ns)) {
    (void)ex1.tick();
    if (s.clock.now() >= judge_ns) accumulate(ex1, s.gyro, r.w);
  }
  r.entry = ex1.flight_entry();
  r.counters = ex1.counters();
  if (how == Restart::kNone) return r;
  EXPECT_EQ(store.counters().writes, 1u) << "the record is written once, at lift-off";

  // The process dies: 1 s without a loop; the samples of the gap are lost.
  s.clock.advance(static_cast<std::int64_t>(kGapS * 1e9));
  hal::GyroSample lost;
  while (s.gyro.poll(lost) == hal::Status::kOk) {}
  if (how == Restart::kNoRecordDiscreteAsserted) (void)store.clear();
  test::ScriptedDiscretes disc;
  disc.in.levels = 1u << hal::kInLiftoff;  // asserted since lift-off: no edge in this process
  FilterBank bank2(s.p);
  ExecutiveParams ep = s.p.executive;  // bins-fw: no time trigger
  Executive ex2(ep, s.wiring(bank2.get(FilterKind::kFlight), &store, &disc));
  EXPECT_EQ(ex2.start_at(s.clock.now()), ExecStatus::kOk);
  for (int k = 1; s.clock.now() < end_ns; ++k) {
    (void)ex2.tick();
    const hal::EstimateMessage& m = ex2.last_published();
    if (r.ticks_to_valid < 0 && m.has_sample && m.mode == static_cast<std::uint8_t>(Mode::kNavigate)) {
      r.ticks_to_valid = k;
    }
    r.align_after_restart = r.align_after_restart || m.mode == static_cast<std::uint8_t>(Mode::kAlign);
    r.restarted_bit_every_tick = r.restarted_bit_every_tick && (m.health & health_mask(kHealthRestarted)) != 0;
    r.not_aligned_bit_every_tick = r.not_aligned_bit_every_tick && (m.health & health_mask(kHealthNotAligned)) != 0;
    accumulate(ex2, s.gyro, s.clock.now() >= judge_ns ? r.w : r.early);
  }
  r.entry = ex2.flight_entry();
  r.counters = ex2.counters();
  return r;
}

struct Batch {
  double rms = 0.0, nees = 0.0, early_nees = 0.0;
  int worst_ticks_to_valid = 0;
};

// Means over kRuns seeds (each seed: its own turn-on bias, noise, motion).
template <typename Check>
Batch batch(Restart how, DynamicsModel dyn, Check check) {
  Batch b;
  for (int i = 0; i < kRuns; ++i) {
    const RunResult r = fly(static_cast<std::uint64_t>(100 + i), how, dyn);
    check(r);
    b.rms += r.w.rms() / kRuns;
    b.nees += r.w.nees_mean() / kRuns;
    if (r.early.n > 0) b.early_nees += r.early.nees_mean() / kRuns;
    b.worst_ticks_to_valid = std::max(b.worst_ticks_to_valid, r.ticks_to_valid);
  }
  return b;
}

class RestartInFlight : public ::testing::TestWithParam<DynamicsModel> {};

TEST_P(RestartInFlight, ResumesFromTheRecordWithinTicksAndFliesAsIfUninterrupted) {
  const DynamicsModel dyn = GetParam();
  const Batch ref = batch(Restart::kNone, dyn, [](const RunResult& r) { EXPECT_EQ(r.entry, FlightEntry::kLiftoff); });
  const Batch res = batch(Restart::kWithRecord, dyn, [](const RunResult& r) {
    EXPECT_EQ(r.entry, FlightEntry::kResumed);
    EXPECT_EQ(r.counters.restart_resumed, 1u);
    EXPECT_EQ(r.counters.restart_records_rejected, 0u);
    EXPECT_FALSE(r.align_after_restart);
    EXPECT_TRUE(r.restarted_bit_every_tick);
    EXPECT_FALSE(r.not_aligned_bit_every_tick) << "aligned: the pad alignment came with the record";
    EXPECT_GE(r.ticks_to_valid, 1);
    EXPECT_LE(r.ticks_to_valid, 3) << "valid NAVIGATE estimates from the first samples";
  });
  std::printf(
      "%s: uninterrupted: RMS %.4f deg/s NEES %.2f (3 dof); resumed from the record: RMS %.4f NEES %.2f, "
      "first valid estimate after %d tick(s) (worst of %d runs; judged from restart + %.0f s; NEES before: %.2f)\n",
      to_string(dyn), ref.rms, ref.nees, res.rms, res.nees, res.worst_ticks_to_valid, kRuns, kGapS + kSettleS,
      res.early_nees);
  // The resumed filter has the bias of lift-off (the record) and re-learns
  // the rate from its samples. What it lacks is what the uninterrupted
  // filter learnt about the bias in flight by trusting the programme while
  // the data agreed: on the paper truth, which flies the programme exactly,
  // that is much of its accuracy (measured: resumed 0.0305 deg/s RMS, 1.85 x
  // the uninterrupted 0.0165; 1.48 x while every model took each programme
  // step with its doubt); on the realistic profiles the programme says less
  // (gravity-turn 1.17 x, combined 0.99 x). NEES in the acceptance band
  // [1.5, 6], also while the rate settles.
  EXPECT_LE(res.rms, (dyn == DynamicsModel::kPaper ? 2.0 : 1.20) * ref.rms);
  EXPECT_GE(res.nees, 1.5);
  EXPECT_LE(res.nees, 6.0);
  EXPECT_LE(res.early_nees, 6.0) << "no overconfident transient while the rate settles";
}

TEST_P(RestartInFlight, NoRecordWithTheDiscreteAssertedFliesWithHonestSigma) {
  const DynamicsModel dyn = GetParam();
  const Batch ref = batch(Restart::kNone, dyn, [](const RunResult&) {});
  const Batch unk = batch(Restart::kNoRecordDiscreteAsserted, dyn, [](const RunResult& r) {
    EXPECT_EQ(r.entry, FlightEntry::kLiftoffUnknown);
    EXPECT_EQ(r.counters.restart_liftoff_unknown, 1u);
    EXPECT_EQ(r.counters.restart_writes, 0u) << "no record with a guessed lift-off time";
    EXPECT_FALSE(r.align_after_restart) << "never ALIGN in flight";
    EXPECT_TRUE(r.restarted_bit_every_tick);
    EXPECT_TRUE(r.not_aligned_bit_every_tick) << "no pad alignment: bias from the nominal";
    EXPECT_GE(r.ticks_to_valid, 1);
    EXPECT_LE(r.ticks_to_valid, 3);
  });
  std::printf(
      "%s: uninterrupted: RMS %.4f deg/s NEES %.2f; no record, discrete asserted: RMS %.4f NEES %.2f, "
      "first valid estimate after %d tick(s) (worst of %d runs; NEES of the first %.0f s: %.2f)\n",
      to_string(dyn), ref.rms, ref.nees, unk.rms, unk.nees, unk.worst_ticks_to_valid, kRuns, kSettleS, unk.early_nees);
  // The error is the turn-on bias the filter cannot see in flight (rate and
  // a constant bias are one observable): sigma carries it, so NEES is at
  // most the band's top, and not far below (sigma not inflated beyond it).
  EXPECT_LE(unk.nees, 6.0);
  EXPECT_GE(unk.nees, 0.5);
  EXPECT_LE(unk.early_nees, 6.0);
  EXPECT_GT(unk.rms, ref.rms) << "worse than with the pad alignment, as it must be";
}

// ---- the record's path through the executive (paper truth, short flights) ----

struct Pad {
  Pad() : s(flight_params(DynamicsModel::kPaper), 7), bank(s.p) {}
  // Flies ex1 to lift-off + after_s; the record is then in `store`.
  void fly_to(double after_s) {
    if (!ex1) {
      ex1.emplace(sim::sim_executive_params(s.p), s.wiring(bank.get(FilterKind::kFlight), &store, nullptr));
      ASSERT_EQ(ex1->start_at(0), ExecStatus::kOk);
    }
    const auto until = static_cast<hal::MonoNs>((s.p.sim.pad_s + after_s) * 1e9);
    while (s.clock.now() < until) (void)ex1->tick();
  }
  // A new process on the same store, `ticks` ticks; discrete asserted or not.
  Executive& restart(bool discrete_asserted, int ticks = 50) {
    s.clock.advance(1'000'000'000);
    hal::GyroSample lost;
    while (s.gyro.poll(lost) == hal::Status::kOk) {}
    disc.in.levels = discrete_asserted ? 1u << hal::kInLiftoff : 0u;
    ex2.emplace(s.p.executive, s.wiring(bank2.get(FilterKind::kFlight), &store, &disc));
    EXPECT_EQ(ex2->start_at(s.clock.now()), ExecStatus::kOk);
    for (int k = 0; k < ticks; ++k) (void)ex2->tick();
    return *ex2;
  }
  Sim s;
  FilterBank bank;
  FilterBank bank2{s.p};
  sim::SimRestartStore store;
  test::ScriptedDiscretes disc;
  std::optional<Executive> ex1, ex2;
};

TEST(RestartRecordPath, WrittenOnceAtLiftoffWithTheFiltersAlignment) {
  Pad pad;
  pad.fly_to(-0.1);
  EXPECT_EQ(pad.store.counters().writes, 0u) << "nothing before lift-off";
  pad.fly_to(5.0);
  ASSERT_EQ(pad.store.counters().writes, 1u) << "once, not every tick";
  EXPECT_EQ(pad.ex1->counters().restart_writes, 1u);
  hal::BootId boot{};
  ASSERT_EQ(pad.store.boot_id(boot), hal::Status::kOk);
  RestartRecord r;
  ASSERT_EQ(decode_restart_record(pad.store.bytes(), pad.store.size(), boot, pad.s.clock.now(), 3600.0, r),
            RecordStatus::kOk);
  EXPECT_EQ(r.liftoff_ns, pad.ex1->liftoff_ns());
  EXPECT_EQ(r.sensor_origin_ns, 0) << "first sample at one period, origin one period before";
  EXPECT_EQ(r.filter, FilterKind::kFlight);
  ASSERT_TRUE(r.has_alignment);
  AlignmentState a;
  ASSERT_TRUE(pad.bank.get(FilterKind::kFlight).liftoff_alignment(a));
  EXPECT_EQ(r.align.bias_dps, a.bias_dps);
  EXPECT_EQ(r.align.bias_var_dps2, a.bias_var_dps2);
  EXPECT_GT(a.bias_var_dps2.minCoeff(), 0.0);
  EXPECT_LT(a.bias_var_dps2.maxCoeff(), 1e-3) << "the pad alignment, not the turn-on prior";
}

TEST(RestartRecordPath, WriteFailureIsCountedReportedAndTheLoopGoesOn) {
  Pad pad;
  pad.store.set_fail_writes(true);
  pad.fly_to(5.0);
  const ExecutiveCounters& c = pad.ex1->counters();
  EXPECT_EQ(c.restart_write_errors, 1u);
  EXPECT_EQ(c.restart_writes, 0u);
  EXPECT_NE(std::string(pad.s.warns.last).find("restart record not written"), std::string::npos) << pad.s.warns.last;
  EXPECT_EQ(pad.ex1->mode(), Mode::kNavigate);
  EXPECT_EQ(c.ticks, static_cast<std::uint64_t>((pad.s.p.sim.pad_s + 5.0) / 0.04 + 0.5)) << "every tick ran";
  EXPECT_EQ(pad.ex1->health() & health_mask(kHealthRestarted), 0u);
}

void expect_rejected(Pad& pad, RecordStatus why) {
  const Executive& ex = pad.restart(false);
  EXPECT_EQ(ex.restart_record_status(), why);
  EXPECT_EQ(ex.counters().restart_records_rejected, 1u);
  EXPECT_EQ(ex.counters().restart_resumed, 0u);
  EXPECT_EQ(ex.flight_entry(), FlightEntry::kNone);
  EXPECT_EQ(ex.mode(), Mode::kAlign) << "ignored: an ordinary start";
  EXPECT_NE(std::string(pad.s.warns.last).find(to_string(why)), std::string::npos) << pad.s.warns.last;
}

TEST(RestartRecordPath, RecordOfAnotherBootIsIgnoredAndCounted) {
  Pad pad;
  pad.fly_to(5.0);
  pad.store.set_boot_id(hal::BootId{{9, 9, 9}});  // rebooted
  expect_rejected(pad, RecordStatus::kOtherBoot);
}

TEST(RestartRecordPath, CorruptedRecordIsIgnoredAndCounted) {
  Pad pad;
  pad.fly_to(5.0);
  pad.store.bytes()[60] ^= 0x01;
  expect_rejected(pad, RecordStatus::kBadCrc);
}

TEST(RestartRecordPath, RecordWithLiftoffInTheFutureIsIgnoredAndCounted) {
  Pad pad;
  hal::BootId boot{};
  ASSERT_EQ(pad.store.boot_id(boot), hal::Status::kOk);
  RestartRecord r;
  r.boot_id = boot;
  r.liftoff_ns = 3'600'000'000'000;  // an hour from now
  std::array<std::uint8_t, kRestartRecordBytes> b{};
  ASSERT_EQ(encode_restart_record(r, b.data(), b.size()), kRestartRecordBytes);
  ASSERT_EQ(pad.store.write(b.data(), b.size()), hal::Status::kOk);
  pad.fly_to(-50.0);  // 10 s on the pad, then the restart
  expect_rejected(pad, RecordStatus::kFutureLiftoff);
}

TEST(RestartRecordPath, RecordOfAnotherFilterIsIgnored) {
  Pad pad;
  pad.fly_to(5.0);
  pad.store.bytes()[40] = static_cast<std::uint8_t>(FilterKind::kPaper);
  const std::uint32_t c = crc32_ieee(pad.store.bytes(), kRestartRecordBytes - 4);
  for (std::size_t i = 0; i < 4; ++i) {
    pad.store.bytes()[kRestartRecordBytes - 4 + i] = static_cast<std::uint8_t>(c >> (8 * i));
  }
  expect_rejected(pad, RecordStatus::kBadField);
}

TEST(RestartRecordPath, BadRecordWithTheDiscreteAssertedFliesWithLiftoffUnknown) {
  Pad pad;
  pad.fly_to(5.0);
  pad.store.bytes()[60] ^= 0x01;
  const Executive& ex = pad.restart(true);
  EXPECT_EQ(ex.counters().restart_records_rejected, 1u);
  EXPECT_EQ(ex.flight_entry(), FlightEntry::kLiftoffUnknown);
  EXPECT_EQ(ex.mode(), Mode::kNavigate);
  EXPECT_NE(ex.health() & health_mask(kHealthRestarted), 0u);
  EXPECT_NE(ex.health() & health_mask(kHealthNotAligned), 0u);
}

TEST(RestartRecordPath, UnreadableBootIdNeitherResumesNorWrites) {
  Pad pad;
  pad.fly_to(5.0);
  pad.store.set_boot_readable(false);
  const Executive& ex = pad.restart(false);
  EXPECT_EQ(ex.flight_entry(), FlightEntry::kNone);
  EXPECT_EQ(ex.mode(), Mode::kAlign);
  EXPECT_NE(std::string(pad.s.warns.last).find("boot id"), std::string::npos) << pad.s.warns.last;
}

TEST(RestartRecordPath, AssertedDiscreteIsIgnoredWhenTheDiscreteIsNotHonoured) {
  Pad pad;
  pad.fly_to(5.0);
  (void)pad.store.clear();
  pad.s.p.executive.liftoff_from_discrete = false;
  const Executive& ex = pad.restart(true);
  EXPECT_EQ(ex.flight_entry(), FlightEntry::kNone);
  EXPECT_EQ(ex.mode(), Mode::kAlign);
  EXPECT_EQ(ex.counters().restart_records_rejected, 0u) << "no record is not a bad record";
}

TEST(RestartRecordPath, LiftoffCommandAndEdgeAfterAResumeAreIgnored) {
  Pad pad;
  pad.fly_to(5.0);
  Executive& ex = pad.restart(false, 10);  // resumed (the discrete may be low: lift-off came by command)
  ASSERT_EQ(ex.flight_entry(), FlightEntry::kResumed);
  const hal::MonoNs lo = ex.liftoff_ns();
  pad.disc.raise_liftoff(pad.s.clock.now());
  for (int k = 0; k < 10; ++k) (void)ex.tick();
  EXPECT_EQ(ex.liftoff_ns(), lo) << "the recorded lift-off stands";
  EXPECT_EQ(ex.mode(), Mode::kNavigate);
  EXPECT_EQ(pad.store.counters().writes, 1u) << "a resumed flight does not rewrite its record";
}

INSTANTIATE_TEST_SUITE_P(Dynamics, RestartInFlight,
                         ::testing::Values(DynamicsModel::kPaper, DynamicsModel::kGravityTurn,
                                           DynamicsModel::kCombined),
                         [](const auto& param_info) {
                           std::string n = to_string(param_info.param);
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

}  // namespace
}  // namespace bins
