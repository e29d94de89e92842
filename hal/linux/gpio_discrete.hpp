#pragma once
// hal::DiscreteIo on Linux through libgpiod 1.6 (v1 C API, Debian 12).
//
// Lines (chip + offsets from config, consumer "bins-fw"):
//  - outputs: any bit of the output word (0..31 visibility flags, 32
//    heartbeat, 33 navigate, 34 healthy) on a line offset, optional
//    active-low (inverted in software, so the kernel view is the raw level);
//  - input: the lift-off discrete, both-edge events, debounced (Debouncer),
//    optional active-low.
// open() requests every line once at start-up; a chip that cannot be opened
// or a line that cannot be requested (busy, out of range) fails with a
// message naming the chip and the offset. read_inputs() never blocks: it
// polls pending edge events with a zero timeout (at most kMaxEventsPerRead
// per call, the rest next tick) and debounces them against the event
// timestamps (CLOCK_MONOTONIC, the hal::Clock base). write_outputs() sets
// all output lines in one bulk call, only when the word's mapped bits change
// (the output lines are requested together: libgpiod 1.6's bulk set writes
// through one request handle).
// No heap after open(); not thread-safe.
#include <array>
#include <cstdint>
#include <string>

#include "bins/hal/clock.hpp"
#include "bins/hal/discrete_io.hpp"
#include "bins/hal/gpio_params.hpp"
#include "gpio_debounce.hpp"

struct gpiod_chip;
struct gpiod_line;

namespace bins::hal_linux {

class GpiodDiscrete final : public hal::DiscreteIo {
 public:
  static constexpr int kMaxEventsPerRead = 16;
  static constexpr const char* kConsumer = "bins-fw";

  GpiodDiscrete() = default;
  GpiodDiscrete(const GpiodDiscrete&) = delete;
  GpiodDiscrete& operator=(const GpiodDiscrete&) = delete;
  ~GpiodDiscrete() override;

  // Start-up only. false + `error` ("gpio: chip 'gpiochip0' offset 5: request
  // as output failed (held by 'gpioset'): Device or resource busy") on any failure; then nothing
  // stays requested.
  bool open(const GpioParams& p, hal::Clock& clock, std::string& error);
  void close();

  hal::Status read_inputs(hal::DiscreteInputs& out) override;
  hal::Status write_outputs(std::uint64_t word) override;
  const hal::DiscreteCounters& counters() const override { return c_; }

 private:
  GpioParams p_;
  hal::Clock* clock_ = nullptr;
  gpiod_chip* chip_ = nullptr;
  std::array<gpiod_line*, 16> out_lines_{};
  gpiod_line* in_line_ = nullptr;
  Debouncer deb_;
  bool have_written_ = false;
  std::uint64_t last_word_ = 0;
  hal::DiscreteCounters c_{};
};

}  // namespace bins::hal_linux
