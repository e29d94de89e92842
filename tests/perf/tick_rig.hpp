#pragma once
// One steady-state firmware tick as the flight computer runs it, in memory:
// a gyro CAN frame (encoded by the "sensor" on port 0 of the sim bus) is
// decoded by CanGyroInput on port 1, validated by the executive, folded into
// the selected filter, the visibility flags are looked up (VisibilityFlagSource
// over a 24-satellite Walker constellation, 2 stations, 4 pairs), and the
// estimate/status/counters/tick-record frames are encoded by CanEstimateOutput back onto
// the bus. Used by the callgrind driver (tick_cost_driver.cpp) and the
// Google Benchmark (bench_tick.cpp), so both measure the same work.
// The sensor's rates come from the sim HAL's truth and error model (paper
// profile, lift-off 2 s after power-on). Not flight code: the rig allocates
// at construction.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bins/config/params.hpp"
#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/protocol/can_estimate_output.hpp"
#include "bins/protocol/can_gyro_input.hpp"
#include "bins/protocol/codec.hpp"
#include "bins/sim/gyro_model.hpp"
#include "bins/sim/sim_can.hpp"
#include "bins/sim/sim_clock.hpp"
#include "bins/sim/sim_rig.hpp"
#include "bins/visibility/constellation.hpp"
#include "bins/visibility/flag_source.hpp"
#include "bins/visibility/tle.hpp"

namespace bins::perf {

inline constexpr double kEpochUnixS = 1797206400.0;  // 2026-12-14T00:00:00Z

inline std::string walker_tles() {
  visibility::WalkerParams w;
  w.total = 24;
  w.planes = 3;
  w.phasing = 1;
  w.altitude_km = 1414.0;
  w.inclination_deg = 52.0;
  w.epoch_unix_s = kEpochUnixS - 600.0;
  std::vector<visibility::Tle> tl(visibility::kMaxSatellites);
  if (visibility::walker_delta(w, tl.data(), tl.size()) != visibility::WalkerError::kOk) return {};
  std::string s;
  for (unsigned i = 0; i < w.total; ++i) {
    char a[70], b[70];
    if (!visibility::format_tle(tl[i], a, b)) return {};
    s += std::string(tl[i].name) + "\n" + a + "\n" + b + "\n";
  }
  return s;
}

class TickRig {
 public:
  explicit TickRig(FilterKind kind) : rig_(params(), kind, static_cast<hal::UtcNs>(kEpochUnixS * 1e9)) {
    visibility::VisibilityParams vp;
    vp.enabled = true;
    vp.tle_files = {"mem:walker"};
    vp.stations = {{"EQ", 0.0, -40.0, 0.0, 5.0}, {"NORTH", 78.2, 15.4, 100.0, 10.0}};
    vp.flags = {{"WALKER-001-001", "EQ", 3},
                {"WALKER-002-003", "EQ", 3},
                {"WALKER-003-005", "NORTH", 7},
                {"WALKER-001-002", "NORTH", 31}};
    flags_ = std::make_unique<visibility::VisibilityFlagSource>();
    const auto rep = flags_->init(vp, {walker_tles()}, rig_.clock().utc_now());
    ok_ = rep.ok && rig_.bank().ok();
    error_ = rep.ok ? rig_.bank().error() : rep.error;
    sim::RigExtras x;
    x.flags = flags_.get();
    ok_ = ok_ && rig_.start(1, 0, x) == ExecStatus::kOk;
  }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

  // The sensor's frame for the coming tick (not part of the firmware's cost):
  // it reaches the bus at its sample time, inside the tick's capture window.
  void send_sample() { rig_.prepare_sample(); }
  // Drains what the firmware sent (the sensor port's ring); not firmware cost.
  std::uint32_t drain_bus() { return rig_.drain(); }
  // The measured unit: one executive tick.
  void tick() { rig_.tick(); }
  void step() {
    send_sample();
    tick();
    drain_bus();
  }
  const Executive& executive() { return rig_.executive(); }
  const protocol::CanEstimateOutput& output() { return rig_.output(); }

 private:
  static constexpr double kPadS = 2.0;  // lift-off 2 s after power-on: steady state is NAVIGATE
  static Params params() {
    Params p;
    p.sim.pad_s = kPadS;
    return p;
  }
  sim::CanRig rig_;
  std::unique_ptr<visibility::VisibilityFlagSource> flags_;
  bool ok_ = false;
  std::string error_;
};

}  // namespace bins::perf
