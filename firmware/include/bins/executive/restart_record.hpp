#pragma once
// The restart record: what a bins-fw restarted in flight (watchdog restart,
// crash) needs to resume instead of starting on the pad again. Written once
// when lift-off is latched, read once at start-up, through hal::RestartStore.
// Encode/decode only: no I/O here.
//
// Layout (kRestartRecordBytes, little-endian, fixed):
//   0  u32 magic "BNRS"          4 u16 version (1)        6 u16 length
//   8  16 B kernel boot id       24 i64 lift-off, ns      32 i64 sensor origin, ns
//   40 u8 filter kind            41 u8 alignment present  42..47 zero
//   48 15 x f64: bias_dps, drift, bias_var_dps2, drift_var, bias_drift_cov (x, y, z each)
//   168 u32 CRC-32 (IEEE 802.3, reflected, init/xorout 0xFFFFFFFF) over bytes 0..167
// Times are on the HAL clock (CLOCK_MONOTONIC on Linux: per boot, it keeps
// running across a process restart, so a record's times stay comparable with
// now() for the rest of the boot; the boot id rejects a record from another
// boot, whose times mean nothing). Sensor origin: the filter time's origin
// (executive.hpp, "Filter time").
//
// Decode checks, in this order (the first failure is the status): length,
// magic, version, CRC, boot id, every field's range (finite, bounds below),
// lift-off (or origin) after now, lift-off older than max_age_s.
#include <cstddef>
#include <cstdint>

#include "bins/estimation/rate_filter.hpp"
#include "bins/hal/restart_store.hpp"

namespace bins {

inline constexpr std::uint32_t kRestartMagic = 0x53524E42u;  // "BNRS" little-endian
inline constexpr std::uint16_t kRestartVersion = 1;
inline constexpr std::size_t kRestartRecordBytes = 172;
static_assert(kRestartRecordBytes <= hal::kRestartStoreMaxBytes, "the record must fit every store");

// Field bounds a decoded record must meet (beyond finiteness).
inline constexpr double kRestartMaxAbsBiasDps = 100.0;
inline constexpr double kRestartMaxAbsDrift = 100.0;  // deg/sqrt(s)
inline constexpr double kRestartMaxVariance = 1e4;    // (deg/s)^2 and (deg/sqrt(s))^2

struct RestartRecord {
  hal::BootId boot_id{};
  hal::MonoNs liftoff_ns = 0;        // lift-off, HAL clock
  hal::MonoNs sensor_origin_ns = 0;  // filter time 0, HAL clock
  FilterKind filter = FilterKind::kFlight;
  bool has_alignment = false;  // align holds the filter's pad alignment at lift-off
  AlignmentState align{};
};

enum class RecordStatus : std::uint8_t {
  kOk = 0,
  kBadLength = 1,      // not kRestartRecordBytes long (or the length field disagrees)
  kBadMagic = 2,       // not a restart record
  kBadVersion = 3,     // a record of another layout version
  kBadCrc = 4,         // corrupted
  kOtherBoot = 5,      // written in an earlier boot: its times are another clock's
  kBadField = 6,       // a field non-finite or out of range
  kFutureLiftoff = 7,  // lift-off (or the sensor origin) after now
  kTooOld = 8,         // lift-off longer ago than max_age_s (a flight long over)
};

constexpr const char* to_string(RecordStatus s) {
  switch (s) {
    case RecordStatus::kOk: return "ok";
    case RecordStatus::kBadLength: return "bad length";
    case RecordStatus::kBadMagic: return "bad magic";
    case RecordStatus::kBadVersion: return "bad version";
    case RecordStatus::kBadCrc: return "bad CRC";
    case RecordStatus::kOtherBoot: return "from another boot";
    case RecordStatus::kBadField: return "field out of range or not finite";
    case RecordStatus::kFutureLiftoff: return "lift-off in the future";
    case RecordStatus::kTooOld: return "lift-off too long ago";
  }
  return "?";
}

// CRC-32 (IEEE 802.3) of n bytes.
std::uint32_t crc32_ieee(const std::uint8_t* data, std::size_t n);

// Writes the record into buf; returns kRestartRecordBytes, or 0 when cap is
// too small (nothing written).
std::size_t encode_restart_record(const RestartRecord& r, std::uint8_t* buf, std::size_t cap);

// Decodes and checks n bytes against this boot and now (HAL clock). On kOk
// `out` holds the record; otherwise `out` is unspecified.
RecordStatus decode_restart_record(const std::uint8_t* buf, std::size_t n, const hal::BootId& boot, hal::MonoNs now_ns,
                                   double max_age_s, RestartRecord& out);

}  // namespace bins
