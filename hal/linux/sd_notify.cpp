#include "sd_notify.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace bins::hal::linux_backend {

SdNotifier::~SdNotifier() {
  if (fd_ >= 0) ::close(fd_);
}

Status SdNotifier::init(bool unset_env) {
  const char* path = std::getenv("NOTIFY_SOCKET");
  const char* wd_usec = std::getenv("WATCHDOG_USEC");
  const char* wd_pid = std::getenv("WATCHDOG_PID");
  Status st = Status::kOk;
  std::int64_t wd_ns = 0;
  if (wd_usec != nullptr) {
    char* end = nullptr;
    errno = 0;
    const unsigned long long us = std::strtoull(wd_usec, &end, 10);
    // WATCHDOG_PID, when set, names the process meant to feed the watchdog.
    const bool for_us = wd_pid == nullptr || std::strtol(wd_pid, nullptr, 10) == static_cast<long>(::getpid());
    if (errno != 0 || end == wd_usec || *end != '\0' || us == 0 || us > 3600ULL * 1000000ULL) {
      st = Status::kInvalid;
    } else if (for_us) {
      wd_ns = static_cast<std::int64_t>(us) * 1000;
    }
  }
  const std::size_t n = path != nullptr ? std::strlen(path) : 0;
  if (path != nullptr && (n < 2 || n >= sizeof(addr_.sun_path) || (path[0] != '/' && path[0] != '@'))) {
    st = Status::kInvalid;
  }
  if (path != nullptr && st == Status::kOk) {
    addr_.sun_family = AF_UNIX;
    std::memcpy(addr_.sun_path, path, n);
    if (path[0] == '@') addr_.sun_path[0] = '\0';  // abstract namespace
    addr_len_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + n + (path[0] == '@' ? 0 : 1));
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd_ < 0) {
      counters_.last_errno = errno;
      st = Status::kError;
    } else {
      watchdog_ns_ = wd_ns;
    }
  }
  if (unset_env) {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
  }
  return st;
}

Status SdNotifier::send(const char* msg) {
  if (fd_ < 0) return Status::kOk;
  const ssize_t r = ::sendto(fd_, msg, std::strlen(msg), MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&addr_), addr_len_);
  if (r >= 0) {
    ++counters_.sent;
    return Status::kOk;
  }
  counters_.last_errno = errno;
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
    ++counters_.tx_full;
    return Status::kTxFull;
  }
  ++counters_.errors;
  return Status::kError;
}

Status SdNotifier::status(const char* text) {
  char buf[208];
  std::snprintf(buf, sizeof buf, "STATUS=%.200s", text);
  return send(buf);
}

Status SdNotifier::watchdog_tick(std::int64_t now_ns) {
  if (fd_ < 0 || watchdog_ns_ <= 0) return Status::kEmpty;
  if (kicked_ && now_ns - last_kick_ns_ < watchdog_ns_ / 2) return Status::kEmpty;
  const Status st = send("WATCHDOG=1");
  if (st == Status::kOk) {
    ++counters_.watchdog_kicks;
    last_kick_ns_ = now_ns;
    kicked_ = true;
  }
  return st;
}

}  // namespace bins::hal::linux_backend
