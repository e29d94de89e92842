#pragma once
// Gyro samples and commands from a CAN bus: hal::GyroInput and
// hal::CommandInput over any hal::CanIface (SocketCAN or the sim bus), so the
// bench and the simulation run the same protocol code.
//
// Each poll reads at most CanParams::max_frames_per_poll frames (bounded work
// under an unknown-id flood) and stops at the first sample (GyroInput::poll)
// or command (CommandInput::poll); the other kind is kept in a small fixed
// ring for the other poll. Frames that fail to decode are counted and dropped
// (never returned): wrong DLC -> bad_length, CRC -> bad_crc, other ids ->
// unknown_id, error frames -> bus_errors; commands with a bad key/CRC/DLC ->
// CommandInputCounters::rejected. Values are passed on as decoded (NaN for an
// invalid axis): range and sequence checks are the executive's.
//
// The 8-bit sequence number is widened to 32 bits by the signed modular
// difference to the previous one (+1..+127 ahead, 0 duplicate, -128..-1 back),
// so gaps, duplicates and reordering stay visible to the executive.
// Time: GyroSample::t_ns / CommandEvent::t_ns = the frame's receive timestamp.
// No heap, never blocks; not thread-safe (one executive thread).
#include <array>
#include <cstdint>

#include "bins/hal/can_iface.hpp"
#include "bins/hal/command_input.hpp"
#include "bins/hal/gyro_input.hpp"
#include "bins/protocol/can_params.hpp"

namespace bins::protocol {

// The CommandInput is a member view (commands()): GyroInput::counters() and
// CommandInput::counters() differ only in return type, so one class cannot
// override both. Both views share the bus, the rings and the pump.
class CanGyroInput final : public hal::GyroInput, public hal::SampleWait {
 public:
  CanGyroInput(hal::CanIface& bus, const CanParams& params);
  ~CanGyroInput() override = default;
  CanGyroInput(const CanGyroInput&) = delete;
  CanGyroInput& operator=(const CanGyroInput&) = delete;

  hal::Status poll(hal::GyroSample& out) override;
  const hal::GyroInputCounters& counters() const override { return gyro_counters_; }
  hal::CommandInput& commands() { return commands_; }
  // SampleWait: reads the bus into the ring (bounded like poll()) without
  // handing samples out; true when the newest is stamped at or after t_min_ns,
  // so a late sample still queued from the previous period does not end the
  // wait for this period's sample.
  bool sample_waiting(hal::MonoNs t_min_ns) override;
  // SampleWait: the bus's bounded wait (CanIface::wait_readable).
  void wait_input(hal::MonoNs until_ns) override { (void)bus_.wait_readable(until_ns); }
  const hal::CommandInputCounters& command_counters() const { return cmd_counters_; }

 private:
  class Commands final : public hal::CommandInput {
   public:
    explicit Commands(CanGyroInput& owner) : owner_(owner) {}
    hal::Status poll(hal::CommandEvent& out) override { return owner_.poll_command(out); }
    const hal::CommandInputCounters& counters() const override { return owner_.cmd_counters_; }

   private:
    CanGyroInput& owner_;
  };
  hal::Status poll_command(hal::CommandEvent& out);
  hal::Status pump(bool want_gyro);
  void handle(const hal::CanFrame& f);
  void sync_bus_counters();

  static constexpr std::size_t kGyroRing = 16;
  static constexpr std::size_t kCmdRing = 4;

  hal::CanIface& bus_;
  CanParams p_;
  std::array<hal::GyroSample, kGyroRing> gyro_ring_{};
  std::size_t gyro_head_ = 0, gyro_count_ = 0;
  std::array<hal::CommandEvent, kCmdRing> cmd_ring_{};
  std::size_t cmd_head_ = 0, cmd_count_ = 0;
  bool have_seq_ = false;
  std::uint32_t wide_seq_ = 0;
  std::uint64_t ring_dropped_ = 0;  // samples lost because the caller did not drain
  hal::GyroInputCounters gyro_counters_{};
  hal::CommandInputCounters cmd_counters_{};
  Commands commands_{*this};
};

}  // namespace bins::protocol
