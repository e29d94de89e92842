#include "bins/executive/restart_record.hpp"

#include <array>
#include <cmath>
#include <cstring>

namespace bins {

namespace {
constexpr std::size_t kCrcAt = kRestartRecordBytes - 4;
constexpr std::size_t kDoublesAt = 48;
constexpr std::size_t kDoubles = 15;
static_assert(kDoublesAt + std::size_t{8} * kDoubles == kCrcAt, "layout of restart_record.hpp");

void put(std::uint8_t* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint64_t get(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
std::uint64_t bits_of(double d) {
  std::uint64_t b = 0;
  std::memcpy(&b, &d, sizeof b);
  return b;
}
double double_of(std::uint64_t b) {
  double d = 0.0;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

// The alignment's 15 numbers in the record's order.
std::array<Vec3*, 5> vectors(AlignmentState& a) {
  return {&a.bias_dps, &a.drift, &a.bias_var_dps2, &a.drift_var, &a.bias_drift_cov};
}

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

bool fields_ok(const std::uint8_t* b, const RestartRecord& r) {
  if (b[40] > static_cast<std::uint8_t>(FilterKind::kFlight) || b[41] > 1) return false;
  for (std::size_t i = 42; i < kDoublesAt; ++i) {
    if (b[i] != 0) return false;
  }
  if (r.liftoff_ns < 0 || r.sensor_origin_ns < 0) return false;
  const AlignmentState& a = r.align;
  for (int i = 0; i < 3; ++i) {
    if (!in(a.bias_dps[i], -kRestartMaxAbsBiasDps, kRestartMaxAbsBiasDps) ||
        !in(a.drift[i], -kRestartMaxAbsDrift, kRestartMaxAbsDrift) ||
        !in(a.bias_var_dps2[i], 0.0, kRestartMaxVariance) || !in(a.drift_var[i], 0.0, kRestartMaxVariance)) {
      return false;
    }
    // A covariance the two variances can hold (Cauchy-Schwarz, with rounding room).
    const double bound = std::sqrt(a.bias_var_dps2[i] * a.drift_var[i]) * (1.0 + 1e-9) + 1e-300;
    if (!in(a.bias_drift_cov[i], -bound, bound)) return false;
  }
  return true;
}
}  // namespace

std::uint32_t crc32_ieee(const std::uint8_t* data, std::size_t n) {
  // Bitwise: the record is encoded once a flight and decoded once a start.
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

std::size_t encode_restart_record(const RestartRecord& r, std::uint8_t* buf, std::size_t cap) {
  if (buf == nullptr || cap < kRestartRecordBytes) return 0;
  std::memset(buf, 0, kRestartRecordBytes);
  put(buf, kRestartMagic, 4);
  put(buf + 4, kRestartVersion, 2);
  put(buf + 6, kRestartRecordBytes, 2);
  std::memcpy(buf + 8, r.boot_id.data(), r.boot_id.size());
  put(buf + 24, static_cast<std::uint64_t>(r.liftoff_ns), 8);
  put(buf + 32, static_cast<std::uint64_t>(r.sensor_origin_ns), 8);
  buf[40] = static_cast<std::uint8_t>(r.filter);
  buf[41] = r.has_alignment ? 1 : 0;
  AlignmentState a = r.align;
  std::size_t at = kDoublesAt;
  for (const Vec3* v : vectors(a)) {
    for (int i = 0; i < 3; ++i, at += 8) put(buf + at, bits_of((*v)[i]), 8);
  }
  put(buf + kCrcAt, crc32_ieee(buf, kCrcAt), 4);
  return kRestartRecordBytes;
}

RecordStatus decode_restart_record(const std::uint8_t* buf, std::size_t n, const hal::BootId& boot, hal::MonoNs now_ns,
                                   double max_age_s, RestartRecord& out) {
  if (buf == nullptr || n != kRestartRecordBytes) return RecordStatus::kBadLength;
  if (get(buf, 4) != kRestartMagic) return RecordStatus::kBadMagic;
  if (get(buf + 4, 2) != kRestartVersion) return RecordStatus::kBadVersion;
  if (get(buf + 6, 2) != kRestartRecordBytes) return RecordStatus::kBadLength;
  if (get(buf + kCrcAt, 4) != crc32_ieee(buf, kCrcAt)) return RecordStatus::kBadCrc;
  if (std::memcmp(buf + 8, boot.data(), boot.size()) != 0) return RecordStatus::kOtherBoot;
  std::memcpy(out.boot_id.data(), buf + 8, out.boot_id.size());
  out.liftoff_ns = static_cast<hal::MonoNs>(get(buf + 24, 8));
  out.sensor_origin_ns = static_cast<hal::MonoNs>(get(buf + 32, 8));
  out.filter = buf[40] == 0 ? FilterKind::kPaper : FilterKind::kFlight;
  out.has_alignment = buf[41] == 1;
  std::size_t at = kDoublesAt;
  for (Vec3* v : vectors(out.align)) {
    for (int i = 0; i < 3; ++i, at += 8) (*v)[i] = double_of(get(buf + at, 8));
  }
  if (!fields_ok(buf, out)) return RecordStatus::kBadField;
  if (out.liftoff_ns > now_ns || out.sensor_origin_ns > now_ns) return RecordStatus::kFutureLiftoff;
  if (static_cast<double>(now_ns - out.liftoff_ns) / 1e9 > max_age_s) return RecordStatus::kTooOld;
  return RecordStatus::kOk;
}

}  // namespace bins
