#pragma once
// Parser of the kernel's gpiolib debugfs listing (/sys/kernel/debug/gpio):
// the one place where the level of an output line held by another process
// (the firmware) can be read on the same machine without disturbing it.
#include <cstdint>
#include <string>
#include <vector>

namespace bins::bench {

// --- /sys/kernel/debug/gpio ------------------------------------------------------
struct DebugfsLine {
  bool found = false;  // requested by someone (only requested lines are listed)
  bool output = false;
  int level = -1;  // 1 hi, 0 lo, -1 unknown
  std::string consumer;
};
// Parses the kernel's gpiolib debugfs text for `chip` (e.g. "gpiochip0").
// Returns false when the chip is not listed.
bool parse_debugfs_gpio(const std::string& text, const std::string& chip, const std::vector<std::uint32_t>& offsets,
                        std::vector<DebugfsLine>& out);

}  // namespace bins::bench
