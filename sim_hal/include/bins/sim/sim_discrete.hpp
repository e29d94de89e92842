#pragma once
// Simulated discrete lines (hal::DiscreteIo): scripted raw input edges for the
// lift-off discrete, debounced by the same Debouncer as the libgpiod backend
// (hal/linux/gpio_debounce.hpp), and recorded output words (every change,
// stamped with the clock's now()). No heap: fixed script and record buffers
// (overflow counted). Fault knob: set_write_error() makes write_outputs fail.
#include <array>
#include <cstddef>
#include <cstdint>

#include "bins/hal/clock.hpp"
#include "bins/hal/discrete_io.hpp"

namespace bins::sim {

class SimDiscrete final : public hal::DiscreteIo {
 public:
  static constexpr std::size_t kMaxScript = 256;
  static constexpr std::size_t kMaxRecord = 4096;
  struct Edge {
    hal::MonoNs t;
    bool raw_level;
  };
  struct Record {
    hal::MonoNs t;
    std::uint64_t word;
  };

  SimDiscrete(hal::Clock& clock, double debounce_ms, bool active_low, bool initial_raw_level);
  ~SimDiscrete() override;
  SimDiscrete(const SimDiscrete&) = delete;
  SimDiscrete& operator=(const SimDiscrete&) = delete;

  // Scripted raw edge (time order). False when the script is full.
  bool script(hal::MonoNs t, bool raw_level);
  // Adds a bouncy transition: `bounces` short toggles of `period_ns`, then `level`.
  bool script_bouncy(hal::MonoNs t, bool level, int bounces, hal::MonoNs period_ns);

  hal::Status read_inputs(hal::DiscreteInputs& out) override;
  hal::Status write_outputs(std::uint64_t word) override;
  const hal::DiscreteCounters& counters() const override { return c_; }

  void set_write_error(bool on) { write_error_ = on; }
  std::size_t records() const { return nrec_; }
  const Record& record(std::size_t i) const { return rec_[i]; }
  std::uint64_t last_word() const { return last_; }
  std::uint64_t record_overflows() const { return rec_overflow_; }

 private:
  struct Impl;
  hal::Clock& clock_;
  alignas(8) unsigned char impl_[128];
  Impl& impl();
  std::array<Edge, kMaxScript> script_{};
  std::size_t nscript_ = 0, next_ = 0;
  std::array<Record, kMaxRecord> rec_{};
  std::size_t nrec_ = 0;
  std::uint64_t rec_overflow_ = 0;
  std::uint64_t last_ = 0;
  bool have_last_ = false;
  bool write_error_ = false;
  hal::DiscreteCounters c_{};
};

}  // namespace bins::sim
