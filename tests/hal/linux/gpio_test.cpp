#include <gtest/gtest.h>

#include <string>

#include "bins/sim/sim_clock.hpp"
#include "bins/sim/sim_discrete.hpp"
#include "gpio_debounce.hpp"
#ifdef BINS_HAVE_GPIOD
#include "gpio_discrete.hpp"
#endif

using bins::hal_linux::Debouncer;
constexpr std::int64_t kMs = 1'000'000;

TEST(Debouncer, CleanEdgeAcceptedAfterDebounceWithEdgeTimestamp) {
  Debouncer d;
  d.configure(10 * kMs, false);
  d.reset(false, 0);
  d.edge(true, 100 * kMs);
  EXPECT_FALSE(d.update(105 * kMs));
  EXPECT_FALSE(d.asserted());
  EXPECT_TRUE(d.update(110 * kMs));
  EXPECT_TRUE(d.asserted());
  EXPECT_EQ(d.rise_ns(), 100 * kMs);
  EXPECT_EQ(d.rises(), 1u);
  d.edge(false, 200 * kMs);
  EXPECT_FALSE(d.update(215 * kMs)) << "de-asserting transitions are not rises";
  EXPECT_FALSE(d.asserted());
}

TEST(Debouncer, BouncesAreFilteredAndCounted) {
  Debouncer d;
  d.configure(10 * kMs, false);
  d.reset(false, 0);
  for (int i = 0; i < 5; ++i) {  // 1 ms toggles
    d.edge(true, (100 + 2 * i) * kMs);
    d.update((100 + 2 * i) * kMs);
    d.edge(false, (101 + 2 * i) * kMs);
  }
  EXPECT_FALSE(d.update(200 * kMs));
  EXPECT_FALSE(d.asserted());
  EXPECT_EQ(d.rises(), 0u);
  EXPECT_EQ(d.bounces_filtered(), 5u) << "one per rejected pulse";
  EXPECT_EQ(d.edges(), 10u);
}

TEST(Debouncer, ActiveLowAndRepeatedEvents) {
  Debouncer d;
  d.configure(5 * kMs, true);
  d.reset(true, 0);  // raw high = not asserted
  EXPECT_FALSE(d.asserted());
  d.edge(false, 10 * kMs);
  d.edge(false, 11 * kMs);  // same level again: no restart of the stable period
  EXPECT_TRUE(d.update(15 * kMs));
  EXPECT_EQ(d.rise_ns(), 10 * kMs);
  EXPECT_EQ(d.bounces_filtered(), 0u);
}

TEST(Debouncer, ZeroDebounceIsImmediate) {
  Debouncer d;
  d.configure(0, false);
  d.reset(false, 0);
  d.edge(true, 7);
  EXPECT_TRUE(d.update(7));
}

TEST(SimDiscrete, RecordsOutputChangesAndFaults) {
  bins::sim::SimClock clk(0, 0);
  bins::sim::SimDiscrete io(clk, 10.0, false, false);
  EXPECT_EQ(io.write_outputs(0x1), bins::hal::Status::kOk);
  clk.advance(40 * kMs);
  EXPECT_EQ(io.write_outputs(0x1), bins::hal::Status::kOk);
  clk.advance(40 * kMs);
  EXPECT_EQ(io.write_outputs(0x1ull | (1ull << bins::hal::kOutHeartbeat)), bins::hal::Status::kOk);
  ASSERT_EQ(io.records(), 2u) << "only changes are recorded";
  EXPECT_EQ(io.record(1).t, 80 * kMs);
  EXPECT_EQ(io.counters().writes, 3u);
  io.set_write_error(true);
  EXPECT_EQ(io.write_outputs(0), bins::hal::Status::kError);
  EXPECT_EQ(io.counters().write_errors, 1u);
}

TEST(SimDiscrete, ScriptedBouncyLiftoffIsDebounced) {
  bins::sim::SimClock clk(0, 0);
  bins::sim::SimDiscrete io(clk, 10.0, true, true);              // active-low, idle high
  ASSERT_TRUE(io.script_bouncy(1000 * kMs, false, 3, 1 * kMs));  // lands low at 1006 ms
  bins::hal::DiscreteInputs in;
  for (int tick = 0; tick < 30; ++tick) {  // 25 Hz ticks up to 1.2 s
    io.read_inputs(in);
    if (clk.now() < 1016 * kMs) { EXPECT_EQ(in.levels, 0u) << tick; }
    clk.advance(40 * kMs);
  }
  io.read_inputs(in);
  EXPECT_EQ(in.levels, 1u << bins::hal::kInLiftoff);
  EXPECT_EQ(in.rises[bins::hal::kInLiftoff], 1u);
  EXPECT_EQ(in.rise_ns[bins::hal::kInLiftoff], 1006 * kMs);
  EXPECT_EQ(io.counters().bounces_filtered, 3u) << "one per rejected pulse";
  EXPECT_FALSE(io.script(500 * kMs, true)) << "script must be in time order";
}

#ifdef BINS_HAVE_GPIOD
TEST(GpiodDiscrete, ConfigValidation) {
  bins::hal_linux::GpioParams p;
  p.num_outputs = 2;
  p.outputs[0] = {3, 1, false};
  p.outputs[1] = {3, 2, false};
  EXPECT_NE(bins::hal_linux::validate(p).find("mapped twice"), std::string::npos);
  p.outputs[1] = {4, 1, false};
  EXPECT_NE(bins::hal_linux::validate(p).find("offset 1 used twice"), std::string::npos);
  p.outputs[1] = {35, 2, false};
  EXPECT_NE(bins::hal_linux::validate(p).find("out of range"), std::string::npos);
  p.outputs[1] = {bins::hal::kOutHeartbeat, 2, true};
  p.liftoff_enabled = true;
  p.liftoff_offset = 2;
  EXPECT_NE(bins::hal_linux::validate(p).find("lift-off"), std::string::npos);
  p.liftoff_offset = 5;
  EXPECT_EQ(bins::hal_linux::validate(p), "");
}

TEST(GpiodDiscrete, MissingChipIsAClearStartupError) {
  bins::sim::SimClock clk(0, 0);
  bins::hal_linux::GpiodDiscrete io;
  bins::hal_linux::GpioParams p;
  p.enabled = true;
  p.chip = "bins-no-such-gpiochip";
  std::string err;
  EXPECT_FALSE(io.open(p, clk, err));
  EXPECT_NE(err.find("chip 'bins-no-such-gpiochip'"), std::string::npos) << err;
  // Disabled: nothing requested, outputs ignored, inputs idle.
  p.enabled = false;
  ASSERT_TRUE(io.open(p, clk, err)) << err;
  EXPECT_EQ(io.write_outputs(~0ull), bins::hal::Status::kOk);
  bins::hal::DiscreteInputs in;
  EXPECT_EQ(io.read_inputs(in), bins::hal::Status::kOk);
  EXPECT_EQ(in.levels, 0u);
}
#endif

#ifdef BINS_HAVE_GPIOD
#include <toml++/toml.h>

#include "bins/config/table_reader.hpp"
#include "gpio_config.hpp"

namespace {
std::string load_gpio(const std::string& text, bins::hal_linux::GpioParams& p) {
  auto res = toml::parse(text);
  if (!res) return "toml parse error";
  bins::config::ErrorSink err;
  err.source = "t.toml";
  bins::config::TableReader root(&res.table(), "", err);
  bins::hal_linux::load_gpio_section(root, p);
  return err.message;
}
}  // namespace

TEST(GpioConfig, LoadsLinesAndRejectsBadOnes) {
  bins::hal_linux::GpioParams p;
  ASSERT_EQ(load_gpio(R"(
[gpio]
enabled = true
chip = "gpiochip0"
debounce_ms = 20
liftoff_offset = 7
liftoff_active_low = true
[[gpio.output]]
bit = 3
offset = 0
[[gpio.output]]
signal = "heartbeat"
offset = 1
active_low = true
)",
                      p),
            "");
  EXPECT_TRUE(p.enabled);
  EXPECT_TRUE(p.liftoff_enabled);
  EXPECT_EQ(p.liftoff_offset, 7u);
  ASSERT_EQ(p.num_outputs, 2u);
  EXPECT_EQ(p.outputs[1].bit, static_cast<std::uint32_t>(bins::hal::kOutHeartbeat));
  EXPECT_TRUE(p.outputs[1].active_low);

  bins::hal_linux::GpioParams q;
  EXPECT_NE(load_gpio("[gpio]\n[[gpio.output]]\nbit = 40\noffset = 1\n", q).find("gpio.output[0].bit"),
            std::string::npos);
  EXPECT_NE(load_gpio("[gpio]\n[[gpio.output]]\nbit = 1\n", q).find("offset"), std::string::npos);
  EXPECT_NE(load_gpio("[gpio]\n[[gpio.output]]\nbit = 1\noffset = 2\n[[gpio.output]]\nbit = 2\noffset = 2\n", q)
                .find("used twice"),
            std::string::npos);
  EXPECT_NE(load_gpio("[gpio]\nliftoff_offset = 2\n[[gpio.output]]\nbit = 1\noffset = 2\n", q).find("lift-off"),
            std::string::npos);
  EXPECT_NE(load_gpio("[gpio]\nchipp = \"x\"\n", q).find("chipp"), std::string::npos);
  EXPECT_FALSE(q.enabled) << "nothing half-applied";
}
#endif
