#pragma once
// Raw CAN frame interface (classic CAN, 11/29-bit ids). The SocketCAN backend
// and the sim bus both implement it, so the protocol layer above (codec,
// gyro input, estimate output) is the same code on the bench and in sim.
#include <array>
#include <cstdint>

#include "bins/hal/status.hpp"

namespace bins::hal {

struct CanFrame {
  std::uint32_t id = 0;   // 11-bit or 29-bit identifier (no flag bits)
  bool extended = false;  // 29-bit id
  bool error = false;     // error frame (class bits in id, details in data)
  std::uint8_t dlc = 0;   // 0..8
  std::array<std::uint8_t, 8> data{};
  MonoNs t_ns = 0;  // receive timestamp (kernel if available), Clock base (see RxTimeBase)
};

// How receive timestamps relate to the time base a bus logger on the same bus
// records (CLOCK_REALTIME in candump -l logs, whole microseconds): a frame
// received at CanFrame::t_ns (Clock base) is logged at t_ns + offset_ns.
// The firmware publishes it (BinsStart) so a replay can put the log back on
// the Clock base exactly.
struct RxTimeBase {
  std::int64_t offset_ns = 0;    // logger time - Clock time
  std::uint32_t generation = 0;  // +1 whenever offset_ns changes (a step of the logger's clock)
  bool exact = true;             // false: frames are stamped by the Clock at read time, not as logged
};

struct CanCounters {
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_dropped = 0;   // SO_RXQ_OVFL delta
  std::uint64_t rx_filtered = 0;  // rejected by the user-space id filter
  std::uint64_t tx_full = 0;      // ENOBUFS/EAGAIN
  std::uint64_t down_events = 0;  // ENETDOWN seen
  std::uint64_t reopens = 0;      // ENODEV -> reopen + rebind
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t controller_problems = 0;
  std::uint64_t io_errors = 0;
  std::uint64_t time_steps = 0;  // receive time base re-anchored (RxTimeBase::generation)
  int last_errno = 0;
};

class CanIface {
 public:
  virtual ~CanIface() = default;
  // kOk with one frame, kEmpty when none waiting; kDown/kNoDevice while the
  // interface is gone (recovery is attempted inside later calls). Never blocks.
  virtual Status receive(CanFrame& out) = 0;
  // The one bounded wait: blocks until a frame may be readable or until the
  // absolute monotonic deadline until_ns, whichever is first (never beyond it).
  // kOk if a frame may be readable, kEmpty at the deadline, kDown/kNoDevice
  // while the interface is gone (then it sleeps to the deadline).
  virtual Status wait_readable(MonoNs until_ns) = 0;
  // Queues one frame; kTxFull when the queue is full (dropped, counted). Never blocks.
  virtual Status send(const CanFrame& frame) = 0;
  virtual const CanCounters& counters() const = 0;
  // The receive timestamps' relation to a logger's time base. Never blocks.
  virtual RxTimeBase rx_time_base() const = 0;
};

}  // namespace bins::hal
