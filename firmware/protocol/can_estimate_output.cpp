#include "bins/protocol/can_estimate_output.hpp"

#include "bins/protocol/codec.hpp"

namespace bins::protocol {

CanEstimateOutput::CanEstimateOutput(hal::CanIface& bus, const CanParams& params)
    : bus_(bus), p_(params) {}

hal::Status CanEstimateOutput::send(std::uint32_t id, const std::uint8_t* data, std::size_t dlc) {
  hal::CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(dlc);
  for (std::size_t i = 0; i < dlc; ++i) f.data[i] = data[i];
  const hal::Status st = bus_.send(f);
  switch (st) {
    case hal::Status::kOk: break;
    case hal::Status::kTxFull: ++counters_.tx_full; break;
    case hal::Status::kDown:
    case hal::Status::kNoDevice: ++counters_.tx_down; break;
    default: ++counters_.tx_errors; break;
  }
  counters_.last_errno = bus_.counters().last_errno;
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

  Payload buf{};
  std::size_t n = encode_rate(e, buf.data(), buf.size());
  hal::Status st = send(p_.rate_id, buf.data(), n);
  if (st != hal::Status::kOk) return st;
  n = encode_sigma(e, buf.data(), buf.size());
  if ((st = send(p_.sigma_id, buf.data(), n)) != hal::Status::kOk) return st;
  n = encode_status(s, buf.data(), buf.size());
  if ((st = send(p_.status_id, buf.data(), n)) != hal::Status::kOk) return st;
  n = encode_counters(c, buf.data(), buf.size());
  if ((st = send(p_.counters_id, buf.data(), n)) != hal::Status::kOk) return st;
  ++counters_.published;
  return hal::Status::kOk;
}

}  // namespace bins::protocol
