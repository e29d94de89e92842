#pragma once
// The firmware program's composition, shared by bins-fw (Linux backends) and
// bins-sitl (sim_hal: the same firmware on the in-memory bus with a
// simulated sensor): the CAN protocol adapters over one hal::CanIface, the
// filter bank, the visibility flags, the executive (the one tick driver) and
// the run loop with its counters and timing lines. Everything is built once in
// setup (init, may allocate); the loop allocates nothing.
//
// Visibility: a set reload flag makes the flag source re-read its TLE files
// (read, checked and swapped in in its background slices,
// firmware/visibility/README.md).
//
// Exit codes of run_firmware(): 0 after SIGTERM/SIGINT or --once N ticks
// (final counters line on stderr), 1 for a start-up failure of a backend, 2
// for a configuration the firmware refuses.
#include <csignal>
#include <cstdint>
#include <string>

#include "bins/config/params.hpp"
#include "bins/hal/can_iface.hpp"
#include "bins/hal/clock.hpp"
#include "bins/hal/discrete_io.hpp"
#include "bins/hal/restart_store.hpp"

namespace bins::app {

// What the composition root hands the firmware. Not owned; all outlive the run.
struct Backends {
  hal::Clock* clock = nullptr;           // required: monotonic deadlines, UTC for the flags
  hal::CanIface* can = nullptr;          // required: the flight bus (gyro in, estimates out)
  hal::DiscreteIo* discretes = nullptr;  // optional: lift-off in, flags/heartbeat out
  hal::RestartStore* restart = nullptr;  // optional: restart record (resume in flight); cleared on a clean end
};

// Called from the loop (systemd notification in bins-fw). Must not block.
class LoopHooks {
 public:
  virtual ~LoopHooks() = default;
  virtual void ready() {}                       // the loop is about to run
  virtual void on_tick(hal::MonoNs /*now*/) {}  // after every tick's publish
  virtual void stopping() {}                    // the loop has ended
};

struct RunOptions {
  std::uint64_t once = 0;                            // 0: until stop
  const volatile std::sig_atomic_t* stop = nullptr;  // set by a signal handler: end the loop
  volatile std::sig_atomic_t* reload = nullptr;      // set by SIGHUP: take updated TLE files (cleared here)
  LoopHooks* hooks = nullptr;                        // optional
};

// Real-time scheduling and memory locking from [runtime] (warnings only).
void apply_runtime(const protocol::RuntimeParams& rt);

// Builds the firmware on `b`, runs the loop, prints the final lines.
int run_firmware(const Params& params, const Backends& b, const RunOptions& opt);

}  // namespace bins::app
