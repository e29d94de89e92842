#pragma once
// One steady-state firmware tick as the flight computer runs it, in memory:
// a gyro CAN frame (encoded by the "sensor" on port 0 of the sim bus) is
// decoded by CanGyroInput on port 1, validated by the executive, folded into
// the selected filter, the visibility flags are looked up (VisibilityFlagSource
// over a 24-satellite Walker constellation, 2 stations, 4 pairs), and the
// estimate/status/counters frames are encoded by CanEstimateOutput back onto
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
#include "bins/visibility/constellation.hpp"
#include "bins/visibility/flag_source.hpp"
#include "bins/visibility/tle.hpp"

namespace bins::perf {

inline constexpr double kEpochUnixS = 1797206400.0;  // 2026-12-14T00:00:00Z

inline std::string walker_tles() {
  visibility::WalkerParams w;
  w.total = 24; w.planes = 3; w.phasing = 1; w.altitude_km = 1414.0; w.inclination_deg = 52.0;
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
  explicit TickRig(FilterKind kind)
      : clock_(0, static_cast<hal::UtcNs>(kEpochUnixS * 1e9)),
        bus_(clock_),
        sensor_(bus_.port(0)),
        fw_port_(bus_.port(1)),
        gyro_(fw_port_, p_.can),
        out_(fw_port_, p_.can),
        bank_(p_),
        model_(sim_params(), p_.program) {
    model_.start_run(1, 0);
    visibility::VisibilityParams vp;
    vp.enabled = true;
    vp.tle_files = {"mem:walker"};
    vp.stations = {{"EQ", 0.0, -40.0, 0.0, 5.0}, {"NORTH", 78.2, 15.4, 100.0, 10.0}};
    vp.flags = {{"WALKER-001-001", "EQ", 3}, {"WALKER-002-003", "EQ", 3},
                {"WALKER-003-005", "NORTH", 7}, {"WALKER-001-002", "NORTH", 31}};
    flags_ = std::make_unique<visibility::VisibilityFlagSource>();
    const auto rep = flags_->init(vp, {walker_tles()}, clock_.utc_now());
    ok_ = rep.ok && bank_.ok();
    error_ = rep.ok ? bank_.error() : rep.error;
    ExecutiveParams ep = p_.executive;
    ep.liftoff_time_s = kPadS;  // time-based lift-off: steady state is NAVIGATE
    ExecutiveWiring w;
    w.clock = &clock_;
    w.gyro = &gyro_;
    w.output = &out_;
    w.filter = &bank_.get(kind);
    w.commands = &gyro_.commands();
    w.flags = flags_.get();
    ex_ = std::make_unique<Executive>(ep, w);
    ok_ = ok_ && ex_->start_at(0) == ExecStatus::kOk;
  }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

  // The sensor's frame for the coming tick (not part of the firmware's cost).
  void send_sample() {
    protocol::GyroPayload g;
    const auto m = model_.sample(static_cast<double>(clock_.now()) * 1e-9);
    g.rate_dps = {m.measured_dps[0], m.measured_dps[1], m.measured_dps[2]};
    g.seq = static_cast<std::uint8_t>(k_ & 0xFF);
    hal::CanFrame f{};
    f.id = p_.can.gyro_id;
    f.dlc = static_cast<std::uint8_t>(protocol::encode_gyro(g, f.data.data(), f.data.size()));
    sensor_.send(f);
    ++k_;
  }
  // Drains what the firmware sent (the sensor port's ring); not firmware cost.
  std::uint32_t drain_bus() {
    hal::CanFrame f{};
    std::uint32_t n = 0;
    while (sensor_.receive(f) == hal::Status::kOk) ++n;
    return n;
  }
  // The measured unit: one executive tick.
  void tick() { ex_->tick(); }
  void step() {
    send_sample();
    tick();
    drain_bus();
  }
  const Executive& executive() const { return *ex_; }
  const protocol::CanEstimateOutput& output() const { return out_; }

 private:
  static constexpr double kPadS = 2.0;
  SimParams sim_params() const {
    SimParams s = p_.sim;
    s.pad_s = kPadS;
    return s;
  }
  Params p_{};
  sim::SimClock clock_;
  sim::SimCanBus bus_;
  sim::SimCanBus::Port& sensor_;
  sim::SimCanBus::Port& fw_port_;
  protocol::CanGyroInput gyro_;
  protocol::CanEstimateOutput out_;
  FilterBank bank_;
  sim::GyroModel model_;
  std::unique_ptr<visibility::VisibilityFlagSource> flags_;
  std::unique_ptr<Executive> ex_;
  std::uint64_t k_ = 0;
  bool ok_ = false;
  std::string error_;
};

}  // namespace bins::perf
