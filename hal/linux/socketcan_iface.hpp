#pragma once
// hal::CanIface on a Linux SocketCAN raw socket (classic CAN).
//
// Init (open()): PF_CAN/SOCK_RAW/CAN_RAW socket bound to the named interface;
//  - kernel receive filter (CAN_RAW_FILTER) for the configured ids; if the
//    kernel refuses it (qemu-user refuses every CAN_RAW option) every frame
//    is read and non-matching ones are dropped in user space (rx_filtered);
//  - error frames (CAN_RAW_ERR_FILTER = CAN_ERR_MASK), classified into
//    bus_off, error_passive (controller RX/TX passive) and
//    controller_problems (other controller/protocol/transceiver errors);
//  - receive timestamps: SO_TIMESTAMPNS, else SO_TIMESTAMP, else the clock at
//    read time (timestamp_source()); kernel stamps are CLOCK_REALTIME,
//    truncated to whole microseconds (what candump -l logs of the same frame)
//    and moved onto the Clock's monotonic base with a fixed offset
//    (RxTimeAnchor: measured at open(), re-checked once per drain after each
//    kEmpty, moved only by a step of the realtime clock, counted in
//    time_steps); rx_time_base() reports it (exact unless clock-stamped);
//  - SO_RXQ_OVFL: frames the kernel dropped on a full receive queue -> rx_dropped.
// Run time (receive/send): non-blocking (MSG_DONTWAIT), no heap, bounded:
//  - receive() skips at most kMaxSkip user-filtered frames per call;
//  - send() never waits: ENOBUFS/EAGAIN -> kTxFull (frame dropped, tx_full);
//  - ENETDOWN -> kDown (down_events counts transitions); while down, receive()
//    keeps returning kDown until the interface is up again (checked with
//    SIOCGIFFLAGS every retry interval); frames then resume on the same socket;
//  - ENODEV/ENXIO (interface deleted) -> kNoDevice; the socket is closed and
//    reopened + re-bound by name from later calls, at most once per retry
//    interval, until the interface exists again (reopens).
// Not thread-safe: one owner (the executive thread, or a tool).
#include <array>
#include <cstddef>
#include <cstdint>

#include "bins/hal/can_iface.hpp"
#include "bins/hal/clock.hpp"
#include "rx_time_anchor.hpp"

struct can_frame;  // <linux/can.h>, kept out of this header's users

namespace bins::hal_linux {

enum class TimestampSource : std::uint8_t { kNanoseconds = 0, kMicroseconds = 1, kClock = 2 };

struct SocketCanConfig {
  static constexpr std::size_t kMaxIds = 16;
  const char* interface = "vcan0";               // copied at construction (<= 15 chars)
  std::array<std::uint32_t, kMaxIds> rx_ids{};   // 11-bit ids to receive
  std::size_t num_rx_ids = 0;                    // 0: receive every id
  bool receive_enabled = true;                   // false: transmit-only (empty kernel filter)
  bool error_frames = true;                      // subscribe to error frames
  std::int64_t retry_interval_ns = 200'000'000;  // reopen / up-check period
  int rcvbuf_bytes = 0;                          // >0: SO_RCVBUF
  int sndbuf_bytes = 0;                          // >0: SO_SNDBUF (bounds the tx queue)
  // Test/diagnostic knobs: behave as if the kernel refused the option.
  bool force_user_filter = false;
  TimestampSource best_timestamp = TimestampSource::kNanoseconds;
};

class SocketCanIface final : public hal::CanIface {
 public:
  static constexpr int kMaxSkip = 256;

  SocketCanIface(hal::Clock& clock, const SocketCanConfig& cfg);
  ~SocketCanIface() override;
  SocketCanIface(const SocketCanIface&) = delete;
  SocketCanIface& operator=(const SocketCanIface&) = delete;

  // Opens and binds (init). kOk; kNoDevice if the interface does not exist
  // (later calls keep retrying); kError if PF_CAN is unavailable (errno kept).
  hal::Status open();

  hal::Status receive(hal::CanFrame& out) override;
  hal::Status send(const hal::CanFrame& frame) override;
  // ppoll on the socket up to the deadline (EINTR returns early, kEmpty).
  hal::Status wait_readable(hal::MonoNs until_ns) override;
  const hal::CanCounters& counters() const override { return c_; }
  hal::RxTimeBase rx_time_base() const override {
    return hal::RxTimeBase{anchor_.offset_ns(), anchor_.generation(), ts_source_ != TimestampSource::kClock};
  }

  bool is_open() const { return fd_ >= 0; }
  bool kernel_filter() const { return kernel_filter_; }
  bool error_frames_enabled() const { return err_filter_; }
  bool overflow_counting() const { return rxq_ovfl_; }
  TimestampSource timestamp_source() const { return ts_source_; }
  const char* interface() const { return ifname_.data(); }

 private:
  enum class ReadKind : std::uint8_t { kFrame, kSkip, kDone };
  struct ReadResult {
    ReadKind kind;
    hal::Status status;  // kDone: what receive() returns
  };
  hal::Status ready_to_receive();
  ReadResult read_one(can_frame& cf, std::int64_t& kernel_ns);
  bool classify(const can_frame& cf, hal::CanFrame& out);
  void count_error_frame(const can_frame& cf);
  hal::MonoNs stamp(std::int64_t kernel_ns);
  hal::Status open_socket();
  void close_socket();
  bool retry_due();
  hal::Status on_errno(int e, bool rx);
  bool accepts(std::uint32_t id) const;
  bool check_up();
  void measure_time_base();

  hal::Clock& clock_;
  SocketCanConfig cfg_;
  std::array<char, 16> ifname_{};
  int fd_ = -1;
  int ifindex_ = 0;
  bool kernel_filter_ = false;
  bool err_filter_ = false;
  bool rxq_ovfl_ = false;
  TimestampSource ts_source_ = TimestampSource::kClock;
  bool down_ = false;
  bool ever_opened_ = false;
  hal::MonoNs next_retry_ns_ = 0;
  bool offset_stale_ = true;
  RxTimeAnchor anchor_;
  std::uint32_t last_ovfl_ = 0;
  hal::CanCounters c_{};
};

}  // namespace bins::hal_linux
