// SocketCAN backend on real kernel vcan interfaces. Runs inside UML
// (toolchain/uml/uml-run.sh creates vcan0 and vcan1); labelled `vcan`.
// Without kernel CAN these tests fail (they never skip).
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "posix_clock.hpp"
#include "socketcan_iface.hpp"

using bins::hal::CanFrame;
using bins::hal::Status;
using bins::hal_linux::SocketCanConfig;
using bins::hal_linux::SocketCanIface;
using bins::hal_linux::TimestampSource;

// Allocation counter (glibc): every malloc in the process after `armed`.
extern "C" void* __libc_malloc(std::size_t);
static std::atomic<bool> g_armed{false};
static std::atomic<long> g_allocs{0};
extern "C" void* malloc(std::size_t n) {
  if (g_armed) ++g_allocs;
  return __libc_malloc(n);
}

namespace {

bins::hal_linux::PosixClock g_clock;

void sh(const char* cmd) { ASSERT_EQ(std::system(cmd), 0) << cmd; }

// Independent raw sender (not the backend under test).
class Sender {
 public:
  explicit Sender(const char* ifname) {
    fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    EXPECT_GE(fd_, 0) << "socket(PF_CAN): " << std::strerror(errno) << " (kernel CAN missing?)";
    ifreq ifr{};
    std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", ifname);
    EXPECT_EQ(ioctl(fd_, SIOCGIFINDEX, &ifr), 0) << ifname;
    sockaddr_can a{};
    a.can_family = AF_CAN;
    a.can_ifindex = ifr.ifr_ifindex;
    EXPECT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  }
  ~Sender() { close(fd_); }
  bool send(canid_t id, std::uint8_t dlc = 8, std::uint8_t b0 = 0, std::uint8_t b1 = 0) {
    can_frame f{};
    f.can_id = id;
    f.can_dlc = dlc;
    f.data[0] = b0;
    f.data[1] = b1;
    return write(fd_, &f, sizeof f) == sizeof f;
  }

 private:
  int fd_ = -1;
};

SocketCanConfig cfg(const char* ifname, std::initializer_list<std::uint32_t> ids) {
  SocketCanConfig c;
  c.interface = ifname;
  for (auto id : ids) c.rx_ids[c.num_rx_ids++] = id;
  c.retry_interval_ns = 20'000'000;
  return c;
}

// Polls until a frame or timeout (the backend itself never blocks).
Status receive_wait(SocketCanIface& s, CanFrame& f, int ms = 500) {
  Status st = Status::kEmpty;
  const auto end = g_clock.now() + ms * 1'000'000LL;
  while (g_clock.now() < end) {
    st = s.receive(f);
    if (st == Status::kOk) return st;
    g_clock.sleep_until(g_clock.now() + 2'000'000);
  }
  return st;
}

void drain(SocketCanIface& s) {
  CanFrame f;
  while (s.receive(f) == Status::kOk) {}
}

}  // namespace

TEST(SocketCan, KernelFilterAndNanosecondTimestamps) {
  SocketCanIface rx(g_clock, cfg("vcan0", {0x100, 0x300}));
  ASSERT_EQ(rx.open(), Status::kOk);
  EXPECT_TRUE(rx.kernel_filter());
  EXPECT_TRUE(rx.error_frames_enabled());
  EXPECT_TRUE(rx.overflow_counting());
  EXPECT_EQ(rx.timestamp_source(), TimestampSource::kNanoseconds);
  Sender tx("vcan0");
  const auto before = g_clock.now();
  ASSERT_TRUE(tx.send(0x555));
  ASSERT_TRUE(tx.send(0x100, 8, 0xAB));
  ASSERT_TRUE(tx.send(0x100 | CAN_EFF_FLAG));  // 29-bit 0x100: not ours
  ASSERT_TRUE(tx.send(0x300, 4));
  CanFrame f;
  ASSERT_EQ(receive_wait(rx, f), Status::kOk);
  const auto after = g_clock.now();
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[0], 0xAB);
  // Kernel stamp moved onto the monotonic base: inside [before, after] (+1 ms slack).
  EXPECT_GE(f.t_ns, before - 1'000'000);
  EXPECT_LE(f.t_ns, after + 1'000'000);
  ASSERT_EQ(receive_wait(rx, f), Status::kOk);
  EXPECT_EQ(f.id, 0x300u);
  EXPECT_EQ(f.dlc, 4);
  EXPECT_EQ(rx.receive(f), Status::kEmpty);
  EXPECT_EQ(rx.counters().rx_frames, 2u);
  EXPECT_EQ(rx.counters().rx_filtered, 0u);  // the kernel dropped them
}

// The replay premise (firmware/protocol/README.md): a frame's Clock time plus
// rx_time_base().offset_ns is, to the nanosecond, the time a logger on the same
// bus records with candump's SO_TIMESTAMP (whole microseconds), for the
// nanosecond and the microsecond kernel stamps alike.
TEST(SocketCan, StampsAreTheLoggersMicrosecondsOnTheClockBase) {
  const int lg = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(lg, 0);
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "vcan0");
  ASSERT_EQ(ioctl(lg, SIOCGIFINDEX, &ifr), 0);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = ifr.ifr_ifindex;
  const int on = 1;
  ASSERT_EQ(setsockopt(lg, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on), 0);
  ASSERT_EQ(bind(lg, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  for (TimestampSource want : {TimestampSource::kNanoseconds, TimestampSource::kMicroseconds}) {
    SocketCanConfig c = cfg("vcan0", {0x100});
    c.best_timestamp = want;
    SocketCanIface rx(g_clock, c);
    ASSERT_EQ(rx.open(), Status::kOk);
    ASSERT_EQ(rx.timestamp_source(), want);
    Sender tx("vcan0");
    for (int i = 0; i < 20; ++i) {
      ASSERT_TRUE(tx.send(0x100, 8, static_cast<std::uint8_t>(i)));
      CanFrame f;
      ASSERT_EQ(receive_wait(rx, f), Status::kOk);
      can_frame cf{};
      alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(timeval))];
      iovec iov{&cf, sizeof cf};
      msghdr msg{};
      msg.msg_iov = &iov;
      msg.msg_iovlen = 1;
      msg.msg_control = ctrl;
      msg.msg_controllen = sizeof ctrl;
      ASSERT_EQ(recvmsg(lg, &msg, 0), static_cast<ssize_t>(sizeof cf));
      const cmsghdr* cm = CMSG_FIRSTHDR(&msg);
      ASSERT_NE(cm, nullptr);
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(cm), sizeof tv);
      const std::int64_t logged = std::int64_t(tv.tv_sec) * 1'000'000'000 + std::int64_t(tv.tv_usec) * 1000;
      const bins::hal::RxTimeBase tb = rx.rx_time_base();
      EXPECT_TRUE(tb.exact);
      EXPECT_EQ(tb.generation, 0u);
      EXPECT_EQ(tb.offset_ns % 1000, 0);
      EXPECT_EQ(f.t_ns + tb.offset_ns, logged) << "frame " << i;
    }
    EXPECT_EQ(rx.counters().time_steps, 0u);
  }
  close(lg);
}

TEST(SocketCan, UserSpaceFilterFallback) {
  SocketCanConfig c = cfg("vcan0", {0x100});
  c.force_user_filter = true;
  SocketCanIface rx(g_clock, c);
  ASSERT_EQ(rx.open(), Status::kOk);
  EXPECT_FALSE(rx.kernel_filter());
  Sender tx("vcan0");
  tx.send(0x555);
  tx.send(0x100 | CAN_EFF_FLAG);
  tx.send(0x100);
  CanFrame f;
  ASSERT_EQ(receive_wait(rx, f), Status::kOk);
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_EQ(rx.counters().rx_filtered, 2u);
}

TEST(SocketCan, MicrosecondAndClockTimestampFallbacks) {
  for (TimestampSource want : {TimestampSource::kMicroseconds, TimestampSource::kClock}) {
    SocketCanConfig c = cfg("vcan0", {0x100});
    c.best_timestamp = want;
    SocketCanIface rx(g_clock, c);
    ASSERT_EQ(rx.open(), Status::kOk);
    EXPECT_EQ(rx.timestamp_source(), want);
    Sender tx("vcan0");
    const auto before = g_clock.now();
    tx.send(0x100);
    CanFrame f;
    ASSERT_EQ(receive_wait(rx, f), Status::kOk);
    EXPECT_GE(f.t_ns, before - 1'000'000);
    EXPECT_LE(f.t_ns, g_clock.now() + 1'000'000);
  }
}

TEST(SocketCan, ErrorFramesAreClassified) {
  SocketCanIface rx(g_clock, cfg("vcan0", {0x100}));
  ASSERT_EQ(rx.open(), Status::kOk);
  Sender tx("vcan0");
  ASSERT_TRUE(tx.send(CAN_ERR_FLAG | CAN_ERR_BUSOFF, CAN_ERR_DLC));
  ASSERT_TRUE(tx.send(CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_DLC, 0, CAN_ERR_CRTL_RX_PASSIVE));
  ASSERT_TRUE(tx.send(CAN_ERR_FLAG | CAN_ERR_CRTL, CAN_ERR_DLC, 0, CAN_ERR_CRTL_RX_OVERFLOW));
  ASSERT_TRUE(tx.send(CAN_ERR_FLAG | CAN_ERR_PROT, CAN_ERR_DLC));
  for (int i = 0; i < 4; ++i) {
    CanFrame f;
    ASSERT_EQ(receive_wait(rx, f), Status::kOk) << i;
    EXPECT_TRUE(f.error);
  }
  EXPECT_EQ(rx.counters().error_frames, 4u);
  EXPECT_EQ(rx.counters().bus_off, 1u);
  EXPECT_EQ(rx.counters().error_passive, 1u);
  EXPECT_EQ(rx.counters().controller_problems, 2u);
}

TEST(SocketCan, ReceiveQueueOverflowIsCountedExactly) {
  SocketCanConfig c = cfg("vcan0", {0x100});
  c.rcvbuf_bytes = 4096;  // a handful of frames
  SocketCanIface rx(g_clock, c);
  ASSERT_EQ(rx.open(), Status::kOk);
  Sender tx("vcan0");
  const int n = 2000;
  int sent = 0;
  for (int i = 0; i < n; ++i) sent += tx.send(0x100) ? 1 : 0;
  ASSERT_EQ(sent, n);
  drain(rx);
  tx.send(0x100);  // the drop count rides on the next received frame
  CanFrame f;
  ASSERT_EQ(receive_wait(rx, f), Status::kOk);
  drain(rx);
  EXPECT_GT(rx.counters().rx_dropped, 0u);
  EXPECT_EQ(rx.counters().rx_frames + rx.counters().rx_dropped, std::uint64_t(n + 1));
}

TEST(SocketCan, TxFullIsCountedAndNeverBlocks) {
  // tbf on vcan1 at 100 kbit/s with a one-frame queue: the kernel refuses
  // frames with ENOBUFS, as a real controller's full queue does.
  sh("tc qdisc replace dev vcan1 root tbf rate 100kbit burst 200 limit 200");
  SocketCanIface tx(g_clock, cfg("vcan1", {0x1}));
  ASSERT_EQ(tx.open(), Status::kOk);
  CanFrame f;
  f.id = 0x123;
  f.dlc = 8;
  int ok = 0, full = 0;
  const auto t0 = g_clock.now();
  for (int i = 0; i < 500; ++i) {
    const Status st = tx.send(f);
    ok += st == Status::kOk;
    full += st == Status::kTxFull;
  }
  const auto elapsed_ms = (g_clock.now() - t0) / 1'000'000;
  sh("tc qdisc del dev vcan1 root");
  EXPECT_GT(full, 0);
  EXPECT_GT(ok, 0);
  EXPECT_EQ(ok + full, 500);
  EXPECT_EQ(tx.counters().tx_full, std::uint64_t(full));
  EXPECT_EQ(tx.counters().tx_frames, std::uint64_t(ok));
  EXPECT_LT(elapsed_ms, 2000) << "send() must not wait for the queue";
}

TEST(SocketCan, InterfaceDownThenUpResumesOnTheSameSocket) {
  SocketCanIface rx(g_clock, cfg("vcan0", {0x100}));
  ASSERT_EQ(rx.open(), Status::kOk);
  sh("ip link set vcan0 down");
  CanFrame f;
  EXPECT_EQ(rx.receive(f), Status::kDown);
  EXPECT_EQ(rx.counters().down_events, 1u);
  f.id = 0x100;
  f.dlc = 0;
  EXPECT_EQ(rx.send(f), Status::kDown);
  g_clock.sleep_until(g_clock.now() + 50'000'000);
  EXPECT_EQ(rx.receive(f), Status::kDown);   // still down after a re-check
  EXPECT_EQ(rx.counters().down_events, 1u);  // one transition
  sh("ip link set vcan0 up");
  g_clock.sleep_until(g_clock.now() + 50'000'000);
  Sender tx("vcan0");
  tx.send(0x100, 8, 0x42);
  ASSERT_EQ(receive_wait(rx, f), Status::kOk);
  EXPECT_EQ(f.data[0], 0x42);
  EXPECT_EQ(rx.counters().reopens, 0u);
}

TEST(SocketCan, InterfaceDeletedAndReAddedIsReopened) {
  SocketCanIface rx(g_clock, cfg("vcan0", {0x100}));
  ASSERT_EQ(rx.open(), Status::kOk);
  sh("ip link del vcan0");
  CanFrame f;
  const Status st = rx.receive(f);
  EXPECT_TRUE(st == Status::kNoDevice || st == Status::kDown) << bins::hal::to_string(st);
  // Keeps reporting the loss (and retrying) while the interface is missing.
  for (int i = 0; i < 5; ++i) {
    g_clock.sleep_until(g_clock.now() + 25'000'000);
    EXPECT_EQ(rx.receive(f), Status::kNoDevice) << i;
  }
  f.id = 0x100;
  EXPECT_EQ(rx.send(f), Status::kNoDevice);
  sh("ip link add dev vcan0 type vcan && ip link set vcan0 up");
  g_clock.sleep_until(g_clock.now() + 50'000'000);
  Status s2 = rx.receive(f);  // reopens + rebinds here
  EXPECT_TRUE(s2 == Status::kEmpty || s2 == Status::kOk) << bins::hal::to_string(s2);
  EXPECT_EQ(rx.counters().reopens, 1u);
  EXPECT_TRUE(rx.is_open());
  EXPECT_TRUE(rx.kernel_filter());
  Sender tx("vcan0");
  tx.send(0x100, 8, 0x77);
  tx.send(0x555);
  ASSERT_EQ(receive_wait(rx, f), Status::kOk);
  EXPECT_EQ(f.data[0], 0x77);
  EXPECT_EQ(rx.receive(f), Status::kEmpty);  // filter re-applied on the new socket
}

TEST(SocketCan, OpenOnAMissingInterfaceRetriesUntilItAppears) {
  SocketCanIface rx(g_clock, cfg("vcan9", {0x100}));
  EXPECT_EQ(rx.open(), Status::kNoDevice);
  CanFrame f;
  EXPECT_EQ(rx.receive(f), Status::kNoDevice);
  sh("ip link add dev vcan9 type vcan && ip link set vcan9 up");
  g_clock.sleep_until(g_clock.now() + 50'000'000);
  EXPECT_EQ(rx.receive(f), Status::kEmpty);
  EXPECT_TRUE(rx.is_open());
  sh("ip link del vcan9");
}

// Reopen attempts on a missing interface must not block the caller's loop:
// an interface ioctl (SIOCGIFINDEX) on a missing name makes the kernel try to
// load a module for it when the caller has CAP_NET_ADMIN (root here), i.e.
// wait for modprobe (0.1-0.7 s per attempt measured in UML before the backend
// asked sysfs first). The median attempt, robust to one platform stall.
TEST(SocketCan, ReopenAttemptsOnAMissingInterfaceNeverBlock) {
  SocketCanIface rx(g_clock, cfg("vcan8", {0x100}));
  std::int64_t ns[7];
  CanFrame f;
  for (std::int64_t& d : ns) {
    g_clock.sleep_until(g_clock.now() + 25'000'000);  // past the retry interval: a real attempt
    const auto t0 = g_clock.now();
    EXPECT_EQ(rx.receive(f), Status::kNoDevice);
    d = g_clock.now() - t0;
  }
  std::sort(ns, ns + 7);
  EXPECT_LT(ns[3], 30'000'000) << "median reopen attempt " << ns[3] / 1e6 << " ms (max " << ns[6] / 1e6 << " ms)";
}

TEST(SocketCan, FloodOfUnknownIdsNeverReachesUserSpaceWithKernelFilter) {
  SocketCanIface rx(g_clock, cfg("vcan0", {0x100}));
  ASSERT_EQ(rx.open(), Status::kOk);
  Sender tx("vcan0");
  for (int i = 0; i < 3000; ++i) tx.send(0x555);
  tx.send(0x100, 8, 9);
  CanFrame f;
  ASSERT_EQ(receive_wait(rx, f), Status::kOk);
  EXPECT_EQ(f.data[0], 9);
  EXPECT_EQ(rx.counters().rx_frames, 1u);
  EXPECT_EQ(rx.counters().rx_dropped, 0u);
}

TEST(SocketCan, NoHeapAfterInit) {
  SocketCanIface rx(g_clock, cfg("vcan0", {0x100}));
  ASSERT_EQ(rx.open(), Status::kOk);
  SocketCanIface tx(g_clock, cfg("vcan0", {0x1}));
  ASSERT_EQ(tx.open(), Status::kOk);
  CanFrame f;
  f.id = 0x100;
  f.dlc = 8;
  // The counter works: one deliberate allocation is seen.
  g_allocs = 0;
  g_armed = true;
  void* volatile probe = std::malloc(16);
  g_armed = false;
  std::free(probe);
  ASSERT_EQ(g_allocs.load(), 1);
  g_allocs = 0;
  g_armed = true;
  for (int i = 0; i < 200; ++i) {
    tx.send(f);
    CanFrame r;
    while (rx.receive(r) == Status::kOk) {}
  }
  g_clock.sleep_until(g_clock.now() + 1'000'000);
  g_armed = false;
  EXPECT_EQ(g_allocs.load(), 0);
  EXPECT_GT(rx.counters().rx_frames, 0u);
}
