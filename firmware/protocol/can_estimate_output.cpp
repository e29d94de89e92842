#include "bins/protocol/can_estimate_output.hpp"

#include "bins/protocol/codec.hpp"

namespace bins::protocol {

CanEstimateOutput::CanEstimateOutput(hal::CanIface& bus, const CanParams& params)
    : bus_(bus), p_(params) {}

hal::Status CanEstimateOutput::send(hal::CanFrame& f, std::uint32_t id, std::size_t dlc) {
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(dlc);
  const hal::Status st = bus_.send(f);
  switch (st) {
    case hal::Status::kOk: break;
    case hal::Status::kTxFull: ++counters_.tx_full; break;
    case hal::Status::kDown:
    case hal::Status::kNoDevice: ++counters_.tx_down; break;
    default: ++counters_.tx_errors; break;
  }
  return st;
}

hal::Status CanEstimateOutput::publish(const hal::EstimateMessage& msg) {
  const auto counter = static_cast<std::uint8_t>(msg.tick & 0xFu);
  EstimatePayload e;
  e.rate_dps = msg.rate_dps;
  e.sigma_dps = msg.sigma_dps;
  e.counter = counter;
  e.valid = msg.has_sample;
  StatusPayload s;
  s.mode = msg.mode;
  s.counter = counter;
  s.health = static_cast<std::uint16_t>(msg.health & 0xFFFFu);
  s.visibility = msg.visibility;
  CountersPayload c;
  c.slips = msg.slips;
  c.overruns = msg.overruns;
  c.rejected_samples = msg.rejected_samples;
  c.dropped_frames = msg.dropped_frames;

  // One frame, encoded in place (every message here fills all 8 data bytes)
  // and handed to the bus, which copies it.
  hal::CanFrame f{};
  auto* d = f.data.data();
  const std::size_t cap = f.data.size();
  hal::Status st = send(f, p_.rate_id, encode_rate(e, d, cap));
  if (st == hal::Status::kOk) st = send(f, p_.sigma_id, encode_sigma(e, d, cap));
  if (st == hal::Status::kOk) st = send(f, p_.status_id, encode_status(s, d, cap));
  if (st == hal::Status::kOk) st = send(f, p_.counters_id, encode_counters(c, d, cap));
  // The bus's errno after this publish's last send (nothing reads it in between).
  counters_.last_errno = bus_.counters().last_errno;
  if (st != hal::Status::kOk) return st;
  ++counters_.published;
  return hal::Status::kOk;
}

}  // namespace bins::protocol
