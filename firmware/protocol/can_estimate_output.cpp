#include "bins/protocol/can_estimate_output.hpp"

#include "bins/core/mode.hpp"
#include "bins/protocol/codec.hpp"

namespace bins::protocol {

CanEstimateOutput::CanEstimateOutput(hal::CanIface& bus, const CanParams& params) : bus_(bus), p_(params) {}

hal::Status CanEstimateOutput::send(hal::CanFrame& f, std::uint32_t id, std::size_t dlc) {
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(dlc);
  const hal::Status st = bus_.send(f);
  if (st != hal::Status::kOk) count_refusal(st);  // one test on the path every frame takes
  return st;
}

void CanEstimateOutput::count_refusal(hal::Status st) {
  switch (st) {
    case hal::Status::kTxFull: ++counters_.tx_full; break;
    case hal::Status::kDown:
    case hal::Status::kNoDevice: ++counters_.tx_down; break;
    default: ++counters_.tx_errors; break;
  }
}

hal::Status CanEstimateOutput::send_start(hal::CanFrame& f, hal::MonoNs start_ns) {
  const hal::RxTimeBase tb = bus_.rx_time_base();
  const std::int64_t logged_ns = start_ns + tb.offset_ns;
  StartPayload sp;
  sp.start_us = static_cast<std::uint64_t>(logged_ns / 1000);
  sp.time_base = static_cast<std::uint8_t>(tb.generation);
  sp.exact = tb.exact && logged_ns % 1000 == 0;
  const hal::Status st = send(f, p_.start_id, encode_start(sp, f.data.data(), f.data.size()));
  if (st == hal::Status::kOk) {
    start_sent_ = true;
    start_generation_ = tb.generation;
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
  s.health = msg.health;
  s.visibility = msg.visibility;
  CountersPayload c;
  c.slips = msg.slips;
  c.overruns = msg.overruns;
  c.rejected_samples = msg.rejected_samples;
  c.dropped_frames = msg.dropped_frames;
  TickPayload t;
  t.tick = msg.tick;
  t.frames_read = msg.frames_read;
  t.drain_frames = msg.drain_frames;
  t.samples = msg.samples_polled;
  t.slips = msg.slips;
  t.overruns = msg.overruns;
  t.tx_failed = (msg.health & health_mask(kHealthTxError)) != 0;
  t.input_error = (msg.health & health_mask(kHealthBusDown)) != 0;

  // One frame, encoded in place (every message here fills all 8 data bytes)
  // and handed to the bus, which copies it.
  hal::CanFrame f{};
  auto* d = f.data.data();
  const std::size_t cap = f.data.size();
  hal::Status st = hal::Status::kOk;
  if (!start_sent_ || bus_.rx_time_base().generation != start_generation_) st = send_start(f, msg.start_ns);
  if (st == hal::Status::kOk) st = send(f, p_.rate_id, encode_rate(e, d, cap));
  if (st == hal::Status::kOk) st = send(f, p_.sigma_id, encode_sigma(e, d, cap));
  if (st == hal::Status::kOk) st = send(f, p_.status_id, encode_status(s, d, cap));
  if (st == hal::Status::kOk) st = send(f, p_.counters_id, encode_counters(c, d, cap));
  if (st == hal::Status::kOk) st = send(f, p_.tick_id, encode_tick(t, d, cap));
  // The bus's errno after this publish's last send (nothing reads it in between).
  counters_.last_errno = bus_.counters().last_errno;
  if (st != hal::Status::kOk) return st;
  ++counters_.published;
  return hal::Status::kOk;
}

hal::MonoNs aligned_start(hal::MonoNs now_ns, const hal::CanIface& bus) {
  const std::int64_t rem = (now_ns + bus.rx_time_base().offset_ns) % 1000;
  return rem == 0 ? now_ns : now_ns + (rem > 0 ? 1000 - rem : -rem);
}

}  // namespace bins::protocol
