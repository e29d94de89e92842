// libFuzzer: the candump -l log reader (line parser, whole-text loader, and
// the gyro extraction through CanGyroInput that bins-replay uses).
// Properties: a successful load has non-decreasing timestamps and DLC <= 8;
// the gyro extraction never returns more samples than frames.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "bins/protocol/candump_log.hpp"

namespace bp = bins::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* text = reinterpret_cast<const char*>(data);
  bp::CandumpRecord r;
  (void)bp::parse_candump_line(std::string_view(text, size), r);
  std::vector<bp::CandumpRecord> recs;
  const bp::CandumpLoad load = bp::parse_candump_text(text, size, "fuzz", recs);
  if (load.ok) {
    for (std::size_t i = 0; i < recs.size(); ++i) {
      if (recs[i].frame.dlc > 8) std::abort();
      if (i > 0 && recs[i].t_ns < recs[i - 1].t_ns) std::abort();
    }
  } else if (load.error.empty()) {
    std::abort();  // a failure must say why
  }
  const bp::CandumpGyro g = bp::gyro_from_candump(text, size, "fuzz", bp::CanParams{});
  if (g.ok && g.samples.size() > recs.size()) std::abort();
  return 0;
}
