#include "socketcan_iface.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "posix_clock.hpp"

namespace bins::hal_linux {

namespace {
// True when sysfs says the interface does not exist. Asked before any
// interface ioctl: SIOCGIFINDEX/SIOCGIFFLAGS on a missing interface make the
// kernel try to load a module for that name (dev_load -> request_module, for
// a caller with CAP_NET_ADMIN), i.e. wait for a modprobe run: 0.1-0.7 s per
// reopen attempt measured in UML (vcan.fault_campaign, row "delete"), a
// stalled loop. access() on sysfs never loads anything. Without sysfs the
// ioctls decide, as before.
bool iface_absent(const char* name) {
  if (std::strchr(name, '/') != nullptr || ::access("/sys/class/net", F_OK) != 0) return false;
  char path[64];
  std::snprintf(path, sizeof path, "/sys/class/net/%.*s", IFNAMSIZ - 1, name);
  return ::access(path, F_OK) != 0 && errno == ENOENT;
}
}  // namespace

SocketCanIface::SocketCanIface(hal::Clock& clock, const SocketCanConfig& cfg) : clock_(clock), cfg_(cfg) {
  if (cfg.interface != nullptr) std::strncpy(ifname_.data(), cfg.interface, ifname_.size() - 1);
  cfg_.interface = ifname_.data();
  if (cfg_.num_rx_ids > SocketCanConfig::kMaxIds) cfg_.num_rx_ids = SocketCanConfig::kMaxIds;
}

SocketCanIface::~SocketCanIface() { close_socket(); }

void SocketCanIface::close_socket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool SocketCanIface::accepts(std::uint32_t id) const {
  if (!cfg_.receive_enabled) return false;
  if (cfg_.num_rx_ids == 0) return true;
  for (std::size_t i = 0; i < cfg_.num_rx_ids; ++i) {
    if (cfg_.rx_ids[i] == id) return true;
  }
  return false;
}

void SocketCanIface::measure_time_base() {
  const hal::MonoNs m0 = clock_.now();
  const hal::UtcNs u = clock_.utc_now();
  const hal::MonoNs m1 = clock_.now();
  if (anchor_.update(m0, u, m1) && anchor_.generation() > 0) ++c_.time_steps;
}

hal::Status SocketCanIface::open() {
  // The anchor: the tightest of a few measurements (the first one taken sets it).
  hal::MonoNs best_m0 = 0, best_m1 = 0;
  hal::UtcNs best_u = 0;
  for (int i = 0; i < 3; ++i) {
    const hal::MonoNs m0 = clock_.now();
    const hal::UtcNs u = clock_.utc_now();
    const hal::MonoNs m1 = clock_.now();
    if (i == 0 || m1 - m0 < best_m1 - best_m0) best_m0 = m0, best_u = u, best_m1 = m1;
  }
  if (!anchor_.anchored()) (void)anchor_.update(best_m0, best_u, best_m1);
  const hal::Status st = open_socket();
  next_retry_ns_ = clock_.now() + cfg_.retry_interval_ns;
  return st;
}

hal::Status SocketCanIface::open_socket() {
  close_socket();
  if (iface_absent(ifname_.data())) {
    c_.last_errno = ENODEV;
    return hal::Status::kNoDevice;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    c_.last_errno = errno;
    ++c_.io_errors;
    return hal::Status::kError;
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, ifname_.data(), ifname_.size() < IFNAMSIZ ? ifname_.size() : IFNAMSIZ);
  ifr.ifr_name[IFNAMSIZ - 1] = '\0';
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    c_.last_errno = errno;
    ::close(fd);
    return hal::Status::kNoDevice;
  }
  // Options before bind, so no unfiltered frame is queued in between.
  kernel_filter_ = false;
  if (!cfg_.force_user_filter) {
    can_filter f[SocketCanConfig::kMaxIds];
    for (std::size_t i = 0; i < cfg_.num_rx_ids; ++i) {
      f[i].can_id = cfg_.rx_ids[i] & CAN_SFF_MASK;
      f[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;  // exact 11-bit data frames
    }
    if (!cfg_.receive_enabled) {
      kernel_filter_ = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) == 0;
    } else if (cfg_.num_rx_ids == 0) {
      kernel_filter_ = true;  // default kernel filter already accepts everything
    } else {
      kernel_filter_ = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f,
                                    static_cast<socklen_t>(sizeof(can_filter) * cfg_.num_rx_ids)) == 0;
    }
  }
  err_filter_ = false;
  if (cfg_.error_frames && cfg_.receive_enabled) {
    const can_err_mask_t m = CAN_ERR_MASK;
    err_filter_ = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &m, sizeof m) == 0;
  }
  const int on = 1;
  ts_source_ = TimestampSource::kClock;
  if (cfg_.best_timestamp == TimestampSource::kNanoseconds &&
      ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0) {
    ts_source_ = TimestampSource::kNanoseconds;
  } else if (cfg_.best_timestamp != TimestampSource::kClock &&
             ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) == 0) {
    ts_source_ = TimestampSource::kMicroseconds;
  }
  rxq_ovfl_ = ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) == 0;
  if (cfg_.rcvbuf_bytes > 0) ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &cfg_.rcvbuf_bytes, sizeof(int));
  if (cfg_.sndbuf_bytes > 0) ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &cfg_.sndbuf_bytes, sizeof(int));
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    c_.last_errno = errno;
    ::close(fd);
    return errno == ENODEV ? hal::Status::kNoDevice : hal::Status::kError;
  }
  fd_ = fd;
  ifindex_ = ifr.ifr_ifindex;
  last_ovfl_ = 0;
  offset_stale_ = true;
  if (ever_opened_) ++c_.reopens;
  ever_opened_ = true;
  down_ = !check_up();
  return hal::Status::kOk;
}

bool SocketCanIface::retry_due() {
  const hal::MonoNs now = clock_.now();
  if (now < next_retry_ns_) return false;
  next_retry_ns_ = now + cfg_.retry_interval_ns;
  return true;
}

// True when the interface is administratively up. A missing interface closes
// the socket (the reopen path takes over).
bool SocketCanIface::check_up() {
  if (iface_absent(ifname_.data())) {
    c_.last_errno = ENODEV;
    close_socket();
    return false;
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, ifname_.data(), IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFFLAGS, &ifr) < 0) {
    c_.last_errno = errno;
    if (errno == ENODEV || errno == ENXIO) close_socket();
    return false;
  }
  return (ifr.ifr_flags & IFF_UP) != 0;
}

hal::Status SocketCanIface::on_errno(int e, bool rx) {
  c_.last_errno = e;
  switch (e) {
    case EAGAIN:
#if EWOULDBLOCK != EAGAIN
    case EWOULDBLOCK:
#endif
    case ENOBUFS:
      if (rx) return hal::Status::kEmpty;
      ++c_.tx_full;
      return hal::Status::kTxFull;
    case ENETDOWN:
      if (!down_) ++c_.down_events;
      down_ = true;
      next_retry_ns_ = clock_.now() + cfg_.retry_interval_ns;
      return hal::Status::kDown;
    case ENODEV:
    case ENXIO:
      close_socket();
      next_retry_ns_ = clock_.now() + cfg_.retry_interval_ns;
      return hal::Status::kNoDevice;
    default: ++c_.io_errors; return hal::Status::kError;
  }
}

// Reconnects a lost socket and re-checks a down link, at the retry interval.
hal::Status SocketCanIface::ready_to_receive() {
  if (fd_ < 0) {
    if (!retry_due() || open_socket() != hal::Status::kOk) return hal::Status::kNoDevice;
  }
  if (down_) {
    if (!retry_due()) return hal::Status::kDown;
    if (!check_up()) return fd_ < 0 ? hal::Status::kNoDevice : hal::Status::kDown;
    down_ = false;
  }
  return hal::Status::kOk;
}

// One recvmsg: kOk with a classic frame and its kernel stamp (-1: none),
// kEmpty, kSkip for a frame that is not classic CAN, or the errno's status.
SocketCanIface::ReadResult SocketCanIface::read_one(can_frame& cf, std::int64_t& kernel_ns) {
  alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64];
  iovec iov{&cf, sizeof cf};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = ctrl;
  msg.msg_controllen = sizeof ctrl;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EINTR) return {ReadKind::kSkip, hal::Status::kOk};
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {ReadKind::kDone, hal::Status::kEmpty};
    return {ReadKind::kDone, on_errno(errno, true)};
  }
  if (static_cast<std::size_t>(n) != sizeof cf) {  // CAN FD or truncated: not ours
    ++c_.io_errors;
    return {ReadKind::kSkip, hal::Status::kOk};
  }
  kernel_ns = -1;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec t{};
      std::memcpy(&t, CMSG_DATA(c), sizeof t);
      kernel_ns = to_ns(t);
    } else if (c->cmsg_type == SCM_TIMESTAMP) {
      timeval t{};
      std::memcpy(&t, CMSG_DATA(c), sizeof t);
      kernel_ns = static_cast<std::int64_t>(t.tv_sec) * kNsPerSecond + static_cast<std::int64_t>(t.tv_usec) * 1000;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      c_.rx_dropped += static_cast<std::uint32_t>(drops - last_ovfl_);  // wraps correctly
      last_ovfl_ = drops;
    }
  }
  return {ReadKind::kFrame, hal::Status::kOk};
}

// False for a frame the caller must skip (not ours, remote); else fills out.
bool SocketCanIface::classify(const can_frame& cf, hal::CanFrame& out) {
  const bool is_err = (cf.can_id & CAN_ERR_FLAG) != 0;
  const bool is_eff = !is_err && (cf.can_id & CAN_EFF_FLAG) != 0;
  const std::uint32_t id = is_err   ? (cf.can_id & CAN_ERR_MASK)
                           : is_eff ? (cf.can_id & CAN_EFF_MASK)
                                    : (cf.can_id & CAN_SFF_MASK);
  if (!is_err && (cf.can_id & CAN_RTR_FLAG) == 0 && !kernel_filter_ && (is_eff || !accepts(id))) {
    ++c_.rx_filtered;
    return false;
  }
  if (!is_err && (cf.can_id & CAN_RTR_FLAG) != 0) {  // remote frames carry no data for us
    ++c_.rx_filtered;
    return false;
  }
  out = hal::CanFrame{};
  out.id = id;
  out.extended = is_eff;
  out.error = is_err;
  out.dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
  std::memcpy(out.data.data(), cf.data, out.dlc);
  if (is_err) count_error_frame(cf);
  return true;
}

void SocketCanIface::count_error_frame(const can_frame& cf) {
  ++c_.error_frames;
  if ((cf.can_id & CAN_ERR_BUSOFF) != 0) ++c_.bus_off;
  if ((cf.can_id & CAN_ERR_CRTL) != 0 && (cf.data[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
    ++c_.error_passive;
  } else if ((cf.can_id & (CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_TRX | CAN_ERR_LOSTARB | CAN_ERR_ACK |
                           CAN_ERR_BUSERROR | CAN_ERR_TX_TIMEOUT | CAN_ERR_RESTARTED)) != 0) {
    ++c_.controller_problems;
  }
}

// Kernel stamps (CLOCK_REALTIME) onto the monotonic base, re-anchored after the
// queue ran empty; the clock at read time when the kernel gave none.
hal::MonoNs SocketCanIface::stamp(std::int64_t kernel_ns) {
  if (kernel_ns < 0) return clock_.now();
  if (offset_stale_) {
    measure_time_base();
    offset_stale_ = false;
  }
  return kernel_ns / 1000 * 1000 - anchor_.offset_ns();
}

hal::Status SocketCanIface::receive(hal::CanFrame& out) {
  const hal::Status st = ready_to_receive();
  if (st != hal::Status::kOk) return st;
  for (int skipped = 0; skipped <= kMaxSkip; ++skipped) {
    can_frame cf{};
    std::int64_t kernel_ns = -1;
    const ReadResult r = read_one(cf, kernel_ns);
    if (r.kind == ReadKind::kDone) {
      if (r.status == hal::Status::kEmpty) offset_stale_ = true;
      return r.status;
    }
    if (r.kind == ReadKind::kSkip || !classify(cf, out)) continue;
    out.t_ns = stamp(kernel_ns);
    ++c_.rx_frames;
    return hal::Status::kOk;
  }
  return hal::Status::kEmpty;  // skip bound reached; the rest waits for the next call
}

hal::Status SocketCanIface::wait_readable(hal::MonoNs until_ns) {
  const std::int64_t left = until_ns - clock_.now();
  if (left <= 0) return hal::Status::kEmpty;
  if (fd_ < 0 || down_) {
    clock_.sleep_until(until_ns);
    return fd_ < 0 ? hal::Status::kNoDevice : hal::Status::kDown;
  }
  pollfd p{fd_, POLLIN, 0};
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(left / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(left % kNsPerSecond);
  const bool readable = ::ppoll(&p, 1, &ts, nullptr) > 0 && (p.revents & POLLIN) != 0;
  return readable ? hal::Status::kOk : hal::Status::kEmpty;
}

hal::Status SocketCanIface::send(const hal::CanFrame& frame) {
  if (frame.dlc > 8 || frame.error) return hal::Status::kInvalid;
  if (fd_ < 0) {
    if (!retry_due() || open_socket() != hal::Status::kOk) return hal::Status::kNoDevice;
  }
  can_frame cf{};
  cf.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  cf.can_dlc = frame.dlc;
  std::memcpy(cf.data, frame.data.data(), frame.dlc);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const ssize_t n = ::send(fd_, &cf, sizeof cf, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(sizeof cf)) {
      ++c_.tx_frames;
      return hal::Status::kOk;
    }
    if (n >= 0) {
      ++c_.io_errors;
      return hal::Status::kError;
    }
    if (errno != EINTR) return on_errno(errno, false);
  }
  return hal::Status::kError;
}

}  // namespace bins::hal_linux
