#include "bench_debugfs.hpp"
#include "bins/sim/text_util.hpp"

#include <cstdlib>
#include <sstream>

namespace bins::bench {

using sim::trim;
namespace {}  // namespace

bool parse_debugfs_gpio(const std::string& text, const std::string& chip, const std::vector<std::uint32_t>& offsets,
                        std::vector<DebugfsLine>& out) {
  out.assign(offsets.size(), DebugfsLine{});
  std::istringstream in(text);
  std::string line;
  bool inside = false, seen = false;
  long base = 0;
  while (std::getline(in, line)) {
    if (line.rfind("gpiochip", 0) == 0) {
      inside = line.rfind(chip + ": GPIOs ", 0) == 0;
      if (inside) {
        seen = true;
        base = std::strtol(line.c_str() + chip.size() + 8, nullptr, 10);
      }
      continue;
    }
    if (!inside) continue;
    // " gpio-515 (name                |consumer            ) out hi "
    const auto g = line.find("gpio-");
    const auto open = line.find('('), bar = line.find('|'), close = line.find(')');
    if (g == std::string::npos || open == std::string::npos || bar == std::string::npos || close == std::string::npos)
      continue;
    const long num = std::strtol(line.c_str() + g + 5, nullptr, 10);
    std::istringstream rest(line.substr(close + 1));
    std::string dir, lvl;
    rest >> dir >> lvl;
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      if (num != base + static_cast<long>(offsets[i])) continue;
      out[i].found = true;
      out[i].consumer = trim(line.substr(bar + 1, close - bar - 1));
      out[i].output = dir == "out";
      out[i].level = lvl == "hi" ? 1 : lvl == "lo" ? 0 : -1;
    }
  }
  return seen;
}

}  // namespace bins::bench
