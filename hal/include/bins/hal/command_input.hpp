#pragma once
// Commands from the bus (umbilical/ground). Validation of the guard (key byte,
// CRC) happens in the codec; a backend only passes on commands that decoded.
#include <cstdint>

#include "bins/hal/status.hpp"

namespace bins::hal {

enum class Command : std::uint8_t {
  kNone = 0,
  kLiftoff = 1,       // lift-off: start of flight time
  kResetToAlign = 2,  // back to ALIGN (pad only; ignored in flight by the executive)
};

struct CommandEvent {
  Command command = Command::kNone;
  MonoNs t_ns = 0;  // receive time on the Clock's base
};

struct CommandInputCounters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;  // bad key/CRC/length: never acted on
};

class CommandInput {
 public:
  virtual ~CommandInput() = default;
  // kOk with one command, kEmpty when none. Never blocks.
  virtual Status poll(CommandEvent& out) = 0;
  virtual const CommandInputCounters& counters() const = 0;
};

}  // namespace bins::hal
