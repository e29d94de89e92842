// Codec behaviour beyond the DBC layout: CRC, guards, NaN/saturation, error
// paths, arbitrary input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "bins/protocol/codec.hpp"

namespace pr = bins::protocol;
using bins::hal::Command;

TEST(Crc8, SaeJ1850CheckValue) {
  // Standard check value of CRC-8/SAE-J1850 over "123456789" is 0x4B; our
  // crc8() prepends the data id, so feed '1' as the id and the rest as bytes.
  const std::uint8_t rest[] = {'2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(pr::crc8('1', rest, sizeof rest), 0x4B);
}

TEST(Codec, GyroRoundTripAndResolution) {
  pr::GyroPayload in;
  in.rate_dps = {123.456, -299.994, 0.004};
  in.seq = 200;
  pr::Payload b{};
  ASSERT_EQ(pr::encode_gyro(in, b.data(), b.size()), 8u);
  pr::GyroPayload out;
  ASSERT_EQ(pr::decode_gyro(b.data(), 8, out), pr::DecodeStatus::kOk);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(out.rate_dps[a], in.rate_dps[a], 0.005);
  EXPECT_EQ(out.seq, 200);
}

TEST(Codec, GyroNaNAndSaturation) {
  pr::GyroPayload in;
  in.rate_dps = {std::nan(""), 1e9, -1e9};
  pr::Payload b{};
  pr::encode_gyro(in, b.data(), b.size());
  pr::GyroPayload out;
  ASSERT_EQ(pr::decode_gyro(b.data(), 8, out), pr::DecodeStatus::kOk);
  EXPECT_TRUE(std::isnan(out.rate_dps[0]));
  EXPECT_DOUBLE_EQ(out.rate_dps[1], 327.67);
  EXPECT_DOUBLE_EQ(out.rate_dps[2], -327.67);
}

TEST(Codec, GyroWrongLengthRejected) {
  pr::Payload b{};
  pr::encode_gyro(pr::GyroPayload{}, b.data(), b.size());
  pr::GyroPayload out;
  for (std::size_t n : {0u, 1u, 7u}) EXPECT_EQ(pr::decode_gyro(b.data(), n, out), pr::DecodeStatus::kBadLength);
  EXPECT_EQ(pr::decode_gyro(b.data(), 9, out), pr::DecodeStatus::kBadLength);
  EXPECT_EQ(pr::decode_gyro(nullptr, 8, out), pr::DecodeStatus::kBadLength);
}

TEST(Codec, EveryGyroSingleBitFlipIsCaughtByTheCrc) {
  pr::GyroPayload in;
  in.rate_dps = {10.0, -20.0, 30.0};
  in.seq = 5;
  pr::Payload b{};
  pr::encode_gyro(in, b.data(), b.size());
  for (int bit = 0; bit < 64; ++bit) {
    pr::Payload c = b;
    c[std::size_t(bit / 8)] ^= std::uint8_t(1u << (bit % 8));
    pr::GyroPayload out;
    EXPECT_EQ(pr::decode_gyro(c.data(), 8, out), pr::DecodeStatus::kBadCrc) << bit;
  }
}

TEST(Codec, EncodeRefusesSmallBuffer) {
  std::uint8_t b[7];
  EXPECT_EQ(pr::encode_gyro(pr::GyroPayload{}, b, sizeof b), 0u);
  EXPECT_EQ(pr::encode_rate(pr::EstimatePayload{}, b, sizeof b), 0u);
  EXPECT_EQ(pr::encode_command(Command::kLiftoff, b, 3), 0u);
  EXPECT_EQ(pr::encode_command(Command::kLiftoff, nullptr, 8), 0u);
}

TEST(Codec, EstimateRoundTripNaNAndSigmaSaturation) {
  pr::EstimatePayload in;
  in.rate_dps = {299.9995, -0.0004, std::nan("")};
  in.sigma_dps = {0.01234, 100.0, std::nan("")};
  in.counter = 13;
  in.valid = true;
  pr::Payload r{}, s{};
  ASSERT_EQ(pr::encode_rate(in, r.data(), r.size()), 8u);
  ASSERT_EQ(pr::encode_sigma(in, s.data(), s.size()), 8u);
  pr::EstimatePayload out;
  ASSERT_EQ(pr::decode_rate(r.data(), 8, out), pr::DecodeStatus::kOk);
  ASSERT_EQ(pr::decode_sigma(s.data(), 8, out), pr::DecodeStatus::kOk);
  EXPECT_NEAR(out.rate_dps[0], 299.9995, 0.0005);
  EXPECT_NEAR(out.rate_dps[1], 0.0, 0.0005);
  EXPECT_TRUE(std::isnan(out.rate_dps[2]));
  EXPECT_NEAR(out.sigma_dps[0], 0.01234, 0.00005);
  EXPECT_DOUBLE_EQ(out.sigma_dps[1], 6.5534);
  EXPECT_TRUE(std::isnan(out.sigma_dps[2]));
  EXPECT_EQ(out.counter, 13);
  EXPECT_TRUE(out.valid);
  s[0] ^= 1;
  EXPECT_EQ(pr::decode_sigma(s.data(), 8, out), pr::DecodeStatus::kBadCrc);
}

TEST(Codec, StatusAndCountersSaturate) {
  pr::StatusPayload st{3, 9, 0x7FFF, 0xDEADBEEF};
  pr::Payload b{};
  pr::encode_status(st, b.data(), b.size());
  pr::StatusPayload o;
  ASSERT_EQ(pr::decode_status(b.data(), 8, o), pr::DecodeStatus::kOk);
  EXPECT_EQ(o.mode, 3);
  EXPECT_EQ(o.counter, 9);
  EXPECT_EQ(o.health, 0x7FFF);
  EXPECT_EQ(o.visibility, 0xDEADBEEFu);
  b[3] ^= 0x10;
  EXPECT_EQ(pr::decode_status(b.data(), 8, o), pr::DecodeStatus::kBadCrc);
  pr::CountersPayload c{70000, 1, 65535, 65536};
  pr::encode_counters(c, b.data(), b.size());
  pr::CountersPayload co;
  ASSERT_EQ(pr::decode_counters(b.data(), 8, co), pr::DecodeStatus::kOk);
  EXPECT_EQ(co.slips, 65535u);
  EXPECT_EQ(co.overruns, 1u);
  EXPECT_EQ(co.rejected_samples, 65535u);
  EXPECT_EQ(co.dropped_frames, 65535u);
}

TEST(Codec, StatusCarriesEighteenHealthBitsAndTwoModeBits) {
  pr::StatusPayload st{3, 15, 0x3FFFFu, 0x01234567u};
  pr::Payload b{};
  ASSERT_EQ(pr::encode_status(st, b.data(), b.size()), 8u);
  pr::StatusPayload o;
  ASSERT_EQ(pr::decode_status(b.data(), 8, o), pr::DecodeStatus::kOk);
  EXPECT_EQ(o.mode, 3);
  EXPECT_EQ(o.counter, 15);
  EXPECT_EQ(o.health, 0x3FFFFu);  // bits 15..17 (free for new health bits) survive
  EXPECT_EQ(o.visibility, 0x01234567u);
  // Bits beyond the fields do not spill into their neighbours.
  pr::StatusPayload wide{0xFF, 0xFF, 0xFFFFFFFFu, 0};
  pr::encode_status(wide, b.data(), b.size());
  ASSERT_EQ(pr::decode_status(b.data(), 8, o), pr::DecodeStatus::kOk);
  EXPECT_EQ(o.mode, 3);
  EXPECT_EQ(o.counter, 15);
  EXPECT_EQ(o.health, 0x3FFFFu);
  EXPECT_EQ(o.visibility, 0u);
  pr::StatusPayload one{0, 0, 1u << 17, 0};
  pr::encode_status(one, b.data(), b.size());
  EXPECT_EQ(b[2], 0x80);  // Health bit 17 is frame bit 23
}

TEST(Codec, TickRecordWrapsItsCountersAndSaturatesTheDrainCount) {
  pr::TickPayload t;
  t.tick = 4097;          // mod 4096
  t.frames_read = 70000;  // mod 4096
  t.drain_frames = 300;   // saturates at 255
  t.samples = 257;        // mod 256
  t.slips = 4096 + 7;     // mod 4096
  t.overruns = 5;         // mod 4
  t.tx_failed = true;
  t.input_error = false;
  pr::Payload b{};
  ASSERT_EQ(pr::encode_tick(t, b.data(), b.size()), 8u);
  pr::TickPayload o;
  ASSERT_EQ(pr::decode_tick(b.data(), 8, o), pr::DecodeStatus::kOk);
  EXPECT_EQ(o.tick, 1u);
  EXPECT_EQ(o.frames_read, 70000u % 4096u);
  EXPECT_EQ(o.drain_frames, 255u);
  EXPECT_EQ(o.samples, 1u);
  EXPECT_EQ(o.slips, 7u);
  EXPECT_EQ(o.overruns, 1u);
  EXPECT_TRUE(o.tx_failed);
  EXPECT_FALSE(o.input_error);
  b[3] ^= 0x01;
  EXPECT_EQ(pr::decode_tick(b.data(), 8, o), pr::DecodeStatus::kBadCrc);
  EXPECT_EQ(pr::decode_tick(b.data(), 7, o), pr::DecodeStatus::kBadLength);
}

TEST(Codec, StartRecordCarriesMicrosecondsToTheYear2100) {
  pr::StartPayload st;
  st.start_us = 4'102'444'800'000'000ull;  // 2100-01-01T00:00:00Z
  st.time_base = 5;
  st.exact = true;
  pr::Payload b{};
  ASSERT_EQ(pr::encode_start(st, b.data(), b.size()), 8u);
  pr::StartPayload o;
  ASSERT_EQ(pr::decode_start(b.data(), 8, o), pr::DecodeStatus::kOk);
  EXPECT_EQ(o.start_us, st.start_us);
  EXPECT_EQ(o.time_base, 5);
  EXPECT_TRUE(o.exact);
  b[0] ^= 0x01;
  EXPECT_EQ(pr::decode_start(b.data(), 8, o), pr::DecodeStatus::kBadCrc);
}

TEST(Codec, CommandRoundTrip) {
  for (Command c : {Command::kLiftoff, Command::kResetToAlign}) {
    pr::Payload b{};
    ASSERT_EQ(pr::encode_command(c, b.data(), b.size()), 4u);
    Command out = Command::kNone;
    ASSERT_EQ(pr::decode_command(b.data(), 4, out), pr::DecodeStatus::kOk);
    EXPECT_EQ(out, c);
  }
}

// A single corrupted frame cannot trigger a command: every 1- and 2-bit flip of
// a valid command frame is rejected.
TEST(Codec, CommandGuardRejectsEveryOneAndTwoBitCorruption) {
  for (Command c : {Command::kLiftoff, Command::kResetToAlign}) {
    pr::Payload b{};
    pr::encode_command(c, b.data(), b.size());
    for (int i = 0; i < 32; ++i) {
      for (int j = i; j < 32; ++j) {
        pr::Payload x = b;
        x[std::size_t(i / 8)] ^= std::uint8_t(1u << (i % 8));
        if (j != i) x[std::size_t(j / 8)] ^= std::uint8_t(1u << (j % 8));
        Command out = Command::kNone;
        EXPECT_NE(pr::decode_command(x.data(), 4, out), pr::DecodeStatus::kOk) << i << "," << j;
        EXPECT_EQ(out, Command::kNone);
      }
    }
  }
}

TEST(Codec, CommandErrorPaths) {
  pr::Payload b{};
  pr::encode_command(Command::kLiftoff, b.data(), b.size());
  Command out = Command::kNone;
  EXPECT_EQ(pr::decode_command(b.data(), 3, out), pr::DecodeStatus::kBadLength);
  EXPECT_EQ(pr::decode_command(b.data(), 8, out), pr::DecodeStatus::kBadLength);
  // Wrong key with a CRC recomputed over it: caught by the key check.
  pr::Payload k = b;
  k[1] = 0xB2;
  k[3] = pr::crc8(0x04, k.data(), 3);
  EXPECT_EQ(pr::decode_command(k.data(), 4, out), pr::DecodeStatus::kBadKey);
  // Unknown code with matching inverse and CRC.
  pr::Payload u = b;
  u[0] = 7;
  u[2] = std::uint8_t(~7);
  u[3] = pr::crc8(0x04, u.data(), 3);
  EXPECT_EQ(pr::decode_command(u.data(), 4, out), pr::DecodeStatus::kBadCode);
  // A gyro frame's CRC scheme cannot validate a command (different data id).
  pr::Payload g = b;
  g[3] = pr::crc8(0x01, g.data(), 3);
  EXPECT_EQ(pr::decode_command(g.data(), 4, out), pr::DecodeStatus::kBadCrc);
  EXPECT_EQ(out, Command::kNone);
}

// Arbitrary bytes and lengths: never crashes, and random 8-byte frames
// essentially never pass the CRC (expected ~1/256).
TEST(Codec, RandomInputIsSafe) {
  std::mt19937 rng(3);
  int accepted = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    std::uint8_t b[16];
    for (auto& x : b) x = std::uint8_t(rng());
    const std::size_t len = rng() % 17;
    pr::GyroPayload g;
    pr::EstimatePayload e;
    pr::StatusPayload s;
    pr::CountersPayload c;
    Command cmd = Command::kNone;
    if (pr::decode_gyro(b, len, g) == pr::DecodeStatus::kOk) ++accepted;
    (void)pr::decode_rate(b, len, e);
    (void)pr::decode_sigma(b, len, e);
    (void)pr::decode_status(b, len, s);
    (void)pr::decode_counters(b, len, c);
    pr::TickPayload tk;
    pr::StartPayload sp;
    (void)pr::decode_tick(b, len, tk);
    (void)pr::decode_start(b, len, sp);
    if (pr::decode_command(b, len, cmd) == pr::DecodeStatus::kOk) ADD_FAILURE() << "random command accepted";
  }
  // Only len == 8 (1/17 of the cases) can pass, then ~1/256 of them.
  EXPECT_LT(accepted, n / 17 / 256 * 3 + 5);
}

// The per-message encoders/decoders are compile-time specialisations of the
// generic signal primitives (get_raw/put_raw/phys_to_raw/raw_to_phys, crc8):
// they must agree with them bit for bit on any value, including rounding
// ties, the range limits, NaN, infinities and signed zeros.
namespace {
std::uint64_t nan_marker(const pr::SignalDef& s) {
  return s.is_signed ? (1ull << (s.length - 1)) : (s.length >= 64 ? ~0ull : (1ull << s.length) - 1);
}
// Frame of message m built with the generic primitives from per-signal raws.
pr::Payload generic_frame(pr::Message m, const std::vector<std::uint64_t>& raws) {
  const auto& d = pr::message_def(m);
  pr::Payload b{};
  for (std::size_t i = 0; i < raws.size(); ++i) pr::put_raw(b.data(), d.signals[i], raws[i]);
  if (d.data_id != 0) b[d.dlc - 1u] = pr::crc8(d.data_id, b.data(), d.dlc - 1u);
  return b;
}
std::uint64_t generic_raw(const pr::SignalDef& s, double v) {
  return std::isnan(v) ? nan_marker(s) : pr::phys_to_raw(s, v);
}
double generic_phys(const pr::SignalDef& s, const std::uint8_t* b) {
  const std::uint64_t raw = pr::get_raw(b, s);
  return raw == nan_marker(s) ? std::nan("") : pr::raw_to_phys(s, raw);
}
bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }
// Values around every interesting point of a signal: random over twice its
// range, exact rounding ties, the limits, and the special values.
std::vector<double> probe_values(const pr::SignalDef& s, std::mt19937_64& rng) {
  std::vector<double> v = {0.0,
                           -0.0,
                           s.min,
                           s.max,
                           s.min - s.factor,
                           s.max + s.factor,
                           1e300,
                           -1e300,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::nan(""),
                           s.factor * 0.5,
                           -s.factor * 0.5,
                           s.factor * 1.5,
                           -s.factor * 2.5};
  std::uniform_real_distribution<double> u(2 * s.min - 1.0, 2 * s.max + 1.0);
  std::uniform_int_distribution<int> k(-70000, 70000);
  for (int i = 0; i < 3000; ++i) {
    v.push_back(u(rng));
    v.push_back((k(rng) + 0.5) * s.factor + s.offset);
  }
  return v;
}
}  // namespace

// phys_to_raw against the plain formula, clamp(llround((v - offset) / factor),
// raw(min), raw(max)), for every signal, on the values next to and at its
// limits (the rounding alone must keep them in range) and random ones.
TEST(Codec, PhysToRawIsTheClampedRoundedRawAtTheLimits) {
  std::mt19937_64 rng(13);
  int checked = 0;
  for (std::size_t m = 0; m < pr::kNumMessages; ++m) {
    const auto& d = pr::message_def(static_cast<pr::Message>(m));
    for (std::size_t i = 0; i < d.num_signals; ++i) {
      const pr::SignalDef& s = d.signals[i];
      const auto raw_of = [&](double v) { return std::llround((v - s.offset) / s.factor); };
      const long long lo = raw_of(s.min), hi = raw_of(s.max);
      const std::uint64_t bits = s.length >= 64 ? ~0ull : (1ull << s.length) - 1;
      std::vector<double> v = {s.min,
                               s.max,
                               std::nextafter(s.min, s.max),
                               std::nextafter(s.max, s.min),
                               s.min + 0.4999 * s.factor,
                               s.max - 0.4999 * s.factor,
                               s.min + 0.5 * s.factor,
                               s.max - 0.5 * s.factor,
                               std::nextafter(s.min, -1e300),
                               std::nextafter(s.max, 1e300)};
      std::uniform_real_distribution<double> u(s.min, s.max);
      for (int k = 0; k < 200; ++k) v.push_back(u(rng));
      for (double x : v) {
        const long long want = std::clamp(raw_of(x), lo, hi);
        ASSERT_EQ(pr::phys_to_raw(s, x), static_cast<std::uint64_t>(want) & bits) << s.name << " at " << x;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 30 * 210);
}

TEST(Codec, EncodersAgreeWithTheGenericPrimitives) {
  std::mt19937_64 rng(11);
  const auto& gd = pr::message_def(pr::Message::kGyro);
  const auto& rd = pr::message_def(pr::Message::kRate);
  const auto& sd = pr::message_def(pr::Message::kSigma);
  int checked = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const auto gv = probe_values(gd.signals[axis], rng);
    const auto rv = probe_values(rd.signals[axis], rng);
    const auto sv = probe_values(sd.signals[axis], rng);
    for (std::size_t i = 0; i < gv.size(); ++i) {
      pr::GyroPayload g;
      g.rate_dps = {gv[i], gv[(i * 7) % gv.size()], gv[(i * 13) % gv.size()]};
      g.rate_dps[static_cast<std::size_t>(axis)] = gv[i];
      g.seq = static_cast<std::uint8_t>(i);
      pr::Payload b{};
      ASSERT_EQ(pr::encode_gyro(g, b.data(), b.size()), 8u);
      std::vector<std::uint64_t> raws;
      for (int a = 0; a < 3; ++a) raws.push_back(generic_raw(gd.signals[a], g.rate_dps[static_cast<std::size_t>(a)]));
      raws.push_back(g.seq);
      ASSERT_EQ(b, generic_frame(pr::Message::kGyro, raws)) << "gyro value " << gv[i];

      pr::EstimatePayload e;
      e.rate_dps = {rv[i], rv[(i * 5) % rv.size()], rv[(i * 11) % rv.size()]};
      e.sigma_dps = {sv[i], sv[(i * 3) % sv.size()], sv[(i * 17) % sv.size()]};
      e.counter = static_cast<std::uint8_t>(i);  // bits above 4 are dropped
      e.valid = (i & 1u) != 0;
      ASSERT_EQ(pr::encode_rate(e, b.data(), b.size()), 8u);
      raws.clear();
      for (int a = 0; a < 3; ++a) raws.push_back(generic_raw(rd.signals[a], e.rate_dps[static_cast<std::size_t>(a)]));
      raws.push_back(e.counter & 0xFu);
      ASSERT_EQ(b, generic_frame(pr::Message::kRate, raws)) << "rate value " << rv[i];
      ASSERT_EQ(pr::encode_sigma(e, b.data(), b.size()), 8u);
      raws.clear();
      for (int a = 0; a < 3; ++a) raws.push_back(generic_raw(sd.signals[a], e.sigma_dps[static_cast<std::size_t>(a)]));
      raws.push_back(e.counter & 0xFu);
      raws.push_back(e.valid ? 1u : 0u);
      ASSERT_EQ(b, generic_frame(pr::Message::kSigma, raws)) << "sigma value " << sv[i];
      ++checked;
    }
  }
  std::uniform_int_distribution<std::uint32_t> u32;
  for (int i = 0; i < 5000; ++i) {
    pr::StatusPayload st{static_cast<std::uint8_t>(u32(rng)), static_cast<std::uint8_t>(u32(rng)),
                         u32(rng) >> (u32(rng) % 16), u32(rng)};
    pr::Payload b{};
    ASSERT_EQ(pr::encode_status(st, b.data(), b.size()), 8u);
    ASSERT_EQ(b, generic_frame(pr::Message::kStatus,
                               {st.mode & 0x3u, st.counter & 0xFu, st.health & 0x3FFFFu, st.visibility}));
    pr::TickPayload tk{u32(rng), u32(rng), u32(rng) >> (u32(rng) % 32), u32(rng),
                       u32(rng), u32(rng), (u32(rng) & 1u) != 0,        (u32(rng) & 1u) != 0};
    ASSERT_EQ(pr::encode_tick(tk, b.data(), b.size()), 8u);
    ASSERT_EQ(b, generic_frame(pr::Message::kTick,
                               {tk.tick & 0xFFFu, tk.frames_read & 0xFFFu,
                                tk.drain_frames > 255u ? 255u : tk.drain_frames, tk.samples & 0xFFu, tk.slips & 0xFFFu,
                                tk.overruns & 0x3u, tk.tx_failed ? 1u : 0u, tk.input_error ? 1u : 0u}));
    pr::StartPayload sp{(std::uint64_t(u32(rng)) << 32 | u32(rng)) >> (u32(rng) % 16),
                        static_cast<std::uint8_t>(u32(rng)), (u32(rng) & 1u) != 0};
    ASSERT_EQ(pr::encode_start(sp, b.data(), b.size()), 8u);
    ASSERT_EQ(b, generic_frame(pr::Message::kStart,
                               {sp.start_us & ((1ull << 52) - 1), sp.time_base & 0x7u, sp.exact ? 1u : 0u}));
    pr::CountersPayload c{u32(rng) >> (u32(rng) % 32), u32(rng) >> 15, u32(rng) >> 16, u32(rng) >> (u32(rng) % 32)};
    auto sat = [](std::uint32_t v) -> std::uint64_t { return v > 0xFFFFu ? 0xFFFFu : v; };
    ASSERT_EQ(pr::encode_counters(c, b.data(), b.size()), 8u);
    ASSERT_EQ(b, generic_frame(pr::Message::kCounters,
                               {sat(c.slips), sat(c.overruns), sat(c.rejected_samples), sat(c.dropped_frames)}));
  }
  EXPECT_GT(checked, 3 * 6000);
}

TEST(Codec, DecodersAgreeWithTheGenericPrimitives) {
  std::mt19937_64 rng(12);
  int decoded = 0;
  for (int i = 0; i < 20000; ++i) {
    pr::Payload b{};
    const std::uint64_t w = rng();
    for (std::size_t k = 0; k < 8; ++k) b[k] = static_cast<std::uint8_t>(w >> (8 * k));
    if (i % 50 == 0) {  // NaN markers on every axis
      b = {0x00, 0x80, 0x00, 0x80, 0x00, 0x80, b[6], b[7]};
    }
    for (pr::Message m : {pr::Message::kGyro, pr::Message::kRate, pr::Message::kSigma, pr::Message::kStatus,
                          pr::Message::kCounters, pr::Message::kTick, pr::Message::kStart}) {
      const auto& d = pr::message_def(m);
      pr::Payload f = b;
      if (d.data_id != 0) f[7] = pr::crc8(d.data_id, f.data(), 7);
      const auto* s = d.signals;
      switch (m) {
        case pr::Message::kGyro: {
          pr::GyroPayload o;
          ASSERT_EQ(pr::decode_gyro(f.data(), 8, o), pr::DecodeStatus::kOk);
          for (std::size_t a = 0; a < 3; ++a) ASSERT_TRUE(same_double(o.rate_dps[a], generic_phys(s[a], f.data())));
          ASSERT_EQ(o.seq, pr::get_raw(f.data(), s[3]));
          break;
        }
        case pr::Message::kRate: {
          pr::EstimatePayload o;
          ASSERT_EQ(pr::decode_rate(f.data(), 8, o), pr::DecodeStatus::kOk);
          for (std::size_t a = 0; a < 3; ++a) ASSERT_TRUE(same_double(o.rate_dps[a], generic_phys(s[a], f.data())));
          ASSERT_EQ(o.counter, pr::get_raw(f.data(), s[3]));
          break;
        }
        case pr::Message::kSigma: {
          pr::EstimatePayload o;
          ASSERT_EQ(pr::decode_sigma(f.data(), 8, o), pr::DecodeStatus::kOk);
          for (std::size_t a = 0; a < 3; ++a) ASSERT_TRUE(same_double(o.sigma_dps[a], generic_phys(s[a], f.data())));
          ASSERT_EQ(o.counter, pr::get_raw(f.data(), s[3]));
          ASSERT_EQ(o.valid, pr::get_raw(f.data(), s[4]) != 0);
          break;
        }
        case pr::Message::kStatus: {
          pr::StatusPayload o;
          ASSERT_EQ(pr::decode_status(f.data(), 8, o), pr::DecodeStatus::kOk);
          ASSERT_EQ(o.mode, pr::get_raw(f.data(), s[0]));
          ASSERT_EQ(o.counter, pr::get_raw(f.data(), s[1]));
          ASSERT_EQ(o.health, pr::get_raw(f.data(), s[2]));
          ASSERT_EQ(o.visibility, pr::get_raw(f.data(), s[3]));
          break;
        }
        case pr::Message::kTick: {
          pr::TickPayload o;
          ASSERT_EQ(pr::decode_tick(f.data(), 8, o), pr::DecodeStatus::kOk);
          ASSERT_EQ(o.tick, pr::get_raw(f.data(), s[0]));
          ASSERT_EQ(o.frames_read, pr::get_raw(f.data(), s[1]));
          ASSERT_EQ(o.drain_frames, pr::get_raw(f.data(), s[2]));
          ASSERT_EQ(o.samples, pr::get_raw(f.data(), s[3]));
          ASSERT_EQ(o.slips, pr::get_raw(f.data(), s[4]));
          ASSERT_EQ(o.overruns, pr::get_raw(f.data(), s[5]));
          ASSERT_EQ(o.tx_failed, pr::get_raw(f.data(), s[6]) != 0);
          ASSERT_EQ(o.input_error, pr::get_raw(f.data(), s[7]) != 0);
          break;
        }
        case pr::Message::kStart: {
          pr::StartPayload o;
          ASSERT_EQ(pr::decode_start(f.data(), 8, o), pr::DecodeStatus::kOk);
          ASSERT_EQ(o.start_us, pr::get_raw(f.data(), s[0]));
          ASSERT_EQ(o.time_base, pr::get_raw(f.data(), s[1]));
          ASSERT_EQ(o.exact, pr::get_raw(f.data(), s[2]) != 0);
          break;
        }
        default: {
          pr::CountersPayload o;
          ASSERT_EQ(pr::decode_counters(f.data(), 8, o), pr::DecodeStatus::kOk);
          ASSERT_EQ(o.slips, pr::get_raw(f.data(), s[0]));
          ASSERT_EQ(o.overruns, pr::get_raw(f.data(), s[1]));
          ASSERT_EQ(o.rejected_samples, pr::get_raw(f.data(), s[2]));
          ASSERT_EQ(o.dropped_frames, pr::get_raw(f.data(), s[3]));
          break;
        }
      }
      ++decoded;
      // A CRC that does not match is refused, whatever the contents.
      if (d.data_id != 0) {
        f[7] = static_cast<std::uint8_t>(f[7] ^ (1u + (i % 255)));
        pr::GyroPayload g;
        pr::EstimatePayload e;
        pr::StatusPayload st;
        pr::TickPayload tk;
        pr::StartPayload sp;
        const pr::DecodeStatus r = m == pr::Message::kGyro    ? pr::decode_gyro(f.data(), 8, g)
                                   : m == pr::Message::kSigma ? pr::decode_sigma(f.data(), 8, e)
                                   : m == pr::Message::kTick  ? pr::decode_tick(f.data(), 8, tk)
                                   : m == pr::Message::kStart ? pr::decode_start(f.data(), 8, sp)
                                                              : pr::decode_status(f.data(), 8, st);
        ASSERT_EQ(r, pr::DecodeStatus::kBadCrc);
      }
    }
  }
  EXPECT_EQ(decoded, 7 * 20000);
}
