// libFuzzer: the TLE parser (buffer form, stop-at-first-bad and skip-bad).
// Properties: count never exceeds capacity; every TLE parsed re-formats (when
// representable) to lines that parse back to the same catalogue number and
// epoch.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "bins/visibility/tle.hpp"

namespace bv = bins::visibility;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kCap = 8;
  static bv::Tle out[kCap];
  const char* text = reinterpret_cast<const char*>(data);
  std::size_t n = 0;
  (void)bv::parse_tle_buffer(text, size, out, kCap, n);
  if (n > kCap) std::abort();
  bv::TleParseError errs[4];
  std::size_t m = 0;
  (void)bv::parse_tle_buffer_skip_bad(text, size, out, kCap, m, errs, 4);
  if (m > kCap) std::abort();
  for (std::size_t i = 0; i < m; ++i) {
    char l1[70], l2[70];
    if (!bv::format_tle(out[i], l1, l2)) continue;
    bv::Tle back;
    const auto e = bv::parse_tle_lines(nullptr, 0, l1, std::strlen(l1), l2, std::strlen(l2), back);
    if (e.code != bv::TleError::kOk) std::abort();
    if (back.satnum != out[i].satnum || back.epoch_year != out[i].epoch_year) std::abort();
  }
  return 0;
}
