// The restart record's codec: a round trip, and one test per decode error.
#include "bins/executive/restart_record.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace bins {
namespace {

constexpr hal::BootId kBoot{{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}};
constexpr hal::MonoNs kNow = 500'000'000'000;  // 500 s after boot
constexpr double kMaxAge = 3600.0;

RestartRecord sample_record() {
  RestartRecord r;
  r.boot_id = kBoot;
  r.liftoff_ns = 400'000'000'000;
  r.sensor_origin_ns = 330'000'000'000;
  r.filter = FilterKind::kFlight;
  r.has_alignment = true;
  r.align.bias_dps = Vec3(0.41, -0.27, 0.013);
  r.align.drift = Vec3(0.001, -0.002, 0.0);
  r.align.bias_var_dps2 = Vec3(1e-5, 2e-5, 3e-5);
  r.align.drift_var = Vec3(1e-6, 1e-6, 1e-6);
  r.align.bias_drift_cov = Vec3(-1e-6, 2e-6, 0.0);
  return r;
}

std::array<std::uint8_t, kRestartRecordBytes> encoded(const RestartRecord& r) {
  std::array<std::uint8_t, kRestartRecordBytes> b{};
  EXPECT_EQ(encode_restart_record(r, b.data(), b.size()), kRestartRecordBytes);
  return b;
}

// Re-seals bytes after an edit, so the check under test is not the CRC's.
void reseal(std::array<std::uint8_t, kRestartRecordBytes>& b) {
  const std::uint32_t c = crc32_ieee(b.data(), kRestartRecordBytes - 4);
  for (std::size_t i = 0; i < 4; ++i) b[kRestartRecordBytes - 4 + i] = static_cast<std::uint8_t>(c >> (8 * i));
}

RecordStatus decode(const std::array<std::uint8_t, kRestartRecordBytes>& b, hal::MonoNs now = kNow) {
  RestartRecord out;
  return decode_restart_record(b.data(), b.size(), kBoot, now, kMaxAge, out);
}

TEST(RestartRecord, Crc32IsTheIeeeCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32_ieee(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
}

TEST(RestartRecord, RoundTripsEveryField) {
  const RestartRecord r = sample_record();
  const auto b = encoded(r);
  RestartRecord out;
  ASSERT_EQ(decode_restart_record(b.data(), b.size(), kBoot, kNow, kMaxAge, out), RecordStatus::kOk);
  EXPECT_EQ(out.boot_id, r.boot_id);
  EXPECT_EQ(out.liftoff_ns, r.liftoff_ns);
  EXPECT_EQ(out.sensor_origin_ns, r.sensor_origin_ns);
  EXPECT_EQ(out.filter, r.filter);
  EXPECT_TRUE(out.has_alignment);
  EXPECT_EQ(out.align.bias_dps, r.align.bias_dps);  // bit for bit
  EXPECT_EQ(out.align.drift, r.align.drift);
  EXPECT_EQ(out.align.bias_var_dps2, r.align.bias_var_dps2);
  EXPECT_EQ(out.align.drift_var, r.align.drift_var);
  EXPECT_EQ(out.align.bias_drift_cov, r.align.bias_drift_cov);
  std::array<std::uint8_t, 8> small{};
  EXPECT_EQ(encode_restart_record(r, small.data(), small.size()), 0u) << "too small a buffer is refused";
}

TEST(RestartRecord, WrongLengthIsRejected) {
  const auto b = encoded(sample_record());
  RestartRecord out;
  EXPECT_EQ(decode_restart_record(b.data(), b.size() - 1, kBoot, kNow, kMaxAge, out), RecordStatus::kBadLength);
  EXPECT_EQ(decode_restart_record(b.data(), 0, kBoot, kNow, kMaxAge, out), RecordStatus::kBadLength);
  auto c = b;
  c[6] = 99;  // length field disagrees with the bytes
  reseal(c);
  EXPECT_EQ(decode(c), RecordStatus::kBadLength);
}

TEST(RestartRecord, BadMagicIsRejected) {
  auto b = encoded(sample_record());
  b[0] ^= 0xFF;
  reseal(b);
  EXPECT_EQ(decode(b), RecordStatus::kBadMagic);
}

TEST(RestartRecord, OtherVersionIsRejected) {
  auto b = encoded(sample_record());
  b[4] = 2;
  reseal(b);
  EXPECT_EQ(decode(b), RecordStatus::kBadVersion);
}

TEST(RestartRecord, AnyFlippedBitIsABadCrc) {
  const auto good = encoded(sample_record());
  for (std::size_t i = 8; i < kRestartRecordBytes; ++i) {  // past magic/version/length, whose checks come first
    auto b = good;
    b[i] ^= 0x10;
    EXPECT_EQ(decode(b), RecordStatus::kBadCrc) << "byte " << i;
  }
}

TEST(RestartRecord, RecordOfAnotherBootIsRejected) {
  RestartRecord r = sample_record();
  r.boot_id[15] ^= 1;
  EXPECT_EQ(decode(encoded(r)), RecordStatus::kOtherBoot);
}

TEST(RestartRecord, NonFiniteOrOutOfRangeFieldsAreRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto bad = [](auto edit) {
    RestartRecord r = sample_record();
    edit(r);
    return decode(encoded(r));
  };
  EXPECT_EQ(bad([&](RestartRecord& r) { r.align.bias_dps[1] = nan; }), RecordStatus::kBadField);
  EXPECT_EQ(bad([&](RestartRecord& r) { r.align.drift[0] = inf; }), RecordStatus::kBadField);
  EXPECT_EQ(bad([](RestartRecord& r) { r.align.bias_dps[2] = 1e3; }), RecordStatus::kBadField);
  EXPECT_EQ(bad([](RestartRecord& r) { r.align.bias_var_dps2[0] = -1e-9; }), RecordStatus::kBadField);
  EXPECT_EQ(bad([](RestartRecord& r) { r.align.drift_var[2] = 1e5; }), RecordStatus::kBadField);
  EXPECT_EQ(bad([](RestartRecord& r) { r.align.bias_drift_cov[0] = 1e-3; }), RecordStatus::kBadField)
      << "a covariance its variances cannot hold";
  EXPECT_EQ(bad([](RestartRecord& r) { r.liftoff_ns = -1; }), RecordStatus::kBadField);
  auto b = encoded(sample_record());
  b[40] = 7;  // no such filter kind
  reseal(b);
  EXPECT_EQ(decode(b), RecordStatus::kBadField);
  b = encoded(sample_record());
  b[44] = 1;  // padding must be zero
  reseal(b);
  EXPECT_EQ(decode(b), RecordStatus::kBadField);
}

TEST(RestartRecord, LiftoffInTheFutureIsRejected) {
  RestartRecord r = sample_record();
  EXPECT_EQ(decode(encoded(r), r.liftoff_ns - 1), RecordStatus::kFutureLiftoff);
  EXPECT_EQ(decode(encoded(r), r.liftoff_ns), RecordStatus::kOk);
  r.sensor_origin_ns = kNow + 1;
  EXPECT_EQ(decode(encoded(r)), RecordStatus::kFutureLiftoff);
}

TEST(RestartRecord, LiftoffLongAgoIsRejected) {
  const RestartRecord r = sample_record();
  const hal::MonoNs limit = r.liftoff_ns + static_cast<hal::MonoNs>(kMaxAge * 1e9);
  EXPECT_EQ(decode(encoded(r), limit), RecordStatus::kOk);
  EXPECT_EQ(decode(encoded(r), limit + 1), RecordStatus::kTooOld);
}

}  // namespace
}  // namespace bins
