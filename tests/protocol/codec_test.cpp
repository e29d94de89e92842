// Codec behaviour beyond the DBC layout: CRC, guards, NaN/saturation, error
// paths, arbitrary input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
    if (pr::decode_command(b, len, cmd) == pr::DecodeStatus::kOk) ADD_FAILURE() << "random command accepted";
  }
  // Only len == 8 (1/17 of the cases) can pass, then ~1/256 of them.
  EXPECT_LT(accepted, n / 17 / 256 * 3 + 5);
}
