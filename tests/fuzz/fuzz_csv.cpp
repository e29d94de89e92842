// libFuzzer: the replay CSV reader. Properties: on success every rate is
// finite and times strictly increase; on failure there is a message and no
// samples.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "bins/sim/replay_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto r = bins::sim::read_gyro_csv(reinterpret_cast<const char*>(data), size);
  if (!r.ok) {
    if (r.error.empty() || !r.samples.empty()) std::abort();
    return 0;
  }
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    for (double v : r.samples[i].rate_dps) {
      if (!std::isfinite(v)) std::abort();
    }
    if (i > 0 && r.samples[i].t_ns <= r.samples[i - 1].t_ns) std::abort();
  }
  return 0;
}
