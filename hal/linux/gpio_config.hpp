#pragma once
// [gpio] config section for the libgpiod backend (init only; allocates).
// Keys: enabled, chip, debounce_ms, liftoff_offset (absent: no lift-off
// input), liftoff_active_low, [[gpio.output]] {bit, offset, active_low};
// `bit` is 0..31 (visibility flag n) or the name "heartbeat" / "navigate" /
// "healthy" given as `signal` instead of `bit`.
#include "gpio_discrete.hpp"

namespace bins::config {
class TableReader;
}

namespace bins::hal_linux {

void load_gpio_section(bins::config::TableReader& root, GpioParams& p);

}  // namespace bins::hal_linux
