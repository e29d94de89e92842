#pragma once
// Discrete lines (GPIO). Logical bit numbers are fixed here; which chip and
// line offset each maps to is backend configuration (libgpiod: chip + offset
// from the TOML; sim: recorded/scripted).
#include <array>
#include <cstdint>

#include "bins/hal/status.hpp"

namespace bins::hal {

// Input bits (DiscreteInputs::levels).
enum DiscreteIn : std::uint32_t {
  kInLiftoff = 0,  // lift-off umbilical discrete (debounced, active level per config)
  kNumDiscreteIn = 1,
};

// Output word: bits 0..31 are the 32 visibility flags (bit n = flag n);
// bits 32.. are the discrete status outputs below.
enum DiscreteOutBit : std::uint32_t {
  kOutHeartbeat = 32,  // toggles every tick while the loop runs
  kOutNavigate = 33,   // mode == NAVIGATE
  kOutHealthy = 34,    // no health fault bit set
};

struct DiscreteInputs {
  std::uint32_t levels = 0;  // bit kInX = 1: asserted (after debounce/polarity)
  // Time of the latest asserting edge per input (event timestamp), Clock base.
  std::array<MonoNs, kNumDiscreteIn> rise_ns{};
  std::array<std::uint32_t, kNumDiscreteIn> rises{};  // asserting edges seen
};

struct DiscreteCounters {
  std::uint64_t writes = 0;
  std::uint64_t write_errors = 0;
  std::uint64_t edges = 0;
  std::uint64_t bounces_filtered = 0;
  std::uint64_t read_errors = 0;
  int last_errno = 0;
};

class DiscreteIo {
 public:
  virtual ~DiscreteIo() = default;
  // Non-blocking: consumes pending edge events and returns the debounced state.
  virtual Status read_inputs(DiscreteInputs& out) = 0;
  // Sets every mapped output line from the word; unmapped bits are ignored.
  virtual Status write_outputs(std::uint64_t word) = 0;
  virtual const DiscreteCounters& counters() const = 0;
};

}  // namespace bins::hal
