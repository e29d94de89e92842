#pragma once
// Configuration of the discrete lines on a GPIO chip ([gpio] in the TOML):
// plain data, so the HAL-free config loader can read it into Params and the
// libgpiod backend (hal/linux/gpio_discrete.hpp) can take it. Loader and
// validate(): firmware/config/load_gpio.cpp.
#include <array>
#include <cstdint>
#include <string>

#include "bins/hal/discrete_io.hpp"

namespace bins::config {
class TableReader;
}

namespace bins::hal_linux {

struct GpioOutputLine {
  std::uint32_t bit = 0;     // bit of the DiscreteIo output word (0..34)
  std::uint32_t offset = 0;  // line offset on the chip
  bool active_low = false;
  bool operator==(const GpioOutputLine&) const = default;
};

struct GpioParams {
  bool enabled = false;
  std::string chip = "gpiochip0";  // name, path (/dev/gpiochipN), label or number
  std::array<GpioOutputLine, 16> outputs{};
  std::uint32_t num_outputs = 0;
  bool liftoff_enabled = false;
  std::uint32_t liftoff_offset = 0;
  bool liftoff_active_low = true;  // umbilical pulls the line to ground
  double debounce_ms = 10.0;
  bool operator==(const GpioParams&) const = default;
};

// Validates bits (<= 34, no duplicate bit or offset). Empty string when fine.
std::string validate(const GpioParams& p);

// [gpio] section: enabled, chip, debounce_ms, liftoff_offset (absent: no
// lift-off input), liftoff_active_low, [[gpio.output]] {bit | signal, offset,
// active_low}. Range-checked; unknown keys rejected.
void load_gpio_section(bins::config::TableReader& root, GpioParams& out);

}  // namespace bins::hal_linux
