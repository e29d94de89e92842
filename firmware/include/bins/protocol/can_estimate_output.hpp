#pragma once
// hal::EstimateOutput on a CAN bus: each publish() sends, in this order,
// BinsRate, BinsSigma, BinsStatus and BinsCounters (bins.dbc), all four with
// the same 4-bit counter (tick mod 16). Never blocks: the first frame the
// bus refuses ends the publish (the rest would meet the same full/down
// queue) and is counted: kTxFull -> tx_full, kDown/kNoDevice -> tx_down,
// other -> tx_errors; `published` counts publishes whose four frames were
// all queued. The executive turns a failed publish into HealthBit tx_error.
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

  hal::CanIface& bus_;
  CanParams p_;
  hal::EstimateOutputCounters counters_{};
};

}  // namespace bins::protocol
