#include "bins/sim/can_gyro_sensor.hpp"

#include <cmath>

#include "bins/protocol/codec.hpp"

namespace bins::sim {

CanGyroSensor::CanGyroSensor(const Params& p, SimCanBus::Port& port, hal::MonoNs t0_ns)
    : p_(p), port_(port), model_(p.sim, p.program), t0_(t0_ns), period_ns_(std::llround(p.executive.period_s * 1e9)) {
  model_.start_run(p.sim.seed, 0);
}

hal::MonoNs CanGyroSensor::next_frame_ns() const { return t0_ + static_cast<std::int64_t>(k_) * period_ns_; }

void CanGyroSensor::emit_due(hal::MonoNs now_ns) {
  while (next_frame_ns() <= now_ns) {
    const hal::MonoNs t = next_frame_ns();
    const GyroTruthSample ts = model_.sample(static_cast<double>(k_) * p_.executive.period_s);
    hal::CanFrame f;
    if (!liftoff_sent_ && ts.flight_time_s >= 0.0) {
      f.id = p_.can.command_id;
      f.dlc = static_cast<std::uint8_t>(protocol::encode_command(hal::Command::kLiftoff, f.data.data(), 8));
      (void)port_.send_stamped(f, t);
      liftoff_sent_ = true;
    }
    protocol::GyroPayload g;
    for (int a = 0; a < 3; ++a) g.rate_dps[static_cast<std::size_t>(a)] = ts.measured_dps[a];
    g.seq = static_cast<std::uint8_t>(k_);
    f.id = p_.can.gyro_id;
    f.dlc = static_cast<std::uint8_t>(protocol::encode_gyro(g, f.data.data(), 8));
    (void)port_.send_stamped(f, t);
    ++k_;
  }
}

}  // namespace bins::sim
