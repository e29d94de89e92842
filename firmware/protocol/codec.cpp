#include "bins/protocol/codec.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "bins/core/mode.hpp"

namespace bins::protocol {

namespace {

// Mirrors bins.dbc (checked by tests/protocol/dbc_test.cpp).
constexpr SignalDef kGyroSignals[] = {
    {"GyroX_dps", 0, 16, true, true, 0.01, 0.0, -327.67, 327.67},
    {"GyroY_dps", 16, 16, true, true, 0.01, 0.0, -327.67, 327.67},
    {"GyroZ_dps", 32, 16, true, true, 0.01, 0.0, -327.67, 327.67},
    {"GyroSeq", 48, 8, false, true, 1.0, 0.0, 0.0, 255.0},
    {"GyroCrc", 56, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};
constexpr SignalDef kRateSignals[] = {
    {"RateX_dps", 0, 20, true, true, 0.001, 0.0, -524.287, 524.287},
    {"RateY_dps", 20, 20, true, true, 0.001, 0.0, -524.287, 524.287},
    {"RateZ_dps", 40, 20, true, true, 0.001, 0.0, -524.287, 524.287},
    {"RateCounter", 60, 4, false, true, 1.0, 0.0, 0.0, 15.0},
};
constexpr SignalDef kSigmaSignals[] = {
    {"SigmaX_dps", 0, 16, false, true, 0.0001, 0.0, 0.0, 6.5534},
    {"SigmaY_dps", 16, 16, false, true, 0.0001, 0.0, 0.0, 6.5534},
    {"SigmaZ_dps", 32, 16, false, true, 0.0001, 0.0, 0.0, 6.5534},
    {"SigmaCounter", 48, 4, false, true, 1.0, 0.0, 0.0, 15.0},
    {"EstimateValid", 52, 1, false, true, 1.0, 0.0, 0.0, 1.0},
    {"SigmaCrc", 56, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};
constexpr SignalDef kStatusSignals[] = {
    {"Mode", 0, 4, false, true, 1.0, 0.0, 0.0, 3.0},
    {"StatusCounter", 4, 4, false, true, 1.0, 0.0, 0.0, 15.0},
    {"Health", 8, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
    {"VisibilityFlags", 24, 32, false, true, 1.0, 0.0, 0.0, 4294967295.0},
    {"StatusCrc", 56, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};
constexpr SignalDef kCounterSignals[] = {
    {"Slips", 0, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
    {"Overruns", 16, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
    {"RejectedSamples", 32, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
    {"DroppedFrames", 48, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
};
constexpr SignalDef kCommandSignals[] = {
    {"CmdCode", 0, 8, false, true, 1.0, 0.0, 1.0, 2.0},
    {"CmdKey", 8, 8, false, true, 1.0, 0.0, 177.0, 177.0},
    {"CmdCodeInv", 16, 8, false, true, 1.0, 0.0, 0.0, 255.0},
    {"CmdCrc", 24, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};

template <std::size_t N>
constexpr MessageDef msg(const char* name, std::uint32_t id, std::uint8_t dlc, std::uint8_t data_id,
                         const SignalDef (&s)[N]) {
  return MessageDef{name, id, dlc, data_id, s, N};
}
constexpr MessageDef kMessages[kNumMessages] = {
    msg("GyroSample", 0x100, 8, 0x01, kGyroSignals),
    msg("BinsRate", 0x210, 8, 0x00, kRateSignals),
    msg("BinsSigma", 0x211, 8, 0x02, kSigmaSignals),
    msg("BinsStatus", 0x212, 8, 0x03, kStatusSignals),
    msg("BinsCounters", 0x213, 8, 0x00, kCounterSignals),
    msg("BinsCommand", 0x300, 4, 0x04, kCommandSignals),
};
static_assert(kNumHealthBits <= 16, "Health signal is 16 bits");

const SignalDef& sig(Message m, std::size_t i) { return kMessages[static_cast<int>(m)].signals[i]; }

std::uint64_t mask(std::uint8_t len) { return len >= 64 ? ~0ull : (1ull << len) - 1ull; }

// Round half away from zero (= llround) for |r| < 2^52, inline: the codec
// rounds 6 values per tick and the libm call dominated its cost.
// (r - trunc(r) is exact there, so no double-rounding at .49999...)
std::int64_t round_i64(double r) {
  auto i = static_cast<std::int64_t>(r);
  const double frac = r - static_cast<double>(i);
  if (frac >= 0.5) ++i;
  else if (frac <= -0.5) --i;
  return i;
}

std::int64_t raw_limit(const SignalDef& s, double phys) { return round_i64((phys - s.offset) / s.factor); }

std::uint64_t to_bits(const SignalDef& s, std::int64_t raw) {
  return static_cast<std::uint64_t>(raw) & mask(s.length);
}

// NaN marker: the most negative raw for signed signals, all ones for unsigned.
std::uint64_t nan_raw(const SignalDef& s) {
  return s.is_signed ? (1ull << (s.length - 1)) : mask(s.length);
}

bool is_nan_raw(const SignalDef& s, std::uint64_t raw) { return raw == nan_raw(s); }

std::size_t finish(Message m, std::uint8_t* buf) {
  const MessageDef& d = kMessages[static_cast<int>(m)];
  if (d.data_id != 0) buf[d.dlc - 1] = crc8(d.data_id, buf, d.dlc - 1u);
  return d.dlc;
}

DecodeStatus check(Message m, const std::uint8_t* buf, std::size_t len) {
  const MessageDef& d = kMessages[static_cast<int>(m)];
  if (buf == nullptr || len != d.dlc) return DecodeStatus::kBadLength;
  if (d.data_id != 0 && buf[d.dlc - 1] != crc8(d.data_id, buf, d.dlc - 1u)) return DecodeStatus::kBadCrc;
  return DecodeStatus::kOk;
}

bool prepare(Message m, std::uint8_t* buf, std::size_t cap) {
  const MessageDef& d = kMessages[static_cast<int>(m)];
  if (buf == nullptr || cap < d.dlc) return false;
  for (std::size_t i = 0; i < d.dlc; ++i) buf[i] = 0;
  return true;
}

double phys_or_nan(const SignalDef& s, std::uint64_t raw) {
  return is_nan_raw(s, raw) ? std::nan("") : raw_to_phys(s, raw);
}

std::uint64_t raw_or_nan(const SignalDef& s, double v) {
  return std::isnan(v) ? nan_raw(s) : phys_to_raw(s, v);
}

// Encoder accumulator: the signals of one frame are OR-ed into a 64-bit word
// (prepare() zeroed the buffer; signals never overlap) and stored once, so
// an encode costs a few instructions per signal. A signal beyond bit 63
// (none in bins.dbc) goes through put_raw directly.
struct Packer {
  std::uint8_t* buf;
  std::uint64_t w = 0;
  void put(const SignalDef& s, std::uint64_t raw) {
    if (s.start_bit + s.length <= 64u) w |= (raw & mask(s.length)) << s.start_bit;
    else put_raw(buf, s, raw);
  }
  std::size_t done(Message m) {
    const MessageDef& d = kMessages[static_cast<int>(m)];
    for (std::size_t i = 0; i < d.dlc; ++i) buf[i] = static_cast<std::uint8_t>(buf[i] | ((w >> (8 * i)) & 0xFFu));
    return finish(m, buf);
  }
};

std::uint32_t sat16(std::uint32_t v) { return v > 0xFFFFu ? 0xFFFFu : v; }

}  // namespace

const MessageDef& message_def(Message m) { return kMessages[static_cast<int>(m)]; }

namespace {
// CRC-8/SAE-J1850 table (poly 0x1D): one lookup per byte instead of 8 shifts
// (the codec runs 5 CRCs per tick; see tests/perf/tick_cost.py).
constexpr std::array<std::uint8_t, 256> make_crc_table() {
  std::array<std::uint8_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    auto c = static_cast<std::uint8_t>(i);
    for (int k = 0; k < 8; ++k) {
      c = (c & 0x80u) != 0 ? static_cast<std::uint8_t>((c << 1) ^ 0x1D) : static_cast<std::uint8_t>(c << 1);
    }
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint8_t, 256> kCrcTable = make_crc_table();
}  // namespace

std::uint8_t crc8(std::uint8_t data_id, const std::uint8_t* bytes, std::size_t n) {
  std::uint8_t crc = kCrcTable[static_cast<std::uint8_t>(0xFFu ^ data_id)];
  for (std::size_t i = 0; i < n; ++i) crc = kCrcTable[static_cast<std::uint8_t>(crc ^ bytes[i])];
  return static_cast<std::uint8_t>(crc ^ 0xFFu);
}

// Signals span at most 8 bytes (start_bit + length <= 64, Intel order):
// gather the spanned bytes into one word, shift and mask, scatter back. The
// bit-wise fallback covers the one case that does not fit (a 64-bit
// unaligned span), which the protocol does not use.
namespace {
unsigned span_first(const SignalDef& s) { return s.start_bit / 8u; }
unsigned span_last(const SignalDef& s) { return (s.start_bit + s.length - 1u) / 8u; }
std::uint64_t gather(const std::uint8_t* buf, unsigned first, unsigned last) {
  std::uint64_t w = 0;
  for (unsigned i = last + 1; i-- > first;) w = (w << 8) | buf[i];
  return w;
}
}  // namespace

std::uint64_t get_raw(const std::uint8_t* buf, const SignalDef& s) {
  if (s.length == 0) return 0;
  const unsigned first = span_first(s), last = span_last(s), shift = s.start_bit % 8u;
  if (last - first < 8u && shift + s.length <= 64u) {
    return (gather(buf, first, last) >> shift) & mask(s.length);
  }
  std::uint64_t v = 0;
  for (std::uint8_t i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    v |= static_cast<std::uint64_t>((buf[bit / 8] >> (bit % 8)) & 1u) << i;
  }
  return v;
}

void put_raw(std::uint8_t* buf, const SignalDef& s, std::uint64_t raw) {
  if (s.length == 0) return;
  const unsigned first = span_first(s), last = span_last(s), shift = s.start_bit % 8u;
  if (last - first < 8u && shift + s.length <= 64u) {
    const std::uint64_t m = mask(s.length) << shift;
    std::uint64_t w = gather(buf, first, last);
    w = (w & ~m) | ((raw << shift) & m);
    for (unsigned i = first; i <= last; ++i, w >>= 8) buf[i] = static_cast<std::uint8_t>(w & 0xFFu);
    return;
  }
  for (std::uint8_t i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    const auto m = static_cast<std::uint8_t>(1u << (bit % 8));
    if (((raw >> i) & 1u) != 0) buf[bit / 8] = static_cast<std::uint8_t>(buf[bit / 8] | m);
    else buf[bit / 8] = static_cast<std::uint8_t>(buf[bit / 8] & ~m);
  }
}

std::uint64_t phys_to_raw(const SignalDef& s, double phys) {
  const std::int64_t lo = raw_limit(s, s.min), hi = raw_limit(s, s.max);
  if (std::isnan(phys)) return to_bits(s, lo);
  const double r = (phys - s.offset) / s.factor;
  // Compare in double before converting so huge values cannot overflow the conversion.
  if (r <= static_cast<double>(lo)) return to_bits(s, lo);
  if (r >= static_cast<double>(hi)) return to_bits(s, hi);
  std::int64_t v = round_i64(r);
  return to_bits(s, v < lo ? lo : (v > hi ? hi : v));
}

double raw_to_phys(const SignalDef& s, std::uint64_t raw) {
  std::int64_t v = static_cast<std::int64_t>(raw & mask(s.length));
  if (s.is_signed && s.length < 64 && ((raw >> (s.length - 1)) & 1u) != 0) {
    v -= static_cast<std::int64_t>(1ull << s.length);
  }
  return static_cast<double>(v) * s.factor + s.offset;
}

std::size_t encode_gyro(const GyroPayload& in, std::uint8_t* buf, std::size_t cap) {
  if (!prepare(Message::kGyro, buf, cap)) return 0;
  Packer pk{buf};
  for (std::size_t a = 0; a < 3; ++a) pk.put(sig(Message::kGyro, a), raw_or_nan(sig(Message::kGyro, a), in.rate_dps[a]));
  pk.put(sig(Message::kGyro, 3), in.seq);
  return pk.done(Message::kGyro);
}

DecodeStatus decode_gyro(const std::uint8_t* buf, std::size_t len, GyroPayload& out) {
  const DecodeStatus st = check(Message::kGyro, buf, len);
  if (st != DecodeStatus::kOk) return st;
  for (std::size_t a = 0; a < 3; ++a) {
    out.rate_dps[a] = phys_or_nan(sig(Message::kGyro, a), get_raw(buf, sig(Message::kGyro, a)));
  }
  out.seq = static_cast<std::uint8_t>(get_raw(buf, sig(Message::kGyro, 3)));
  return DecodeStatus::kOk;
}

std::size_t encode_rate(const EstimatePayload& in, std::uint8_t* buf, std::size_t cap) {
  if (!prepare(Message::kRate, buf, cap)) return 0;
  Packer pk{buf};
  for (std::size_t a = 0; a < 3; ++a) pk.put(sig(Message::kRate, a), raw_or_nan(sig(Message::kRate, a), in.rate_dps[a]));
  pk.put(sig(Message::kRate, 3), in.counter & 0xFu);
  return pk.done(Message::kRate);
}

std::size_t encode_sigma(const EstimatePayload& in, std::uint8_t* buf, std::size_t cap) {
  if (!prepare(Message::kSigma, buf, cap)) return 0;
  Packer pk{buf};
  for (std::size_t a = 0; a < 3; ++a) pk.put(sig(Message::kSigma, a), raw_or_nan(sig(Message::kSigma, a), in.sigma_dps[a]));
  pk.put(sig(Message::kSigma, 3), in.counter & 0xFu);
  pk.put(sig(Message::kSigma, 4), in.valid ? 1u : 0u);
  return pk.done(Message::kSigma);
}

DecodeStatus decode_rate(const std::uint8_t* buf, std::size_t len, EstimatePayload& out) {
  const DecodeStatus st = check(Message::kRate, buf, len);
  if (st != DecodeStatus::kOk) return st;
  for (std::size_t a = 0; a < 3; ++a) out.rate_dps[a] = phys_or_nan(sig(Message::kRate, a), get_raw(buf, sig(Message::kRate, a)));
  out.counter = static_cast<std::uint8_t>(get_raw(buf, sig(Message::kRate, 3)));
  return DecodeStatus::kOk;
}

DecodeStatus decode_sigma(const std::uint8_t* buf, std::size_t len, EstimatePayload& out) {
  const DecodeStatus st = check(Message::kSigma, buf, len);
  if (st != DecodeStatus::kOk) return st;
  for (std::size_t a = 0; a < 3; ++a) out.sigma_dps[a] = phys_or_nan(sig(Message::kSigma, a), get_raw(buf, sig(Message::kSigma, a)));
  out.counter = static_cast<std::uint8_t>(get_raw(buf, sig(Message::kSigma, 3)));
  out.valid = get_raw(buf, sig(Message::kSigma, 4)) != 0;
  return DecodeStatus::kOk;
}

std::size_t encode_status(const StatusPayload& in, std::uint8_t* buf, std::size_t cap) {
  if (!prepare(Message::kStatus, buf, cap)) return 0;
  Packer pk{buf};
  pk.put(sig(Message::kStatus, 0), in.mode & 0xFu);
  pk.put(sig(Message::kStatus, 1), in.counter & 0xFu);
  pk.put(sig(Message::kStatus, 2), in.health);
  pk.put(sig(Message::kStatus, 3), in.visibility);
  return pk.done(Message::kStatus);
}

DecodeStatus decode_status(const std::uint8_t* buf, std::size_t len, StatusPayload& out) {
  const DecodeStatus st = check(Message::kStatus, buf, len);
  if (st != DecodeStatus::kOk) return st;
  out.mode = static_cast<std::uint8_t>(get_raw(buf, sig(Message::kStatus, 0)));
  out.counter = static_cast<std::uint8_t>(get_raw(buf, sig(Message::kStatus, 1)));
  out.health = static_cast<std::uint16_t>(get_raw(buf, sig(Message::kStatus, 2)));
  out.visibility = static_cast<std::uint32_t>(get_raw(buf, sig(Message::kStatus, 3)));
  return DecodeStatus::kOk;
}

std::size_t encode_counters(const CountersPayload& in, std::uint8_t* buf, std::size_t cap) {
  if (!prepare(Message::kCounters, buf, cap)) return 0;
  Packer pk{buf};
  pk.put(sig(Message::kCounters, 0), sat16(in.slips));
  pk.put(sig(Message::kCounters, 1), sat16(in.overruns));
  pk.put(sig(Message::kCounters, 2), sat16(in.rejected_samples));
  pk.put(sig(Message::kCounters, 3), sat16(in.dropped_frames));
  return pk.done(Message::kCounters);
}

DecodeStatus decode_counters(const std::uint8_t* buf, std::size_t len, CountersPayload& out) {
  const DecodeStatus st = check(Message::kCounters, buf, len);
  if (st != DecodeStatus::kOk) return st;
  out.slips = static_cast<std::uint32_t>(get_raw(buf, sig(Message::kCounters, 0)));
  out.overruns = static_cast<std::uint32_t>(get_raw(buf, sig(Message::kCounters, 1)));
  out.rejected_samples = static_cast<std::uint32_t>(get_raw(buf, sig(Message::kCounters, 2)));
  out.dropped_frames = static_cast<std::uint32_t>(get_raw(buf, sig(Message::kCounters, 3)));
  return DecodeStatus::kOk;
}

std::size_t encode_command(hal::Command cmd, std::uint8_t* buf, std::size_t cap) {
  if (!prepare(Message::kCommand, buf, cap)) return 0;
  Packer pk{buf};
  const auto code = static_cast<std::uint8_t>(cmd);
  pk.put(sig(Message::kCommand, 0), code);
  pk.put(sig(Message::kCommand, 1), kCommandKey);
  pk.put(sig(Message::kCommand, 2), static_cast<std::uint8_t>(~code));
  return pk.done(Message::kCommand);
}

DecodeStatus decode_command(const std::uint8_t* buf, std::size_t len, hal::Command& out) {
  const DecodeStatus st = check(Message::kCommand, buf, len);
  if (st != DecodeStatus::kOk) return st;
  const auto code = static_cast<std::uint8_t>(get_raw(buf, sig(Message::kCommand, 0)));
  const auto key = get_raw(buf, sig(Message::kCommand, 1));
  const auto inv = get_raw(buf, sig(Message::kCommand, 2));
  if (key != kCommandKey || inv != static_cast<std::uint8_t>(~code)) return DecodeStatus::kBadKey;
  if (code != static_cast<std::uint8_t>(hal::Command::kLiftoff) &&
      code != static_cast<std::uint8_t>(hal::Command::kResetToAlign)) {
    return DecodeStatus::kBadCode;
  }
  out = static_cast<hal::Command>(code);
  return DecodeStatus::kOk;
}

}  // namespace bins::protocol
