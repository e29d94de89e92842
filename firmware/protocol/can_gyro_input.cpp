#include "bins/protocol/can_gyro_input.hpp"

#include "bins/protocol/codec.hpp"

namespace bins::protocol {

CanGyroInput::CanGyroInput(hal::CanIface& bus, const CanParams& params) : bus_(bus), p_(params) {}

void CanGyroInput::sync_bus_counters() {
  const hal::CanCounters& c = bus_.counters();
  gyro_counters_.dropped_overflow = c.rx_dropped + ring_dropped_;
  gyro_counters_.reopen_count = c.reopens;
  gyro_counters_.io_errors = c.io_errors;
  gyro_counters_.last_errno = c.last_errno;
}

void CanGyroInput::handle(const hal::CanFrame& f) {
  ++gyro_counters_.frames_received;
  if (f.error) {
    ++gyro_counters_.bus_errors;
    return;
  }
  if (!f.extended && f.id == p_.gyro_id) {
    GyroPayload g;
    const DecodeStatus st = decode_gyro(f.data.data(), f.dlc, g);
    if (st == DecodeStatus::kBadLength) {
      ++gyro_counters_.bad_length;
      return;
    }
    if (st != DecodeStatus::kOk) {
      ++gyro_counters_.bad_crc;
      return;
    }
    if (have_seq_) {
      const auto delta = static_cast<std::int8_t>(static_cast<std::uint8_t>(g.seq - (wide_seq_ & 0xFFu)));
      wide_seq_ = static_cast<std::uint32_t>(static_cast<std::int64_t>(wide_seq_) + delta);
    } else {
      wide_seq_ = g.seq;
      have_seq_ = true;
    }
    if (gyro_count_ == kGyroRing) {  // caller not draining: drop the oldest
      gyro_head_ = (gyro_head_ + 1) % kGyroRing;
      --gyro_count_;
      ++ring_dropped_;
    }
    hal::GyroSample& s = gyro_ring_[(gyro_head_ + gyro_count_) % kGyroRing];
    s.t_ns = f.t_ns;
    s.seq = wide_seq_;
    s.rate_dps = g.rate_dps;
    ++gyro_count_;
    return;
  }
  if (!f.extended && f.id == p_.command_id) {
    hal::Command c = hal::Command::kNone;
    if (decode_command(f.data.data(), f.dlc, c) != DecodeStatus::kOk || cmd_count_ == kCmdRing) {
      ++cmd_counters_.rejected;
      return;
    }
    cmd_ring_[(cmd_head_ + cmd_count_) % kCmdRing] = hal::CommandEvent{c, f.t_ns};
    ++cmd_count_;
    return;
  }
  ++gyro_counters_.unknown_id;
}

hal::Status CanGyroInput::pump(bool want_gyro) {
  hal::Status last = hal::Status::kEmpty;
  for (std::uint32_t i = 0; i < p_.max_frames_per_poll; ++i) {
    if (want_gyro ? gyro_count_ > 0 : cmd_count_ > 0) break;
    hal::CanFrame f;
    last = bus_.receive(f);
    if (last != hal::Status::kOk) break;
    handle(f);
  }
  sync_bus_counters();
  return last;
}

bool CanGyroInput::sample_waiting(hal::MonoNs t_min_ns) {
  auto newest_fresh = [&] {
    return gyro_count_ > 0 && gyro_ring_[(gyro_head_ + gyro_count_ - 1) % kGyroRing].t_ns >= t_min_ns;
  };
  for (std::uint32_t i = 0; i < p_.max_frames_per_poll && !newest_fresh(); ++i) {
    hal::CanFrame f;
    if (bus_.receive(f) != hal::Status::kOk) break;
    handle(f);
  }
  sync_bus_counters();
  return newest_fresh();
}

hal::Status CanGyroInput::poll(hal::GyroSample& out) {
  const hal::Status st = gyro_count_ > 0 ? hal::Status::kOk : pump(true);
  if (gyro_count_ == 0) return st == hal::Status::kOk ? hal::Status::kEmpty : st;
  out = gyro_ring_[gyro_head_];
  gyro_head_ = (gyro_head_ + 1) % kGyroRing;
  --gyro_count_;
  ++gyro_counters_.samples_ok;
  return hal::Status::kOk;
}

hal::Status CanGyroInput::poll_command(hal::CommandEvent& out) {
  const hal::Status st = cmd_count_ > 0 ? hal::Status::kOk : pump(false);
  if (cmd_count_ == 0) return st == hal::Status::kOk ? hal::Status::kEmpty : st;
  out = cmd_ring_[cmd_head_];
  cmd_head_ = (cmd_head_ + 1) % kCmdRing;
  --cmd_count_;
  ++cmd_counters_.accepted;
  return hal::Status::kOk;
}

}  // namespace bins::protocol
