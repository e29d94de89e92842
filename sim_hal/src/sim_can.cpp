#include "bins/sim/sim_can.hpp"

namespace bins::sim {

namespace {
constexpr int kMaxWaitSteps = 64;
}

SimCanBus::SimCanBus(hal::Clock& clock) : clock_(clock), utc_offset_ns_(clock.utc_now() - clock.now()) {
  for (Port& p : ports_) p.bus_ = this;
}

SimCanBus::Port& SimCanBus::port(std::size_t i) {
  Port& p = ports_[i < kMaxPorts ? i : kMaxPorts - 1];
  p.open_ = true;
  num_open_ = 0;
  for (Port& q : ports_) {
    if (q.open_) open_ports_[num_open_++] = &q;
  }
  return p;
}

void SimCanBus::Port::deliver(const hal::CanFrame& f) {
  if (count_ == kRingFrames) {
    ++c_.rx_dropped;
    return;
  }
  ring_[(head_ + count_) % kRingFrames] = f;
  ++count_;
}

hal::Status SimCanBus::Port::receive(hal::CanFrame& out) {
  if (bus_->down_) return hal::Status::kDown;
  if (count_ == 0 && bus_->source_ != nullptr) bus_->source_->emit_due(bus_->clock_.now());
  if (count_ == 0) return hal::Status::kEmpty;
  out = ring_[head_];
  head_ = (head_ + 1) % kRingFrames;
  --count_;
  ++c_.rx_frames;
  if (out.error) ++c_.error_frames;
  return hal::Status::kOk;
}

hal::Status SimCanBus::Port::wait_readable(hal::MonoNs until_ns) {
  hal::Clock& clock = bus_->clock_;
  FrameSource* src = bus_->source_;
  // Bounded: a source always advances its next frame time when it emits.
  for (int i = 0; i < kMaxWaitSteps && count_ == 0 && clock.now() < until_ns; ++i) {
    const hal::MonoNs next = src != nullptr ? src->next_frame_ns() : until_ns;
    (void)clock.sleep_until(next < until_ns ? next : until_ns);
    if (src != nullptr) src->emit_due(clock.now());
  }
  if (bus_->down_) return hal::Status::kDown;
  return count_ > 0 ? hal::Status::kOk : hal::Status::kEmpty;
}

hal::Status SimCanBus::Port::send(const hal::CanFrame& frame) { return send_stamped(frame, bus_->clock_.now()); }

hal::Status SimCanBus::Port::send_stamped(const hal::CanFrame& frame, hal::MonoNs t_ns) {
  if (frame.dlc > 8) return hal::Status::kInvalid;
  if (bus_->down_) {
    ++c_.down_events;
    return hal::Status::kDown;
  }
  if (tx_full_) {
    ++c_.tx_full;
    return hal::Status::kTxFull;
  }
  hal::CanFrame f = frame;
  f.t_ns = t_ns;
  for (std::size_t i = 0; i < bus_->num_open_; ++i) {
    Port* p = bus_->open_ports_[i];
    if (p != this) p->deliver(f);
  }
  ++c_.tx_frames;
  return hal::Status::kOk;
}

}  // namespace bins::sim
