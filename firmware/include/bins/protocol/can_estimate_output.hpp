#pragma once
// hal::EstimateOutput on a CAN bus: each publish() sends, in this order,
// BinsRate, BinsSigma, BinsStatus, BinsCounters and the tick's replay record
// BinsTick (bins.dbc), the first four with the same 4-bit counter (tick mod
// 16), BinsTick with the tick mod 4096. Before the first tick's frames, and
// again whenever the bus's receive time base steps (RxTimeBase::generation),
// BinsStart goes first: the executive's time origin (EstimateMessage::start_ns)
// on the logger's time base, exact when the bus stamps frames as a logger
// records them and the origin is a whole microsecond there (start the
// executive at aligned_start()). A refused BinsStart is sent again with the
// next publish. Never blocks: the first frame the bus refuses ends the
// publish (the rest would meet the same full/down queue) and is counted:
// kTxFull -> tx_full, kDown/kNoDevice -> tx_down, other -> tx_errors;
// `published` counts publishes whose frames were all queued. The executive
// turns a failed publish into HealthBit tx_error.
// No heap; not thread-safe.
#include "bins/hal/can_iface.hpp"
#include "bins/hal/estimate_output.hpp"
#include "bins/protocol/can_params.hpp"

namespace bins::protocol {

class CanEstimateOutput final : public hal::EstimateOutput {
 public:
  CanEstimateOutput(hal::CanIface& bus, const CanParams& params);
  hal::Status publish(const hal::EstimateMessage& msg) override;
  const hal::EstimateOutputCounters& counters() const override { return counters_; }

 private:
  // Sends f with the given id and DLC; counts a refusal.
  hal::Status send(hal::CanFrame& f, std::uint32_t id, std::size_t dlc);
  void count_refusal(hal::Status st);  // st != kOk: tx_full, tx_down or tx_errors
  hal::Status send_start(hal::CanFrame& f, hal::MonoNs start_ns);

  hal::CanIface& bus_;
  CanParams p_;
  bool start_sent_ = false;
  std::uint32_t start_generation_ = 0;  // time base of the last BinsStart sent
  hal::EstimateOutputCounters counters_{};
};

// The first instant at or after now_ns (Clock base) that is a whole
// microsecond on the bus's logger time base: an executive started there has
// an origin BinsStart carries exactly.
hal::MonoNs aligned_start(hal::MonoNs now_ns, const hal::CanIface& bus);

}  // namespace bins::protocol
