#include "bins/sim/sim_can.hpp"

namespace bins::sim {

SimCanBus::SimCanBus(hal::Clock& clock) : clock_(clock) {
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
  if (count_ == 0) return hal::Status::kEmpty;
  out = ring_[head_];
  head_ = (head_ + 1) % kRingFrames;
  --count_;
  ++c_.rx_frames;
  if (out.error) ++c_.error_frames;
  return hal::Status::kOk;
}

hal::Status SimCanBus::Port::send(const hal::CanFrame& frame) {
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
  f.t_ns = bus_->clock_.now();
  for (std::size_t i = 0; i < bus_->num_open_; ++i) {
    Port* p = bus_->open_ports_[i];
    if (p != this) p->deliver(f);
  }
  ++c_.tx_frames;
  return hal::Status::kOk;
}

}  // namespace bins::sim
