#pragma once
// The executive wired on the simulated HAL, once, for every program and test
// that flies it in virtual time (bins-sim's Monte-Carlo, the allocation test,
// the tick-cost rig, the benchmarks). It runs the same Executive::tick() as
// bins-fw: sleep to the deadline, capture window, cycle, phase lock.
//
//   DirectRig: SimGyroInput (the model's samples with injected faults; the
//              truth of each sample for recorders).
//   CanRig:    the CAN path of bins-fw: a sensor node on port 0 of a SimCanBus,
//              CanGyroInput + CanEstimateOutput on port 1. The sensor's frames
//              are prepared outside the tick (prepare_sample) and put on the
//              bus at their sample time by the capture window's wait, as a real
//              bus delivers them; what the firmware sends is drained by drain().
//
// Time: power-on at t = 0 on a SimClock whose UTC at power-on is utc_at_start_ns.
// Lift-off by the executive's time trigger at sim.pad_s. Construction and
// start() are init (they may allocate); tick() does not.
#include <cstdint>
#include <optional>

#include "bins/config/params.hpp"
#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/protocol/can_estimate_output.hpp"
#include "bins/protocol/can_gyro_input.hpp"
#include "bins/sim/gyro_model.hpp"
#include "bins/sim/sim_can.hpp"
#include "bins/sim/sim_clock.hpp"
#include "bins/sim/sim_gyro_input.hpp"

namespace bins::sim {

// Optional collaborators of a rig's executive (not owned; they outlive it).
struct RigExtras {
  RateFilter* filter = nullptr;  // replaces the bank's filter (e.g. a wrapper)
  SampleObserver* observer = nullptr;
  WarningSink* warnings = nullptr;
  FlagSource* flags = nullptr;
  hal::DiscreteIo* discretes = nullptr;
  hal::RestartStore* restart = nullptr;
};

// Executive parameters of a sim run: the config's, lift-off at sim.pad_s.
ExecutiveParams sim_executive_params(const Params& p);

class DirectRig {
 public:
  DirectRig(const Params& p, FilterKind kind, const SimFaults& faults = {}, hal::UtcNs utc_at_start_ns = 0);
  // Draws run `run` of `seed`, wires the executive to `out` and starts it at t = 0.
  ExecStatus start(std::uint64_t seed, std::uint32_t run, hal::EstimateOutput& out, const RigExtras& x = {});
  ExecStatus tick() { return ex_->tick(); }

  const Params& params() const { return p_; }
  SimClock& clock() { return clock_; }
  SimGyroInput& gyro() { return gyro_; }
  const SimGyroInput& gyro() const { return gyro_; }
  FilterBank& bank() { return bank_; }
  RateFilter& filter() { return bank_.get(kind_); }
  Executive& executive() { return *ex_; }

 private:
  Params p_;
  FilterKind kind_;
  SimClock clock_;
  GyroModel model_;
  SimGyroInput gyro_;
  FilterBank bank_;
  std::optional<Executive> ex_;
};

class CanRig final : public FrameSource {
 public:
  CanRig(const Params& p, FilterKind kind, hal::UtcNs utc_at_start_ns = 0);
  ExecStatus start(std::uint64_t seed, std::uint32_t run, const RigExtras& x = {});
  // The sensor's next sample (model + encoding: not firmware work).
  void prepare_sample();
  ExecStatus tick() { return ex_->tick(); }
  // Reads back what the firmware sent; returns the number of frames.
  std::uint32_t drain();
  // prepare_sample(), tick(), drain().
  ExecStatus step();

  // FrameSource: the prepared frame at its sample time.
  hal::MonoNs next_frame_ns() const override { return pending_ ? frame_t_ns_ : INT64_MAX; }
  void emit_due(hal::MonoNs now_ns) override;

  const Params& params() const { return p_; }
  SimClock& clock() { return clock_; }
  SimCanBus& bus() { return bus_; }
  protocol::CanGyroInput& gyro() { return gyro_; }
  protocol::CanEstimateOutput& output() { return out_; }
  FilterBank& bank() { return bank_; }
  Executive& executive() { return *ex_; }
  std::uint64_t samples_sent() const { return k_ - 1; }

 private:
  Params p_;
  FilterKind kind_;
  SimClock clock_;
  SimCanBus bus_;
  SimCanBus::Port& sensor_;
  SimCanBus::Port& fw_port_;
  protocol::CanGyroInput gyro_;
  protocol::CanEstimateOutput out_;
  FilterBank bank_;
  GyroModel model_;
  std::optional<Executive> ex_;
  std::int64_t period_ns_;
  std::uint64_t k_ = 1;
  bool pending_ = false;
  hal::MonoNs frame_t_ns_ = 0;
  hal::CanFrame frame_{};
};

}  // namespace bins::sim
