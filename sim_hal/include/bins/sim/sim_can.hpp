#pragma once
// In-memory CAN bus for in-process tests and the simulation: up to kMaxPorts
// ports, each a hal::CanIface with a fixed receive ring. A frame sent on one
// port is delivered to every other open port (like a real bus without
// loopback to the sender), stamped with the clock's now(). No heap: the bus
// owns all rings; construct it once at init.
//
// Fault knobs (tests): set_down() makes every port return kDown (ENETDOWN
// equivalent: nothing sent or received, queued frames kept);
// Port::set_tx_full() makes that port's send() return kTxFull.
// A full receive ring drops the new frame and counts rx_dropped on the receiver.
#include <array>
#include <cstddef>

#include "bins/hal/can_iface.hpp"
#include "bins/hal/clock.hpp"

namespace bins::sim {

class SimCanBus {
 public:
  static constexpr std::size_t kMaxPorts = 4;
  static constexpr std::size_t kRingFrames = 512;

  class Port final : public hal::CanIface {
   public:
    hal::Status receive(hal::CanFrame& out) override;
    hal::Status send(const hal::CanFrame& frame) override;
    const hal::CanCounters& counters() const override { return c_; }
    void set_tx_full(bool full) { tx_full_ = full; }
    std::size_t queued() const { return count_; }

   private:
    friend class SimCanBus;
    void deliver(const hal::CanFrame& f);
    SimCanBus* bus_ = nullptr;
    bool open_ = false;
    bool tx_full_ = false;
    std::array<hal::CanFrame, kRingFrames> ring_{};
    std::size_t head_ = 0, count_ = 0;
    hal::CanCounters c_{};
  };

  explicit SimCanBus(hal::Clock& clock);
  SimCanBus(const SimCanBus&) = delete;
  SimCanBus& operator=(const SimCanBus&) = delete;

  // Opens port i (0 <= i < kMaxPorts) and returns it; the same object each call.
  Port& port(std::size_t i);
  void set_down(bool down) { down_ = down; }
  bool down() const { return down_; }

 private:
  hal::Clock& clock_;
  bool down_ = false;
  std::array<Port, kMaxPorts> ports_{};
  // The open ports in index order (send() delivers to these, not all kMaxPorts).
  std::array<Port*, kMaxPorts> open_ports_{};
  std::size_t num_open_ = 0;
};

}  // namespace bins::sim
