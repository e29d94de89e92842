#include "bins/sim/sim_rig.hpp"

#include <cmath>

#include "bins/protocol/codec.hpp"

namespace bins::sim {

namespace {
std::int64_t period_of(const Params& p) { return std::llround(p.executive.period_s * 1e9); }

ExecutiveWiring wiring(hal::Clock& clock, hal::GyroInput& gyro, hal::SampleWait& wait, hal::EstimateOutput& out,
                       RateFilter& filter, const RigExtras& x) {
  ExecutiveWiring w;
  w.clock = &clock;
  w.gyro = &gyro;
  w.sample_wait = &wait;
  w.output = &out;
  w.filter = x.filter != nullptr ? x.filter : &filter;
  w.observer = x.observer;
  w.warnings = x.warnings;
  w.flags = x.flags;
  w.discretes = x.discretes;
  w.restart = x.restart;
  return w;
}
}  // namespace

ExecutiveParams sim_executive_params(const Params& p) {
  ExecutiveParams ep = p.executive;
  ep.liftoff_time_s = p.sim.pad_s;
  return ep;
}

DirectRig::DirectRig(const Params& p, FilterKind kind, const SimFaults& faults, hal::UtcNs utc_at_start_ns)
    : p_(p),
      kind_(kind),
      clock_(0, utc_at_start_ns),
      model_(p_.sim, p_.program),
      gyro_(clock_, model_, period_of(p_), faults),
      bank_(p_) {}

ExecStatus DirectRig::start(std::uint64_t seed, std::uint32_t run, hal::EstimateOutput& out, const RigExtras& x) {
  gyro_.start_run(seed, run);
  ex_.emplace(sim_executive_params(p_), wiring(clock_, gyro_, gyro_, out, bank_.get(kind_), x));
  return ex_->start_at(0);
}

CanRig::CanRig(const Params& p, FilterKind kind, hal::UtcNs utc_at_start_ns)
    : p_(p),
      kind_(kind),
      clock_(0, utc_at_start_ns),
      bus_(clock_),
      sensor_(bus_.port(0)),
      fw_port_(bus_.port(1)),
      gyro_(fw_port_, p_.can),
      out_(fw_port_, p_.can),
      bank_(p_),
      model_(p_.sim, p_.program),
      period_ns_(period_of(p_)) {
  bus_.set_source(this);
}

ExecStatus CanRig::start(std::uint64_t seed, std::uint32_t run, const RigExtras& x) {
  model_.start_run(seed, run);
  k_ = 1;
  pending_ = false;
  ex_.emplace(sim_executive_params(p_), wiring(clock_, gyro_, gyro_, out_, bank_.get(kind_), x));
  return ex_->start_at(protocol::aligned_start(0, fw_port_));
}

void CanRig::prepare_sample() {
  if (pending_) return;
  const GyroTruthSample ts = model_.sample(static_cast<double>(k_) * p_.executive.period_s);
  protocol::GyroPayload g;
  for (int a = 0; a < 3; ++a) g.rate_dps[static_cast<std::size_t>(a)] = ts.measured_dps[a];
  g.seq = static_cast<std::uint8_t>(k_);
  frame_ = hal::CanFrame{};
  frame_.id = p_.can.gyro_id;
  frame_.dlc = static_cast<std::uint8_t>(protocol::encode_gyro(g, frame_.data.data(), frame_.data.size()));
  frame_t_ns_ = static_cast<hal::MonoNs>(k_) * period_ns_;
  pending_ = true;
}

void CanRig::emit_due(hal::MonoNs now_ns) {
  if (!pending_ || frame_t_ns_ > now_ns) return;
  (void)sensor_.send_stamped(frame_, frame_t_ns_);
  pending_ = false;
  ++k_;
}

std::uint32_t CanRig::drain() {
  hal::CanFrame f{};
  std::uint32_t n = 0;
  while (sensor_.receive(f) == hal::Status::kOk) ++n;
  return n;
}

ExecStatus CanRig::step() {
  prepare_sample();
  const ExecStatus st = tick();
  drain();
  return st;
}

}  // namespace bins::sim
