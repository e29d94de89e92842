#include "bins/protocol/codec.hpp"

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

std::int64_t raw_limit(const SignalDef& s, double phys) {
  return static_cast<std::int64_t>(std::llround((phys - s.offset) / s.factor));
}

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

std::uint32_t sat16(std::uint32_t v) { return v > 0xFFFFu ? 0xFFFFu : v; }

}  // namespace

const MessageDef& message_def(Message m) { return kMessages[static_cast<int>(m)]; }

std::uint8_t crc8(std::uint8_t data_id, const std::uint8_t* bytes, std::size_t n) {
  std::uint8_t crc = 0xFF;
  auto step = [&crc](std::uint8_t b) {
    crc = static_cast<std::uint8_t>(crc ^ b);
    for (int k = 0; k < 8; ++k) {
      crc = (crc & 0x80u) != 0 ? static_cast<std::uint8_t>((crc << 1) ^ 0x1Du)
                               : static_cast<std::uint8_t>(crc << 1);
    }
  };
  step(data_id);
  for (std::size_t i = 0; i < n; ++i) step(bytes[i]);
  return static_cast<std::uint8_t>(crc ^ 0xFFu);
}

std::uint64_t get_raw(const std::uint8_t* buf, const SignalDef& s) {
  std::uint64_t v = 0;
  for (std::uint8_t i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    v |= static_cast<std::uint64_t>((buf[bit / 8] >> (bit % 8)) & 1u) << i;
  }
  return v;
}

void put_raw(std::uint8_t* buf, const SignalDef& s, std::uint64_t raw) {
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
  // Compare in double before converting so huge values cannot overflow llround.
  if (r <= static_cast<double>(lo)) return to_bits(s, lo);
  if (r >= static_cast<double>(hi)) return to_bits(s, hi);
  std::int64_t v = std::llround(r);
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
  for (std::size_t a = 0; a < 3; ++a) put_raw(buf, sig(Message::kGyro, a), raw_or_nan(sig(Message::kGyro, a), in.rate_dps[a]));
  put_raw(buf, sig(Message::kGyro, 3), in.seq);
  return finish(Message::kGyro, buf);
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
  for (std::size_t a = 0; a < 3; ++a) put_raw(buf, sig(Message::kRate, a), raw_or_nan(sig(Message::kRate, a), in.rate_dps[a]));
  put_raw(buf, sig(Message::kRate, 3), in.counter & 0xFu);
  return finish(Message::kRate, buf);
}

std::size_t encode_sigma(const EstimatePayload& in, std::uint8_t* buf, std::size_t cap) {
  if (!prepare(Message::kSigma, buf, cap)) return 0;
  for (std::size_t a = 0; a < 3; ++a) put_raw(buf, sig(Message::kSigma, a), raw_or_nan(sig(Message::kSigma, a), in.sigma_dps[a]));
  put_raw(buf, sig(Message::kSigma, 3), in.counter & 0xFu);
  put_raw(buf, sig(Message::kSigma, 4), in.valid ? 1u : 0u);
  return finish(Message::kSigma, buf);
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
  put_raw(buf, sig(Message::kStatus, 0), in.mode & 0xFu);
  put_raw(buf, sig(Message::kStatus, 1), in.counter & 0xFu);
  put_raw(buf, sig(Message::kStatus, 2), in.health);
  put_raw(buf, sig(Message::kStatus, 3), in.visibility);
  return finish(Message::kStatus, buf);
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
  put_raw(buf, sig(Message::kCounters, 0), sat16(in.slips));
  put_raw(buf, sig(Message::kCounters, 1), sat16(in.overruns));
  put_raw(buf, sig(Message::kCounters, 2), sat16(in.rejected_samples));
  put_raw(buf, sig(Message::kCounters, 3), sat16(in.dropped_frames));
  return finish(Message::kCounters, buf);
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
  const auto code = static_cast<std::uint8_t>(cmd);
  put_raw(buf, sig(Message::kCommand, 0), code);
  put_raw(buf, sig(Message::kCommand, 1), kCommandKey);
  put_raw(buf, sig(Message::kCommand, 2), static_cast<std::uint8_t>(~code));
  return finish(Message::kCommand, buf);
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
