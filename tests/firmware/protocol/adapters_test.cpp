// CanGyroInput / CanEstimateOutput over the in-memory sim bus: the same
// protocol code the firmware runs on SocketCAN.
#include <gtest/gtest.h>

#include <cmath>

#include "bins/protocol/can_estimate_output.hpp"
#include "bins/protocol/can_gyro_input.hpp"
#include "bins/protocol/codec.hpp"
#include "bins/sim/sim_can.hpp"
#include "bins/sim/sim_clock.hpp"

namespace pr = bins::protocol;
using bins::hal::CanFrame;
using bins::hal::Status;

namespace {

struct Rig {
  bins::sim::SimClock clock{1'000'000'000};
  bins::sim::SimCanBus bus{clock};
  pr::CanParams params{};
  bins::sim::SimCanBus::Port& sensor = bus.port(0);
  bins::sim::SimCanBus::Port& fw = bus.port(1);

  void send_gyro(std::uint8_t seq, double x = 1.0, std::uint32_t id = 0x100) {
    pr::GyroPayload g;
    g.rate_dps = {x, 2.0, -3.0};
    g.seq = seq;
    CanFrame f;
    f.id = id;
    f.dlc = std::uint8_t(pr::encode_gyro(g, f.data.data(), f.data.size()));
    ASSERT_EQ(sensor.send(f), Status::kOk);
  }
  void send_raw(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool error = false) {
    CanFrame f;
    f.id = id;
    f.error = error;
    f.dlc = std::uint8_t(bytes.size());
    std::size_t i = 0;
    for (auto b : bytes) f.data[i++] = b;
    ASSERT_EQ(sensor.send(f), Status::kOk);
  }
  void send_command(bins::hal::Command c) {
    CanFrame f;
    f.id = 0x300;
    f.dlc = std::uint8_t(pr::encode_command(c, f.data.data(), f.data.size()));
    ASSERT_EQ(sensor.send(f), Status::kOk);
  }
};

}  // namespace

TEST(CanGyroInput, DeliversSamplesWithTimestampAndSeq) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  bins::hal::GyroSample s;
  EXPECT_EQ(in.poll(s), Status::kEmpty);
  r.clock.advance(40'000'000);
  r.send_gyro(7, 12.34);
  ASSERT_EQ(in.poll(s), Status::kOk);
  EXPECT_EQ(s.t_ns, 1'040'000'000);
  EXPECT_EQ(s.seq, 7u);
  EXPECT_NEAR(s.rate_dps[0], 12.34, 0.005);
  EXPECT_NEAR(s.rate_dps[2], -3.0, 0.005);
  EXPECT_EQ(in.poll(s), Status::kEmpty);
  EXPECT_EQ(in.counters().samples_ok, 1u);
  EXPECT_EQ(in.counters().frames_received, 1u);
}

TEST(CanGyroInput, WidensSequenceAcrossWrapGapsDuplicatesAndReorder) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  const std::uint8_t seqs[] = {254, 255, 0, 3, 3, 2};
  const std::uint32_t want[] = {254, 255, 256, 259, 259, 258};
  for (auto q : seqs) r.send_gyro(q);
  for (auto w : want) {
    bins::hal::GyroSample s;
    ASSERT_EQ(in.poll(s), Status::kOk);
    EXPECT_EQ(s.seq, w);
  }
}

TEST(CanGyroInput, CountsBadCrc) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  pr::GyroPayload g;
  CanFrame f;
  f.id = 0x100;
  f.dlc = std::uint8_t(pr::encode_gyro(g, f.data.data(), 8));
  f.data[7] ^= 0xFF;
  r.sensor.send(f);
  bins::hal::GyroSample s;
  EXPECT_EQ(in.poll(s), Status::kEmpty);
  EXPECT_EQ(in.counters().bad_crc, 1u);
  EXPECT_EQ(in.counters().samples_ok, 0u);
}

TEST(CanGyroInput, CountsWrongDlc) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  r.send_raw(0x100, {1, 2, 3, 4, 5, 6, 7});
  bins::hal::GyroSample s;
  EXPECT_EQ(in.poll(s), Status::kEmpty);
  EXPECT_EQ(in.counters().bad_length, 1u);
}

TEST(CanGyroInput, CountsUnknownIdsAndExtendedFramesAndStillFindsTheSample) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  for (int i = 0; i < 100; ++i) r.send_raw(0x555, {0});
  CanFrame ext;
  ext.id = 0x100;  // right number, but 29-bit: not ours
  ext.extended = true;
  ext.dlc = 8;
  r.sensor.send(ext);
  r.send_gyro(1);
  bins::hal::GyroSample s;
  ASSERT_EQ(in.poll(s), Status::kOk);
  EXPECT_EQ(in.counters().unknown_id, 101u);
}

TEST(CanGyroInput, PollIsBoundedUnderAFlood) {
  Rig r;
  r.params.max_frames_per_poll = 50;
  pr::CanGyroInput in(r.fw, r.params);
  for (int i = 0; i < 120; ++i) r.send_raw(0x555, {0});
  r.send_gyro(1);
  bins::hal::GyroSample s;
  EXPECT_EQ(in.poll(s), Status::kEmpty);  // 50 frames read, stop
  EXPECT_EQ(in.counters().frames_received, 50u);
  EXPECT_EQ(in.poll(s), Status::kEmpty);
  ASSERT_EQ(in.poll(s), Status::kOk);  // 120 flood frames then the sample
  EXPECT_EQ(in.counters().unknown_id, 120u);
}

TEST(CanGyroInput, CountsBusErrorFrames) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  r.send_raw(0x40, {0, 0, 0, 0, 0, 0, 0, 0}, true);
  bins::hal::GyroSample s;
  EXPECT_EQ(in.poll(s), Status::kEmpty);
  EXPECT_EQ(in.counters().bus_errors, 1u);
}

TEST(CanGyroInput, ReportsBusDown) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  r.send_gyro(1);
  r.bus.set_down(true);
  bins::hal::GyroSample s;
  EXPECT_EQ(in.poll(s), Status::kDown);
  bins::hal::CommandEvent c;
  EXPECT_EQ(in.commands().poll(c), Status::kDown);
  r.bus.set_down(false);
  EXPECT_EQ(in.poll(s), Status::kOk);  // queued frame survives, like SocketCAN after up
}

TEST(CanGyroInput, CommandsAcceptedAndRejected) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  r.clock.advance(5);
  r.send_command(bins::hal::Command::kLiftoff);
  r.send_raw(0x300, {1, 0xB1, 0xFE, 0x00});  // bad CRC
  r.send_raw(0x300, {1, 0xB1, 0xFE});        // bad DLC
  r.send_gyro(1);
  r.send_command(bins::hal::Command::kResetToAlign);
  bins::hal::GyroSample s;
  ASSERT_EQ(in.poll(s), Status::kOk);  // commands before it are parked
  bins::hal::CommandEvent c;
  ASSERT_EQ(in.commands().poll(c), Status::kOk);
  EXPECT_EQ(c.command, bins::hal::Command::kLiftoff);
  EXPECT_EQ(c.t_ns, 1'000'000'005);
  ASSERT_EQ(in.commands().poll(c), Status::kOk);
  EXPECT_EQ(c.command, bins::hal::Command::kResetToAlign);
  EXPECT_EQ(in.commands().poll(c), Status::kEmpty);
  EXPECT_EQ(in.commands().counters().accepted, 2u);
  EXPECT_EQ(in.commands().counters().rejected, 2u);
}

TEST(CanGyroInput, CommandPollParksSamplesAndRingOverflowIsCounted) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  for (int i = 0; i < 20; ++i) r.send_gyro(std::uint8_t(i));
  bins::hal::CommandEvent c;
  EXPECT_EQ(in.commands().poll(c), Status::kEmpty);  // drained everything into the gyro ring
  bins::hal::GyroSample s;
  int n = 0;
  std::uint32_t first = 0;
  while (in.poll(s) == Status::kOk) {
    if (n++ == 0) first = s.seq;
  }
  EXPECT_EQ(n, 16);
  EXPECT_EQ(first, 4u);  // oldest dropped
  EXPECT_EQ(in.counters().dropped_overflow, 4u);
}

TEST(CanGyroInput, ConfiguredIdsAreUsed) {
  Rig r;
  r.params.gyro_id = 0x123;
  pr::CanGyroInput in(r.fw, r.params);
  r.send_gyro(1, 1.0, 0x100);
  r.send_gyro(2, 1.0, 0x123);
  bins::hal::GyroSample s;
  ASSERT_EQ(in.poll(s), Status::kOk);
  EXPECT_EQ(s.seq, 2u);
  EXPECT_EQ(in.counters().unknown_id, 1u);
}

TEST(CanEstimateOutput, PublishesTheEstimateFramesAndTheTickRecordAfterTheStartRecord) {
  Rig r;
  pr::CanEstimateOutput out(r.fw, r.params);
  bins::hal::EstimateMessage m;
  m.tick = 0x123;
  m.start_ns = 2'000'000'000;
  m.frames_read = 4096 + 17;
  m.drain_frames = 2;
  m.samples_polled = 300;
  m.rate_dps = {1.2345, -250.0, 0.0};
  m.sigma_dps = {0.0123, 0.02, 7.0};
  m.mode = 2;
  m.health = (1u << 3) | (1u << 14);
  m.visibility = 0x80000001u;
  m.slips = 1;
  m.overruns = 2;
  m.rejected_samples = 3;
  m.dropped_frames = 100000;
  m.has_sample = true;
  ASSERT_EQ(out.publish(m), Status::kOk);
  EXPECT_EQ(out.counters().published, 1u);
  CanFrame start;
  ASSERT_EQ(r.sensor.receive(start), Status::kOk);
  ASSERT_EQ(start.id, 0x215u);
  pr::StartPayload sp;
  ASSERT_EQ(pr::decode_start(start.data.data(), start.dlc, sp), pr::DecodeStatus::kOk);
  // The sim bus logs UTC: the rig's clock has UTC 0 at monotonic 1 s.
  EXPECT_EQ(sp.start_us, 1'000'000u);
  EXPECT_TRUE(sp.exact);
  EXPECT_EQ(sp.time_base, 0);
  CanFrame f[5];
  for (auto& x : f) ASSERT_EQ(r.sensor.receive(x), Status::kOk);
  EXPECT_EQ(r.sensor.receive(f[0]), Status::kEmpty);
  ASSERT_EQ(f[0].id, 0x210u);
  ASSERT_EQ(f[1].id, 0x211u);
  ASSERT_EQ(f[2].id, 0x212u);
  ASSERT_EQ(f[3].id, 0x213u);
  ASSERT_EQ(f[4].id, 0x214u);
  pr::TickPayload tk;
  ASSERT_EQ(pr::decode_tick(f[4].data.data(), f[4].dlc, tk), pr::DecodeStatus::kOk);
  EXPECT_EQ(tk.tick, 0x123u);
  EXPECT_EQ(tk.frames_read, 17u);
  EXPECT_EQ(tk.drain_frames, 2u);
  EXPECT_EQ(tk.samples, 300u % 256u);
  EXPECT_EQ(tk.slips, 1u);
  EXPECT_EQ(tk.overruns, 2u);
  EXPECT_FALSE(tk.tx_failed);
  EXPECT_FALSE(tk.input_error);
  pr::EstimatePayload e;
  ASSERT_EQ(pr::decode_rate(f[0].data.data(), f[0].dlc, e), pr::DecodeStatus::kOk);
  ASSERT_EQ(pr::decode_sigma(f[1].data.data(), f[1].dlc, e), pr::DecodeStatus::kOk);
  EXPECT_NEAR(e.rate_dps[0], 1.2345, 0.0005 + 1e-12);
  EXPECT_NEAR(e.rate_dps[1], -250.0, 0.0005);
  EXPECT_NEAR(e.sigma_dps[0], 0.0123, 0.00005);
  EXPECT_DOUBLE_EQ(e.sigma_dps[2], 6.5534);
  EXPECT_EQ(e.counter, 3);
  EXPECT_TRUE(e.valid);
  pr::StatusPayload s;
  ASSERT_EQ(pr::decode_status(f[2].data.data(), f[2].dlc, s), pr::DecodeStatus::kOk);
  EXPECT_EQ(s.mode, 2);
  EXPECT_EQ(s.counter, 3);
  EXPECT_EQ(s.health, (1u << 3) | (1u << 14));
  EXPECT_EQ(s.visibility, 0x80000001u);
  pr::CountersPayload c;
  ASSERT_EQ(pr::decode_counters(f[3].data.data(), f[3].dlc, c), pr::DecodeStatus::kOk);
  EXPECT_EQ(c.slips, 1u);
  EXPECT_EQ(c.rejected_samples, 3u);
  EXPECT_EQ(c.dropped_frames, 65535u);
  // Later publishes carry no BinsStart.
  ASSERT_EQ(out.publish(m), Status::kOk);
  ASSERT_EQ(r.sensor.receive(f[0]), Status::kOk);
  EXPECT_EQ(f[0].id, 0x210u);
}

TEST(CanEstimateOutput, ResendsARefusedStartRecord) {
  Rig r;
  pr::CanEstimateOutput out(r.fw, r.params);
  r.fw.set_tx_full(true);
  EXPECT_EQ(out.publish(bins::hal::EstimateMessage{}), Status::kTxFull);
  r.fw.set_tx_full(false);
  ASSERT_EQ(out.publish(bins::hal::EstimateMessage{}), Status::kOk);
  CanFrame f;
  ASSERT_EQ(r.sensor.receive(f), Status::kOk);
  EXPECT_EQ(f.id, 0x215u);
}

TEST(CanEstimateOutput, StartRecordIsInexactOffAMicrosecond) {
  Rig r;
  pr::CanEstimateOutput out(r.fw, r.params);
  bins::hal::EstimateMessage m;
  m.start_ns = 1'000'000'500;  // not a whole microsecond on the logger's base
  ASSERT_EQ(out.publish(m), Status::kOk);
  CanFrame f;
  ASSERT_EQ(r.sensor.receive(f), Status::kOk);
  pr::StartPayload sp;
  ASSERT_EQ(pr::decode_start(f.data.data(), f.dlc, sp), pr::DecodeStatus::kOk);
  EXPECT_FALSE(sp.exact);
  // aligned_start() is the next whole microsecond of the logger's base.
  EXPECT_EQ(pr::aligned_start(1'000'000'500, r.fw), 1'000'001'000);
  EXPECT_EQ(pr::aligned_start(1'000'001'000, r.fw), 1'000'001'000);
}

TEST(CanEstimateOutput, CountsTxFull) {
  Rig r;
  pr::CanEstimateOutput out(r.fw, r.params);
  r.fw.set_tx_full(true);
  EXPECT_EQ(out.publish(bins::hal::EstimateMessage{}), Status::kTxFull);
  EXPECT_EQ(out.counters().tx_full, 1u);
  EXPECT_EQ(out.counters().published, 0u);
  EXPECT_EQ(r.sensor.queued(), 0u);
  r.fw.set_tx_full(false);
  EXPECT_EQ(out.publish(bins::hal::EstimateMessage{}), Status::kOk);
  EXPECT_EQ(out.counters().published, 1u);
}

TEST(CanEstimateOutput, CountsDown) {
  Rig r;
  pr::CanEstimateOutput out(r.fw, r.params);
  r.bus.set_down(true);
  EXPECT_EQ(out.publish(bins::hal::EstimateMessage{}), Status::kDown);
  EXPECT_EQ(out.counters().tx_down, 1u);
}

TEST(SimCanBus, FullRingDropsAndCounts) {
  Rig r;
  for (std::size_t i = 0; i < bins::sim::SimCanBus::kRingFrames + 3; ++i) r.send_raw(0x1, {0});
  EXPECT_EQ(r.fw.counters().rx_dropped, 3u);
  EXPECT_EQ(r.fw.queued(), bins::sim::SimCanBus::kRingFrames);
  CanFrame big;
  big.dlc = 9;
  EXPECT_EQ(r.sensor.send(big), Status::kInvalid);
}

TEST(CanGyroInput, SampleWaitingIgnoresALeftoverSample) {
  Rig r;
  pr::CanGyroInput in(r.fw, r.params);
  r.send_gyro(1);  // stamped 1.000 s: left over
  EXPECT_TRUE(in.sample_waiting(0));
  EXPECT_FALSE(in.sample_waiting(1'020'000'000));
  r.clock.advance(40'000'000);
  r.send_gyro(2);  // stamped 1.040 s
  EXPECT_TRUE(in.sample_waiting(1'020'000'000));
  bins::hal::GyroSample s;
  ASSERT_EQ(in.poll(s), Status::kOk);
  EXPECT_EQ(s.seq, 1u);  // both delivered, in order
  ASSERT_EQ(in.poll(s), Status::kOk);
  EXPECT_EQ(s.seq, 2u);
}
