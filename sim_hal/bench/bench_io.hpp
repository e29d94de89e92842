#pragma once
// Bench-side discrete I/O: sensing the firmware's output lines and driving
// the lift-off discrete. Init may allocate; per-tick calls do file/ioctl I/O
// only and never block for long.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bench_debugfs.hpp"
#include "bench_types.hpp"

namespace bins::bench {

class FlagSensor {
 public:
  virtual ~FlagSensor() = default;
  virtual FlagSample read(double t_s) = 0;
};
// kDebugfs: levels of the lines the firmware holds (same machine); kGpiod:
// bench input lines wired to the firmware's outputs. nullptr + error on failure.
std::unique_ptr<FlagSensor> make_flag_sensor(const Scenario& sc, std::string& error);

// --- lift-off discrete ---------------------------------------------------------------
class LiftoffDriver {
 public:
  virtual ~LiftoffDriver() = default;
  // Starts the lift-off stimulus. false + error when it could not be started.
  virtual bool trigger(std::string& error) = 0;
  // Called every tick: ends a pulse, reaps a child process.
  virtual void poll(double /*t_s*/) {}
};
// kExec and kGpio; kCanCommand is sent by the runner itself (needs the bus).
std::unique_ptr<LiftoffDriver> make_liftoff_driver(const Scenario& sc, std::string& error);

// Names of the CAN interfaces on this machine (/sys/class/net/*/type == 280).
std::vector<std::string> can_interfaces();
// "" when the interface exists and is up; else what is wrong, in words.
std::string interface_problem(const std::string& iface);

}  // namespace bins::bench
