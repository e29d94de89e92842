#include "bins/hal/gpio_params.hpp"

#include <string>

#include "bins/config/table_reader.hpp"

namespace bins::hal_linux {

std::string validate(const GpioParams& p) {
  if (p.num_outputs > p.outputs.size()) return "gpio: more than 16 output lines";
  for (std::uint32_t i = 0; i < p.num_outputs; ++i) {
    const GpioOutputLine& a = p.outputs[i];
    if (a.bit > hal::kOutHealthy) return "gpio: output bit " + std::to_string(a.bit) + " out of range 0..34";
    for (std::uint32_t j = 0; j < i; ++j) {
      if (p.outputs[j].bit == a.bit) return "gpio: output bit " + std::to_string(a.bit) + " mapped twice";
      if (p.outputs[j].offset == a.offset) return "gpio: offset " + std::to_string(a.offset) + " used twice";
    }
    if (p.liftoff_enabled && a.offset == p.liftoff_offset)
      return "gpio: offset " + std::to_string(a.offset) + " is both an output and the lift-off input";
  }
  if (!(p.debounce_ms >= 0.0 && p.debounce_ms <= 1000.0)) return "gpio: debounce_ms outside [0, 1000]";
  return {};
}

void load_gpio_section(bins::config::TableReader& root, GpioParams& out) {
  if (!root.has("gpio")) return;
  bins::config::TableReader t = root.sub("gpio");
  GpioParams p = out;
  t.boolean("enabled", p.enabled);
  t.string("chip", p.chip, 64);
  t.number("debounce_ms", p.debounce_ms, 0.0, 1000.0);
  if (t.has("liftoff_offset")) {
    p.liftoff_enabled = true;
    t.integer("liftoff_offset", p.liftoff_offset, 0, 1023);
  }
  t.boolean("liftoff_active_low", p.liftoff_active_low);
  p.num_outputs = 0;
  t.table_array("output", p.outputs.size(), [&](bins::config::TableReader& o, std::size_t i) {
    GpioOutputLine l;
    if (o.has("bit") == o.has("signal")) o.fail("bit", "give exactly one of 'bit' (0..31) or 'signal'");
    o.integer("bit", l.bit, 0, 31);
    int sig = 0;
    if (o.has("signal")) {
      o.choice("signal", sig, {"heartbeat", "navigate", "healthy"});
      l.bit = hal::kOutHeartbeat + static_cast<std::uint32_t>(sig);
    }
    if (!o.has("offset")) o.fail("offset", "is required");
    o.integer("offset", l.offset, 0, 1023);
    o.boolean("active_low", l.active_low);
    p.outputs[i] = l;
    p.num_outputs = static_cast<std::uint32_t>(i + 1);
  });
  if (!t.failed()) {
    const std::string e = validate(p);
    if (!e.empty()) t.fail("output", e);
  }
  t.finish();
  if (!t.failed()) out = p;
}

}  // namespace bins::hal_linux
