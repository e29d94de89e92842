#pragma once
// The codec's fixed-layout part (included by codec.hpp; not an interface of
// its own): the signal tables that mirror bins.dbc, the conversions and the
// CRC, and the per-message encoders/decoders declared in codec.hpp, defined
// here inline so the bus adapters (CanGyroInput, CanEstimateOutput) encode
// from their own message and decode into it with no call and no
// intermediate payload copy (callgrind: the output path's tail).
// codec_detail is internal to the codec (codec.cpp's generic primitives use
// the same conversions and tables).
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <utility>

#include "bins/core/mode.hpp"
#include "bins/protocol/codec.hpp"

namespace bins::protocol {

namespace codec_detail {

// Mirrors bins.dbc (checked by tests/firmware/protocol/dbc_test.cpp).
inline constexpr SignalDef kGyroSignals[] = {
    {"GyroX_dps", 0, 16, true, true, 0.01, 0.0, -327.67, 327.67},
    {"GyroY_dps", 16, 16, true, true, 0.01, 0.0, -327.67, 327.67},
    {"GyroZ_dps", 32, 16, true, true, 0.01, 0.0, -327.67, 327.67},
    {"GyroSeq", 48, 8, false, true, 1.0, 0.0, 0.0, 255.0},
    {"GyroCrc", 56, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};
inline constexpr SignalDef kRateSignals[] = {
    {"RateX_dps", 0, 20, true, true, 0.001, 0.0, -524.287, 524.287},
    {"RateY_dps", 20, 20, true, true, 0.001, 0.0, -524.287, 524.287},
    {"RateZ_dps", 40, 20, true, true, 0.001, 0.0, -524.287, 524.287},
    {"RateCounter", 60, 4, false, true, 1.0, 0.0, 0.0, 15.0},
};
inline constexpr SignalDef kSigmaSignals[] = {
    {"SigmaX_dps", 0, 16, false, true, 0.0001, 0.0, 0.0, 6.5534},
    {"SigmaY_dps", 16, 16, false, true, 0.0001, 0.0, 0.0, 6.5534},
    {"SigmaZ_dps", 32, 16, false, true, 0.0001, 0.0, 0.0, 6.5534},
    {"SigmaCounter", 48, 4, false, true, 1.0, 0.0, 0.0, 15.0},
    {"EstimateValid", 52, 1, false, true, 1.0, 0.0, 0.0, 1.0},
    {"SigmaCrc", 56, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};
inline constexpr SignalDef kStatusSignals[] = {
    {"Mode", 0, 2, false, true, 1.0, 0.0, 0.0, 3.0},
    {"StatusCounter", 2, 4, false, true, 1.0, 0.0, 0.0, 15.0},
    {"Health", 6, 18, false, true, 1.0, 0.0, 0.0, 262143.0},
    {"VisibilityFlags", 24, 32, false, true, 1.0, 0.0, 0.0, 4294967295.0},
    {"StatusCrc", 56, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};
inline constexpr SignalDef kCounterSignals[] = {
    {"Slips", 0, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
    {"Overruns", 16, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
    {"RejectedSamples", 32, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
    {"DroppedFrames", 48, 16, false, true, 1.0, 0.0, 0.0, 65535.0},
};
inline constexpr SignalDef kTickSignals[] = {
    {"TickCounter", 0, 12, false, true, 1.0, 0.0, 0.0, 4095.0},
    {"TickFramesRead", 12, 12, false, true, 1.0, 0.0, 0.0, 4095.0},
    {"TickDrainFrames", 24, 8, false, true, 1.0, 0.0, 0.0, 255.0},
    {"TickSamples", 32, 8, false, true, 1.0, 0.0, 0.0, 255.0},
    {"TickSlips", 40, 12, false, true, 1.0, 0.0, 0.0, 4095.0},
    {"TickOverruns", 52, 2, false, true, 1.0, 0.0, 0.0, 3.0},
    {"TickTxFailed", 54, 1, false, true, 1.0, 0.0, 0.0, 1.0},
    {"TickInputError", 55, 1, false, true, 1.0, 0.0, 0.0, 1.0},
    {"TickCrc", 56, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};
inline constexpr SignalDef kStartSignals[] = {
    {"StartTime_us", 0, 52, false, true, 1.0, 0.0, 0.0, 4503599627370495.0},
    {"StartTimeBase", 52, 3, false, true, 1.0, 0.0, 0.0, 7.0},
    {"StartExact", 55, 1, false, true, 1.0, 0.0, 0.0, 1.0},
    {"StartCrc", 56, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};
inline constexpr SignalDef kCommandSignals[] = {
    {"CmdCode", 0, 8, false, true, 1.0, 0.0, 1.0, 2.0},
    {"CmdKey", 8, 8, false, true, 1.0, 0.0, 177.0, 177.0},
    {"CmdCodeInv", 16, 8, false, true, 1.0, 0.0, 0.0, 255.0},
    {"CmdCrc", 24, 8, false, true, 1.0, 0.0, 0.0, 255.0},
};

template <std::size_t N>
inline constexpr MessageDef msg(const char* name, std::uint32_t id, std::uint8_t dlc, std::uint8_t data_id,
                                const SignalDef (&s)[N]) {
  return MessageDef{name, id, dlc, data_id, s, N};
}
inline constexpr MessageDef kMessages[kNumMessages] = {
    msg("GyroSample", 0x100, 8, 0x01, kGyroSignals),      msg("BinsRate", 0x210, 8, 0x00, kRateSignals),
    msg("BinsSigma", 0x211, 8, 0x02, kSigmaSignals),      msg("BinsStatus", 0x212, 8, 0x03, kStatusSignals),
    msg("BinsCounters", 0x213, 8, 0x00, kCounterSignals), msg("BinsCommand", 0x300, 4, 0x04, kCommandSignals),
    msg("BinsTick", 0x214, 8, 0x05, kTickSignals),        msg("BinsStart", 0x215, 8, 0x06, kStartSignals),
};
static_assert(kStatusSignals[2].length == kHealthWireBits, "the Health signal carries every health bit");
static_assert(kStatusSignals[0].length == 2 && static_cast<int>(Mode::kDegraded) <= 3, "Mode is 2 bits");

constexpr std::uint64_t mask(std::uint8_t len) { return len >= 64 ? ~0ull : (1ull << len) - 1ull; }

// Round half away from zero (= llround) for |r| < 2^52, inline: the codec
// rounds 6 values per tick and the libm call dominated its cost.
// (r - trunc(r) is exact there, so no double-rounding at .49999...)
constexpr std::int64_t round_i64(double r) {
  auto i = static_cast<std::int64_t>(r);
  const double frac = r - static_cast<double>(i);
  if (frac >= 0.5) ++i;
  else if (frac <= -0.5) --i;
  return i;
}

constexpr std::int64_t raw_limit(const SignalDef& s, double phys) { return round_i64((phys - s.offset) / s.factor); }

constexpr std::uint64_t to_bits(const SignalDef& s, std::int64_t raw) {
  return static_cast<std::uint64_t>(raw) & mask(s.length);
}

// NaN marker: the most negative raw for signed signals, all ones for unsigned.
constexpr std::uint64_t nan_raw(const SignalDef& s) { return s.is_signed ? (1ull << (s.length - 1)) : mask(s.length); }

// The conversions proper, shared by the public phys_to_raw/raw_to_phys (any
// signal) and the per-message encoders/decoders below, which inline them with
// the signal (and its raw limits lo/hi) known at compile time.
[[gnu::always_inline]] inline std::uint64_t phys_to_raw_in(const SignalDef& s, std::int64_t lo, std::int64_t hi,
                                                           double phys) {
  if (std::isnan(phys)) return to_bits(s, lo);
  const double r = (phys - s.offset) / s.factor;
  // Compare in double before converting so huge values cannot overflow the conversion.
  if (r <= static_cast<double>(lo)) return to_bits(s, lo);
  if (r >= static_cast<double>(hi)) return to_bits(s, hi);
  // lo < r < hi with integer limits, and rounding is monotonic and keeps
  // integers: lo <= round(r) <= hi, no clamp needed.
  return to_bits(s, round_i64(r));
}

[[gnu::always_inline]] inline double raw_to_phys_in(const SignalDef& s, std::uint64_t raw) {
  std::int64_t v = static_cast<std::int64_t>(raw & mask(s.length));
  if (s.is_signed && s.length < 64 && ((raw >> (s.length - 1)) & 1u) != 0) {
    v -= static_cast<std::int64_t>(1ull << s.length);
  }
  return static_cast<double>(v) * s.factor + s.offset;
}

// CRC-8/SAE-J1850 table (poly 0x1D), built at compile time: one lookup per
// byte instead of 8 shifts.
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
inline constexpr std::array<std::uint8_t, 256> kCrcTable = make_crc_table();

// --- Fixed-layout frame access --------------------------------------------------------
// Every message's layout is a compile-time constant (the tables above), so the
// per-message encoders/decoders are instantiated per signal: shifts, masks,
// raw limits and the NaN marker fold to constants, a frame is one 64-bit word
// (byte i = bits 8i..8i+7, the protocol's Intel order) stored or loaded once,
// and the CRC is the per-position lookup above over its bytes. Results are those
// of the generic get_raw/put_raw/phys_to_raw/raw_to_phys (tests/firmware/protocol
// checks the two against each other).
template <Message M>
constexpr const MessageDef& mdef() {
  return kMessages[static_cast<int>(M)];
}

template <Message M, std::size_t I>
constexpr const SignalDef& sdef() {
  static_assert(I < mdef<M>().num_signals);
  constexpr const SignalDef& s = mdef<M>().signals[I];
  static_assert(s.length > 0 && s.start_bit + s.length <= 8u * mdef<M>().dlc, "signal inside the frame");
  return s;
}

// The fixed-layout frames' CRC without the byte chain. The table step is
// linear over GF(2) (kCrcTable[a ^ b] == kCrcTable[a] ^ kCrcTable[b]), so the
// CRC of data_id then bytes b_0..b_{N-1} is
//   T^N(T(0xFF ^ data_id)) ^ T^N(b_0) ^ T^(N-1)(b_1) ^ ... ^ T(b_{N-1}) ^ 0xFF
// (T^k: the table applied k times): a per-message constant and one lookup
// in a per-position table per byte, each a load and an xor, none waiting for
// the previous one (the chain needs a shift, an xor and a load per byte).
// kCrcPos[k] = T^k, k = 1..7 (row 0 unused). Equal to crc8() by construction;
// tests/firmware/protocol checks the frames against crc8() and the DBC's bitwise CRC.
constexpr std::array<std::array<std::uint8_t, 256>, kMaxDlc> make_crc_pos() {
  std::array<std::array<std::uint8_t, 256>, kMaxDlc> t{};
  for (unsigned x = 0; x < 256; ++x) t[0][x] = static_cast<std::uint8_t>(x);
  for (std::size_t k = 1; k < kMaxDlc; ++k) {
    for (unsigned x = 0; x < 256; ++x) t[k][x] = kCrcTable[t[k - 1][x]];
  }
  return t;
}
inline constexpr std::array<std::array<std::uint8_t, 256>, kMaxDlc> kCrcPos = make_crc_pos();
static_assert(kCrcPos[2][0x5A] == kCrcTable[kCrcTable[0x5A]]);

template <std::size_t N>
constexpr std::uint8_t crc_seed(std::uint8_t data_id) {
  return static_cast<std::uint8_t>(kCrcPos[N][kCrcTable[static_cast<std::uint8_t>(0xFFu ^ data_id)]] ^ 0xFFu);
}

// CRC over data_id then bytes[0..N-1] (bytes in memory: each a load, a
// lookup and an xor; unrolled, as -O2 keeps short loops rolled).
template <std::uint8_t Id, std::size_t... I>
[[gnu::always_inline]] inline std::uint8_t crc8_fixed_bytes(const std::uint8_t* bytes, std::index_sequence<I...>) {
  constexpr std::size_t N = sizeof...(I);
  static_assert(N >= 1 && N < kMaxDlc);
  constexpr std::uint8_t seed = crc_seed<N>(Id);
  return static_cast<std::uint8_t>(seed ^ (kCrcPos[N - I][bytes[I]] ^ ...));
}
template <std::uint8_t Id, std::size_t N>
[[gnu::always_inline]] inline std::uint8_t crc8_fixed(const std::uint8_t* bytes) {
  return crc8_fixed_bytes<Id>(bytes, std::make_index_sequence<N>{});
}

// The first n bytes of a frame <-> the word (byte i = bits 8i..8i+7): a plain
// copy on little-endian targets (all the project's), byte-wise otherwise.
inline void word_to_bytes(std::uint64_t w, std::uint8_t* buf, std::size_t n) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(buf, &w, n);
  } else {
    for (std::size_t i = 0; i < n; ++i) buf[i] = static_cast<std::uint8_t>(w >> (8 * i));
  }
}
inline std::uint64_t bytes_to_word(const std::uint8_t* buf, std::size_t n) {
  std::uint64_t w = 0;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&w, buf, n);
  } else {
    for (std::size_t i = 0; i < n; ++i) w |= static_cast<std::uint64_t>(buf[i]) << (8 * i);
  }
  return w;
}

// Raw integer value placed at the signal's position (masked to its length).
template <Message M, std::size_t I>
std::uint64_t put_int(std::uint64_t raw) {
  constexpr const SignalDef& s = sdef<M, I>();
  return (raw & mask(s.length)) << s.start_bit;
}

// Physical value placed at the signal's position; NaN -> the NaN marker.
template <Message M, std::size_t I>
std::uint64_t put_phys(double v) {
  constexpr const SignalDef& s = sdef<M, I>();
  constexpr std::int64_t lo = raw_limit(s, s.min), hi = raw_limit(s, s.max);
  return put_int<M, I>(std::isnan(v) ? nan_raw(s) : phys_to_raw_in(s, lo, hi, v));
}

template <Message M, std::size_t I>
std::uint64_t get_int(std::uint64_t w) {
  constexpr const SignalDef& s = sdef<M, I>();
  return (w >> s.start_bit) & mask(s.length);
}

// raw_to_phys_in with the layout known: the sign extended by two shifts, and
// no "+ offset" for offset 0 and factor > 0 (then raw * factor is never -0.0,
// and x + 0.0 == x for every other x). Same values.
template <Message M, std::size_t I>
double get_phys(std::uint64_t w) {
  constexpr const SignalDef& s = sdef<M, I>();
  const std::uint64_t raw = get_int<M, I>(w);
  if (raw == nan_raw(s)) return std::nan("");
  std::int64_t v = static_cast<std::int64_t>(raw);
  if constexpr (s.is_signed && s.length < 64) {
    constexpr unsigned kUp = 64u - s.length;
    v = static_cast<std::int64_t>(raw << kUp) >> kUp;  // arithmetic shift (C++20)
  }
  const double p = static_cast<double>(v) * s.factor;
  if constexpr (s.offset == 0.0 && s.factor > 0.0) {
    return p;
  } else {
    return p + s.offset;
  }
}

// Writes the frame's DLC bytes of w (the CRC byte, if any, computed over the
// others) and returns the DLC; 0 (buffer untouched) if it does not fit.
template <Message M>
std::size_t store(std::uint64_t w, std::uint8_t* buf, std::size_t cap) {
  constexpr const MessageDef& d = mdef<M>();
  if (buf == nullptr || cap < d.dlc) return 0;
  word_to_bytes(w, buf, d.dlc);
  if constexpr (d.data_id != 0) {
    // The CRC reads the stored bytes back through a pointer the compiler
    // cannot see through: it would take them from w by a shift each instead
    // (callgrind: 3.3 instructions a byte instead of 2). Same bytes.
    const std::uint8_t* bytes = buf;
    asm("" : "+r"(bytes));
    buf[d.dlc - 1u] = crc8_fixed<d.data_id, d.dlc - 1u>(bytes);
  }
  return d.dlc;
}

// Length and CRC check, then the frame as one word.
template <Message M>
DecodeStatus load(const std::uint8_t* buf, std::size_t len, std::uint64_t& w) {
  constexpr const MessageDef& d = mdef<M>();
  if (buf == nullptr || len != d.dlc) return DecodeStatus::kBadLength;
  w = bytes_to_word(buf, d.dlc);
  if constexpr (d.data_id != 0) {
    if (buf[d.dlc - 1] != crc8_fixed<d.data_id, d.dlc - 1u>(buf)) return DecodeStatus::kBadCrc;
  }
  return DecodeStatus::kOk;
}

inline std::uint32_t sat16(std::uint32_t v) { return v > 0xFFFFu ? 0xFFFFu : v; }
inline std::uint32_t sat8(std::uint32_t v) { return v > 0xFFu ? 0xFFu : v; }

}  // namespace codec_detail

inline std::size_t encode_gyro(const GyroPayload& in, std::uint8_t* buf, std::size_t cap) {
  constexpr Message M = Message::kGyro;
  return codec_detail::store<M>(codec_detail::put_phys<M, 0>(in.rate_dps[0]) |
                                    codec_detail::put_phys<M, 1>(in.rate_dps[1]) |
                                    codec_detail::put_phys<M, 2>(in.rate_dps[2]) | codec_detail::put_int<M, 3>(in.seq),
                                buf, cap);
}

inline DecodeStatus decode_gyro(const std::uint8_t* buf, std::size_t len, GyroPayload& out) {
  constexpr Message M = Message::kGyro;
  std::uint64_t w = 0;
  const DecodeStatus st = codec_detail::load<M>(buf, len, w);
  if (st != DecodeStatus::kOk) return st;
  out.rate_dps = {codec_detail::get_phys<M, 0>(w), codec_detail::get_phys<M, 1>(w), codec_detail::get_phys<M, 2>(w)};
  out.seq = static_cast<std::uint8_t>(codec_detail::get_int<M, 3>(w));
  return DecodeStatus::kOk;
}

inline std::size_t encode_rate(const EstimatePayload& in, std::uint8_t* buf, std::size_t cap) {
  constexpr Message M = Message::kRate;
  return codec_detail::store<M>(
      codec_detail::put_phys<M, 0>(in.rate_dps[0]) | codec_detail::put_phys<M, 1>(in.rate_dps[1]) |
          codec_detail::put_phys<M, 2>(in.rate_dps[2]) | codec_detail::put_int<M, 3>(in.counter & 0xFu),
      buf, cap);
}

inline std::size_t encode_sigma(const EstimatePayload& in, std::uint8_t* buf, std::size_t cap) {
  constexpr Message M = Message::kSigma;
  return codec_detail::store<M>(
      codec_detail::put_phys<M, 0>(in.sigma_dps[0]) | codec_detail::put_phys<M, 1>(in.sigma_dps[1]) |
          codec_detail::put_phys<M, 2>(in.sigma_dps[2]) | codec_detail::put_int<M, 3>(in.counter & 0xFu) |
          codec_detail::put_int<M, 4>(in.valid ? 1u : 0u),
      buf, cap);
}

inline DecodeStatus decode_rate(const std::uint8_t* buf, std::size_t len, EstimatePayload& out) {
  constexpr Message M = Message::kRate;
  std::uint64_t w = 0;
  const DecodeStatus st = codec_detail::load<M>(buf, len, w);
  if (st != DecodeStatus::kOk) return st;
  out.rate_dps = {codec_detail::get_phys<M, 0>(w), codec_detail::get_phys<M, 1>(w), codec_detail::get_phys<M, 2>(w)};
  out.counter = static_cast<std::uint8_t>(codec_detail::get_int<M, 3>(w));
  return DecodeStatus::kOk;
}

inline DecodeStatus decode_sigma(const std::uint8_t* buf, std::size_t len, EstimatePayload& out) {
  constexpr Message M = Message::kSigma;
  std::uint64_t w = 0;
  const DecodeStatus st = codec_detail::load<M>(buf, len, w);
  if (st != DecodeStatus::kOk) return st;
  out.sigma_dps = {codec_detail::get_phys<M, 0>(w), codec_detail::get_phys<M, 1>(w), codec_detail::get_phys<M, 2>(w)};
  out.counter = static_cast<std::uint8_t>(codec_detail::get_int<M, 3>(w));
  out.valid = codec_detail::get_int<M, 4>(w) != 0;
  return DecodeStatus::kOk;
}

inline std::size_t encode_status(const StatusPayload& in, std::uint8_t* buf, std::size_t cap) {
  constexpr Message M = Message::kStatus;
  return codec_detail::store<M>(codec_detail::put_int<M, 0>(in.mode) | codec_detail::put_int<M, 1>(in.counter) |
                                    codec_detail::put_int<M, 2>(in.health) | codec_detail::put_int<M, 3>(in.visibility),
                                buf, cap);
}

inline DecodeStatus decode_status(const std::uint8_t* buf, std::size_t len, StatusPayload& out) {
  constexpr Message M = Message::kStatus;
  std::uint64_t w = 0;
  const DecodeStatus st = codec_detail::load<M>(buf, len, w);
  if (st != DecodeStatus::kOk) return st;
  out.mode = static_cast<std::uint8_t>(codec_detail::get_int<M, 0>(w));
  out.counter = static_cast<std::uint8_t>(codec_detail::get_int<M, 1>(w));
  out.health = static_cast<std::uint32_t>(codec_detail::get_int<M, 2>(w));
  out.visibility = static_cast<std::uint32_t>(codec_detail::get_int<M, 3>(w));
  return DecodeStatus::kOk;
}

inline std::size_t encode_counters(const CountersPayload& in, std::uint8_t* buf, std::size_t cap) {
  constexpr Message M = Message::kCounters;
  return codec_detail::store<M>(codec_detail::put_int<M, 0>(codec_detail::sat16(in.slips)) |
                                    codec_detail::put_int<M, 1>(codec_detail::sat16(in.overruns)) |
                                    codec_detail::put_int<M, 2>(codec_detail::sat16(in.rejected_samples)) |
                                    codec_detail::put_int<M, 3>(codec_detail::sat16(in.dropped_frames)),
                                buf, cap);
}

inline DecodeStatus decode_counters(const std::uint8_t* buf, std::size_t len, CountersPayload& out) {
  constexpr Message M = Message::kCounters;
  std::uint64_t w = 0;
  const DecodeStatus st = codec_detail::load<M>(buf, len, w);
  if (st != DecodeStatus::kOk) return st;
  out.slips = static_cast<std::uint32_t>(codec_detail::get_int<M, 0>(w));
  out.overruns = static_cast<std::uint32_t>(codec_detail::get_int<M, 1>(w));
  out.rejected_samples = static_cast<std::uint32_t>(codec_detail::get_int<M, 2>(w));
  out.dropped_frames = static_cast<std::uint32_t>(codec_detail::get_int<M, 3>(w));
  return DecodeStatus::kOk;
}

inline std::size_t encode_tick(const TickPayload& in, std::uint8_t* buf, std::size_t cap) {
  constexpr Message M = Message::kTick;
  return codec_detail::store<M>(
      codec_detail::put_int<M, 0>(in.tick) | codec_detail::put_int<M, 1>(in.frames_read) |
          codec_detail::put_int<M, 2>(codec_detail::sat8(in.drain_frames)) | codec_detail::put_int<M, 3>(in.samples) |
          codec_detail::put_int<M, 4>(in.slips) | codec_detail::put_int<M, 5>(in.overruns) |
          codec_detail::put_int<M, 6>(in.tx_failed ? 1u : 0u) | codec_detail::put_int<M, 7>(in.input_error ? 1u : 0u),
      buf, cap);
}

inline DecodeStatus decode_tick(const std::uint8_t* buf, std::size_t len, TickPayload& out) {
  constexpr Message M = Message::kTick;
  std::uint64_t w = 0;
  const DecodeStatus st = codec_detail::load<M>(buf, len, w);
  if (st != DecodeStatus::kOk) return st;
  out.tick = static_cast<std::uint32_t>(codec_detail::get_int<M, 0>(w));
  out.frames_read = static_cast<std::uint32_t>(codec_detail::get_int<M, 1>(w));
  out.drain_frames = static_cast<std::uint32_t>(codec_detail::get_int<M, 2>(w));
  out.samples = static_cast<std::uint32_t>(codec_detail::get_int<M, 3>(w));
  out.slips = static_cast<std::uint32_t>(codec_detail::get_int<M, 4>(w));
  out.overruns = static_cast<std::uint32_t>(codec_detail::get_int<M, 5>(w));
  out.tx_failed = codec_detail::get_int<M, 6>(w) != 0;
  out.input_error = codec_detail::get_int<M, 7>(w) != 0;
  return DecodeStatus::kOk;
}

inline std::size_t encode_start(const StartPayload& in, std::uint8_t* buf, std::size_t cap) {
  constexpr Message M = Message::kStart;
  return codec_detail::store<M>(codec_detail::put_int<M, 0>(in.start_us) | codec_detail::put_int<M, 1>(in.time_base) |
                                    codec_detail::put_int<M, 2>(in.exact ? 1u : 0u),
                                buf, cap);
}

inline DecodeStatus decode_start(const std::uint8_t* buf, std::size_t len, StartPayload& out) {
  constexpr Message M = Message::kStart;
  std::uint64_t w = 0;
  const DecodeStatus st = codec_detail::load<M>(buf, len, w);
  if (st != DecodeStatus::kOk) return st;
  out.start_us = codec_detail::get_int<M, 0>(w);
  out.time_base = static_cast<std::uint8_t>(codec_detail::get_int<M, 1>(w));
  out.exact = codec_detail::get_int<M, 2>(w) != 0;
  return DecodeStatus::kOk;
}

inline std::size_t encode_command(hal::Command cmd, std::uint8_t* buf, std::size_t cap) {
  constexpr Message M = Message::kCommand;
  const auto code = static_cast<std::uint8_t>(cmd);
  return codec_detail::store<M>(codec_detail::put_int<M, 0>(code) | codec_detail::put_int<M, 1>(kCommandKey) |
                                    codec_detail::put_int<M, 2>(static_cast<std::uint8_t>(~code)),
                                buf, cap);
}

inline DecodeStatus decode_command(const std::uint8_t* buf, std::size_t len, hal::Command& out) {
  constexpr Message M = Message::kCommand;
  std::uint64_t w = 0;
  const DecodeStatus st = codec_detail::load<M>(buf, len, w);
  if (st != DecodeStatus::kOk) return st;
  const auto code = static_cast<std::uint8_t>(codec_detail::get_int<M, 0>(w));
  const auto key = codec_detail::get_int<M, 1>(w);
  const auto inv = codec_detail::get_int<M, 2>(w);
  if (key != kCommandKey || inv != static_cast<std::uint8_t>(~code)) return DecodeStatus::kBadKey;
  if (code != static_cast<std::uint8_t>(hal::Command::kLiftoff) &&
      code != static_cast<std::uint8_t>(hal::Command::kResetToAlign)) {
    return DecodeStatus::kBadCode;
  }
  out = static_cast<hal::Command>(code);
  return DecodeStatus::kOk;
}

}  // namespace bins::protocol
