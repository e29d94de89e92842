#include <array>
#include <cstring>

#include "bins/protocol/codec.hpp"

namespace bins::protocol {

using namespace codec_detail;  // the codec's own tables and conversions (codec_fixed.hpp)

const MessageDef& message_def(Message m) { return kMessages[static_cast<int>(m)]; }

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
  if (last - first < 8u && shift + s.length <= 64u) { return (gather(buf, first, last) >> shift) & mask(s.length); }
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
  return phys_to_raw_in(s, raw_limit(s, s.min), raw_limit(s, s.max), phys);
}

double raw_to_phys(const SignalDef& s, std::uint64_t raw) { return raw_to_phys_in(s, raw); }

}  // namespace bins::protocol
