// Exact replay of a recorded flight, in simulated time: the firmware's
// composition (executive on CanGyroInput/CanEstimateOutput, as in bins-fw) on
// the sim bus with a faulty, jittery sensor that powers on at an arbitrary
// phase (the phase lock acquires it), a reset-to-align that arrives during a
// gyro drain, the lift-off command, a silence, a bus outage, a slip and an
// overrun -- recorded by a logger port as candump -l text (µs, UTC), then
// replayed from that text alone: every logged frame must come back byte for
// byte. Negative controls: a corrupted log makes the replay differ.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "bins/config/params.hpp"
#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/protocol/can_estimate_output.hpp"
#include "bins/protocol/can_gyro_input.hpp"
#include "bins/protocol/candump_log.hpp"
#include "bins/protocol/codec.hpp"
#include "bins/sim/gyro_model.hpp"
#include "bins/sim/replay_candump.hpp"
#include "bins/sim/sim_can.hpp"
#include "bins/sim/sim_clock.hpp"

namespace bins {
namespace {

constexpr std::int64_t kP = 40'000'000;
constexpr std::int64_t kUtc0 = 1'797'206'400'123'456'000;  // UTC at the sim clock's 0 (whole µs)

// The sim clock with a knob for a late wake-up (a slip): the next sleep
// returns `late` after its deadline.
class LateClock final : public hal::Clock {
 public:
  hal::MonoNs now() override { return base.now(); }
  hal::UtcNs utc_now() override { return base.utc_now(); }
  hal::Status sleep_until(hal::MonoNs d) override {
    const hal::Status st = base.sleep_until(d);
    base.advance(late);
    late = 0;
    return st;
  }
  const hal::ClockCounters& counters() const override { return base.counters(); }
  sim::SimClock base{0, kUtc0};
  std::int64_t late = 0;
};

// Sample k (k = 0, 1, ...) at t0 + (k+1) P + jitter, from the paper's gyro
// model, with a fault script by sample index, and commands at given times.
// Times are whole µs (what a candump log holds; the SocketCAN backend stamps
// the same); frames go on the bus in time order.
class FaultySensor final : public sim::FrameSource {
 public:
  FaultySensor(const Params& p, sim::SimCanBus::Port& port, std::int64_t t0)
      : p_(p), port_(port), model_(p.sim, p.program) {
    model_.start_run(3, 0);
    // Arrival times: nominal + jitter, some late (past the capture window,
    // two in one tick), never before the previous frame.
    std::mt19937_64 rng(11);
    std::uniform_int_distribution<std::int64_t> jit(-2000, 2000);  // µs
    hal::MonoNs prev = 0;
    for (std::size_t k = 0; k < times_.size(); ++k) {
      std::int64_t late_us = jit(rng);
      if (k % 37 == 5) late_us = 17'500;
      if (k == 60) late_us = 41'000;
      times_[k] = std::max(t0 + static_cast<std::int64_t>(k + 1) * kP + late_us * 1000, prev + 1000);
      prev = times_[k];
    }
  }
  hal::MonoNs next_frame_ns() const override { return std::min(time_of(k_), cmd_t_); }
  void emit_due(hal::MonoNs now) override {
    for (;;) {
      const hal::MonoNs ts = time_of(k_);
      if (cmd_t_ <= now && cmd_t_ <= ts) {
        send_command(cmd_, cmd_t_);
        cmd_t_ = INT64_MAX;
      } else if (ts <= now) {
        emit(k_++);
      } else {
        return;
      }
    }
  }
  // A command on the bus at t (whole µs), e.g. during a drain.
  void command_at(hal::Command c, hal::MonoNs t) {
    cmd_ = c;
    cmd_t_ = t;
  }
  hal::MonoNs time_of(std::uint64_t k) const { return k < times_.size() ? times_[k] : INT64_MAX; }

 private:
  void send_command(hal::Command c, hal::MonoNs t) {
    hal::CanFrame f;
    f.id = p_.can.command_id;
    f.dlc = static_cast<std::uint8_t>(protocol::encode_command(c, f.data.data(), 8));
    (void)port_.send_stamped(f, t);
  }
  void emit(std::uint64_t k) {
    const hal::MonoNs t = time_of(k);
    const sim::GyroTruthSample ts = model_.sample(static_cast<double>(k + 1) * p_.executive.period_s);
    if (k == 40) send_command(hal::Command::kResetToAlign, t);   // on the pad
    if (k == 300) send_command(hal::Command::kLiftoff, t);       // again in flight: ignored
    if (k == 301) send_command(hal::Command::kResetToAlign, t);  // in flight: ignored
    if (k == 90 || (k >= 220 && k < 232)) return;                // a gap; a silence (DEGRADED)
    protocol::GyroPayload g;
    for (int a = 0; a < 3; ++a) g.rate_dps[static_cast<std::size_t>(a)] = ts.measured_dps[a];
    g.seq = static_cast<std::uint8_t>(k);
    if (k == 70) g.rate_dps[1] = NAN;
    if (k == 75) g.rate_dps = {1e6, 1e6, 1e6};  // saturated
    if (k == 260) g.rate_dps[0] += 40.0;        // an outlier for the gate
    hal::CanFrame f;
    f.id = p_.can.gyro_id;
    f.dlc = static_cast<std::uint8_t>(protocol::encode_gyro(g, f.data.data(), 8));
    if (k == 80) f.data[7] ^= 0x5A;  // bad CRC
    if (k == 85) f.dlc = 7;          // wrong DLC
    if (k == 110) {                  // out of order: 110 after 111
      held_ = f;
      return;
    }
    (void)port_.send_stamped(f, t);
    if (k == 100) (void)port_.send_stamped(f, t);  // duplicate
    if (k == 111) (void)port_.send_stamped(held_, t);
  }

  const Params& p_;
  sim::SimCanBus::Port& port_;
  sim::GyroModel model_;
  std::uint64_t k_ = 0;
  hal::Command cmd_ = hal::Command::kNone;
  hal::MonoNs cmd_t_ = INT64_MAX;
  hal::CanFrame held_{};
  std::array<hal::MonoNs, 1000> times_{};
};

// Injected from inside the executive's drain (the observer runs there): at
// sample 150 the cycle stalls past the period (an overrun) while the lift-off
// command and then sample 151 arrive: both are read by this drain, so the
// command is polled at the next tick and sample 151 is still a pad sample.
class DrainHooks final : public SampleObserver {
 public:
  DrainHooks(FaultySensor& s, LateClock& c) : sensor_(s), clock_(c) {}
  void on_sample(const hal::GyroSample& s, StepResult) override {
    if (s.seq != 150) return;
    const hal::MonoNs t151 = sensor_.time_of(151);
    sensor_.command_at(hal::Command::kLiftoff, t151 - 5'000'000);
    clock_.base.advance(t151 + 1'000'000 - clock_.base.now());
  }

 private:
  FaultySensor& sensor_;
  LateClock& clock_;
};

// The firmware's port with a logger whose clock can step (a realtime step
// under SocketCAN): after step(), the logger's time base is `step_ns` ahead
// and rx_time_base() says so with a new generation.
class SteppedPort final : public hal::CanIface {
 public:
  explicit SteppedPort(sim::SimCanBus::Port& p) : p_(p) {}
  hal::Status receive(hal::CanFrame& out) override { return p_.receive(out); }
  hal::Status wait_readable(hal::MonoNs until) override { return p_.wait_readable(until); }
  hal::Status send(const hal::CanFrame& f) override { return p_.send(f); }
  const hal::CanCounters& counters() const override { return p_.counters(); }
  hal::RxTimeBase rx_time_base() const override {
    hal::RxTimeBase b = p_.rx_time_base();
    b.offset_ns += step_ns_;
    b.generation += generation_;
    return b;
  }
  void step(std::int64_t ns, hal::MonoNs at) {
    step_ns_ += ns;
    step_at_ = at;
    ++generation_;
  }
  // The logger's time of a frame received at t.
  std::int64_t logged(hal::MonoNs t) const { return p_.rx_time_base().offset_ns + t + (t >= step_at_ ? step_ns_ : 0); }

 private:
  sim::SimCanBus::Port& p_;
  std::int64_t step_ns_ = 0;
  hal::MonoNs step_at_ = INT64_MAX;
  std::uint32_t generation_ = 0;
};

std::string candump_line(const hal::CanFrame& f, std::int64_t t_unix_ns) {
  char b[96];
  int n = std::snprintf(b, sizeof b, "(%lld.%06lld) vcan0 %03X#", static_cast<long long>(t_unix_ns / 1'000'000'000),
                        static_cast<long long>(t_unix_ns % 1'000'000'000 / 1000), f.id);
  for (std::uint8_t i = 0; i < f.dlc; ++i)
    n += std::snprintf(b + n, sizeof b - static_cast<std::size_t>(n), "%02X", f.data[i]);
  return std::string(b, static_cast<std::size_t>(n)) + "\n";
}

struct Flight {
  std::string log;  // candump -l text of everything on the bus
  ExecutiveCounters counters;
  std::uint64_t published = 0, ticks = 0, commands = 0;
  bool navigated = false, degraded = false;
};

Params flight_params() {
  Params p;
  p.sim.pad_s = 6.0;  // the sensor's lift-off (the firmware's comes by command)
  return p;
}

// step_tick > 0: the logger's clock steps forward by 0.75 s before that tick.
Flight fly(int ticks, int step_tick = -1) {
  const Params p = flight_params();
  LateClock clock;
  sim::SimCanBus bus(clock);
  FaultySensor sensor(p, bus.port(0), 13'437'000);  // powers on 13.437 ms after the firmware
  bus.set_source(&sensor);
  SteppedPort fw(bus.port(1));
  sim::SimCanBus::Port& logger = bus.port(2);
  protocol::CanGyroInput gyro(fw, p.can);
  protocol::CanEstimateOutput out(fw, p.can);
  FilterBank bank(p);
  DrainHooks hooks(sensor, clock);
  ExecutiveWiring w;
  w.clock = &clock;
  w.gyro = &gyro;
  w.sample_wait = &gyro;
  w.output = &out;
  w.filter = &bank.get(p.filter.kind);
  w.commands = &gyro.commands();
  w.observer = &hooks;
  Executive ex(p.executive, w);
  clock.base.advance(2'345'678);  // not on a whole µs: the start is aligned to one
  EXPECT_EQ(ex.start_at(protocol::aligned_start(clock.now(), fw)), ExecStatus::kOk);
  Flight r;
  for (int k = 1; k <= ticks; ++k) {
    if (k == step_tick) fw.step(750'000'000, clock.now());
    if (k == 120) clock.late = 2 * kP + 3'000'000;  // a slip: two deadlines skipped
    bus.set_down(k >= 330 && k < 336);              // the interface goes down for 6 ticks
    EXPECT_EQ(ex.tick(), ExecStatus::kOk);
    hal::CanFrame f;
    while (logger.receive(f) == hal::Status::kOk) r.log += candump_line(f, fw.logged(f.t_ns));
    while (bus.port(0).receive(f) == hal::Status::kOk) {}
    r.navigated = r.navigated || ex.mode() == Mode::kNavigate;
    r.degraded = r.degraded || ex.mode() == Mode::kDegraded;
  }
  r.counters = ex.counters();
  r.published = out.counters().published;
  r.ticks = ex.counters().ticks;
  r.commands = gyro.command_counters().accepted;
  return r;
}

std::vector<protocol::CandumpRecord> parse(const std::string& text) {
  std::vector<protocol::CandumpRecord> recs;
  const protocol::CandumpLoad ld = protocol::parse_candump_text(text.data(), text.size(), "flight.log", recs);
  EXPECT_TRUE(ld.ok) << ld.error;
  return recs;
}

class ExactReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    flight_ = new Flight(fly(420));
    // BINS_REPLAY_TEST_LOG=FILE keeps the recorded log (e.g. for bins-replay by hand).
    if (const char* path = std::getenv("BINS_REPLAY_TEST_LOG"); path != nullptr) {
      std::FILE* f = std::fopen(path, "w");
      if (f != nullptr) {
        std::fputs(flight_->log.c_str(), f);
        std::fclose(f);
      }
    }
  }
  static void TearDownTestSuite() { delete flight_; }
  static const Flight& flight() { return *flight_; }
  static sim::ExactReplayReport replay(const std::string& log) {
    return sim::replay_candump_exact(parse(log), flight_params());
  }
  static Flight* flight_;
};
Flight* ExactReplay::flight_ = nullptr;

// The recorded flight has what the replay must reproduce.
TEST_F(ExactReplay, TheRecordedFlightHasEveryFaultInIt) {
  const ExecutiveCounters& c = flight().counters;
  EXPECT_EQ(flight().ticks, 420u);
  EXPECT_GE(c.slips, 2u);
  EXPECT_GE(c.overruns, 1u);
  EXPECT_GE(c.sequence_gaps, 2u);
  EXPECT_GE(c.rejected_sequence, 2u);  // duplicate, out of order
  EXPECT_GE(c.rejected_invalid, 2u);   // NaN, saturated
  EXPECT_GE(c.input_errors, 1u);       // the outage
  EXPECT_GE(c.publish_errors, 1u);
  EXPECT_GE(c.degraded_entries, 1u);
  EXPECT_EQ(c.commands_accepted, 2u);  // reset-to-align, lift-off
  EXPECT_GE(c.commands_ignored, 2u);   // the in-flight lift-off and reset
  EXPECT_TRUE(flight().navigated);
  EXPECT_TRUE(flight().degraded);
  // Some frames were read in a drain (late samples, the mid-drain command).
  std::size_t drained = 0;
  for (const protocol::CandumpRecord& r : parse(flight().log)) {
    protocol::TickPayload t;
    if (r.frame.id == 0x214 &&
        protocol::decode_tick(r.frame.data.data(), r.frame.dlc, t) == protocol::DecodeStatus::kOk)
      drained += t.drain_frames > 0 ? 1 : 0;
  }
  EXPECT_GE(drained, 1u);  // the lift-off command and sample 151, during the overrun
}

TEST_F(ExactReplay, EveryLoggedFrameIsReproducedBitForBit) {
  const sim::ExactReplayReport r = replay(flight().log);
  ASSERT_TRUE(r.ok) << r.error;
  for (const std::string& n : r.notes) std::printf("note: %s\n", n.c_str());
  std::printf("%s\n", sim::summary_line(r).c_str());
  EXPECT_EQ(r.live_ticks, 420u);
  EXPECT_EQ(r.mismatches, 0u) << (r.mismatch_ticks.empty() ? 0 : r.mismatch_ticks[0]);
  EXPECT_EQ(r.live_only, 0u);
  EXPECT_EQ(r.replay_only, 0u);
  EXPECT_EQ(r.frames_differing + r.frames_live_only + r.frames_replay_only, 0u);
  // Every tick the firmware published is compared (the outage's 6 published nothing).
  EXPECT_EQ(r.compared, flight().published);
  EXPECT_EQ(r.compared, 414u);
  EXPECT_EQ(r.frames_compared, 5 * r.compared + 1);  // + BinsStart
  EXPECT_TRUE(r.exact());
}

TEST_F(ExactReplay, ACorruptedSampleMakesTheReplayDiffer) {
  // Sample 330's rate +1 deg/s, re-encoded with a valid CRC: the log now
  // says the firmware read something it did not.
  std::vector<protocol::CandumpRecord> recs = parse(flight().log);
  bool done = false;
  int seen = 0;
  std::string text;
  for (protocol::CandumpRecord& r : recs) {
    protocol::GyroPayload g;
    if (!done && r.frame.id == 0x100 &&
        protocol::decode_gyro(r.frame.data.data(), r.frame.dlc, g) == protocol::DecodeStatus::kOk &&
        g.seq == 330 % 256 && ++seen == 2) {  // the second lap of the 8-bit sequence
      g.rate_dps[0] += 1.0;
      protocol::encode_gyro(g, r.frame.data.data(), 8);
      done = true;
    }
    text += candump_line(r.frame, r.t_ns);
  }
  ASSERT_TRUE(done);
  const sim::ExactReplayReport r = replay(text);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GT(r.mismatches, 0u);
  EXPECT_FALSE(r.exact());
}

TEST_F(ExactReplay, AWrongDrainCountInARecordMakesTheReplayDiffer) {
  // The tick that read the lift-off command and sample 151 in its drain:
  // claiming it read them before the drain applies the lift-off to sample
  // 151, one tick early.
  std::vector<protocol::CandumpRecord> recs = parse(flight().log);
  std::string text;
  bool seen_cmd = false, done = false;
  for (protocol::CandumpRecord& r : recs) {
    hal::Command c;
    if (r.frame.id == 0x300 &&
        protocol::decode_command(r.frame.data.data(), r.frame.dlc, c) == protocol::DecodeStatus::kOk &&
        c == hal::Command::kLiftoff)
      seen_cmd = true;
    protocol::TickPayload t;
    if (seen_cmd && !done && r.frame.id == 0x214 &&
        protocol::decode_tick(r.frame.data.data(), r.frame.dlc, t) == protocol::DecodeStatus::kOk) {
      EXPECT_EQ(t.drain_frames, 2u);  // the command and sample 151
      t.drain_frames = 0;
      protocol::encode_tick(t, r.frame.data.data(), 8);
      done = true;
    }
    text += candump_line(r.frame, r.t_ns);
  }
  ASSERT_TRUE(done);
  const sim::ExactReplayReport r = replay(text);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GT(r.mismatches, 0u);
}

TEST_F(ExactReplay, AChangedEstimateByteIsOneMismatch) {
  std::vector<protocol::CandumpRecord> recs = parse(flight().log);
  std::string text;
  int rates = 0;
  for (protocol::CandumpRecord& r : recs) {
    if (r.frame.id == 0x210 && ++rates == 200) r.frame.data[0] ^= 0x01;
    text += candump_line(r.frame, r.t_ns);
  }
  const sim::ExactReplayReport r = replay(text);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.mismatches, 1u);
  EXPECT_EQ(r.frames_differing, 1u);
}

TEST_F(ExactReplay, WithoutTheStartRecordThereIsNoExactReplay) {
  std::string text;
  for (const protocol::CandumpRecord& r : parse(flight().log)) {
    if (r.frame.id != 0x215) text += candump_line(r.frame, r.t_ns);
  }
  const std::vector<protocol::CandumpRecord> recs = parse(text);
  EXPECT_FALSE(sim::has_replay_records(recs, protocol::CanParams{}));
  const sim::ExactReplayReport r = sim::replay_candump_exact(recs, flight_params());
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("BinsStart"), std::string::npos);
}

// Frames logged before the firmware's socket existed are not the firmware's:
// the replay skips them (and says so) and is still exact.
TEST_F(ExactReplay, FramesLoggedBeforeTheFirmwareAreSkipped) {
  const std::vector<protocol::CandumpRecord> recs = parse(flight().log);
  std::string early;
  for (int i = 0; i < 3; ++i) {
    protocol::GyroPayload g;
    g.seq = static_cast<std::uint8_t>(200 + i);
    hal::CanFrame f;
    f.id = 0x100;
    f.dlc = static_cast<std::uint8_t>(protocol::encode_gyro(g, f.data.data(), 8));
    early += candump_line(f, recs.front().t_ns - 1'000'000'000 + i * 40'000'000);
  }
  const sim::ExactReplayReport r = replay(early + flight().log);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.exact()) << sim::summary_line(r);
  EXPECT_EQ(r.compared, flight().published);
  EXPECT_TRUE(std::any_of(r.notes.begin(), r.notes.end(), [](const std::string& n) {
    return n.find("3 frame(s) logged before") != std::string::npos;
  }));
}

// A forward step of the logger's clock (a realtime step under SocketCAN) mid
// flight: BinsStart is sent again with the new origin and the replay puts the
// later frames back on the firmware's base.
TEST(ExactReplayStep, AStepOfTheLoggersClockIsFollowed) {
  const Flight f = fly(200, 120);
  const std::vector<protocol::CandumpRecord> recs = parse(f.log);
  int starts = 0;
  for (const protocol::CandumpRecord& r : recs) starts += r.frame.id == 0x215 ? 1 : 0;
  EXPECT_EQ(starts, 2);
  const sim::ExactReplayReport r = sim::replay_candump_exact(recs, flight_params());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.exact()) << sim::summary_line(r);
  EXPECT_EQ(r.compared, 200u);
  EXPECT_EQ(r.frames_compared, 5u * 200u + 2u);
}

}  // namespace
}  // namespace bins
