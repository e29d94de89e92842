// libFuzzer: the TOML config loader (toml++ with TOML_EXCEPTIONS=0 and every
// section's range checks). Properties: failure leaves the output untouched
// and names the problem; success is deterministic (a second load of the
// same text succeeds too).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bins/config/config_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  bins::Params p;
  p.executive.period_s = 0.123;  // sentinel: must survive a failed load
  const bins::ConfigResult r = bins::load_config_string(text, "fuzz.toml", p);
  if (!r.ok) {
    if (r.error.empty() || p.executive.period_s != 0.123) std::abort();
    return 0;
  }
  bins::Params q;
  if (!bins::load_config_string(text, "fuzz.toml", q).ok) std::abort();
  return 0;
}
