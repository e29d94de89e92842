#pragma once
// systemd service notification (sd_notify protocol) without libsystemd: one
// AF_UNIX datagram per message to $NOTIFY_SOCKET (path or '@' abstract name).
//
// Contract
// - init() reads NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID once, opens a
//   non-blocking SOCK_DGRAM socket and prepares the address. It never fails
//   the caller: outside systemd (no NOTIFY_SOCKET) the notifier is disabled and
//   every call returns kOk doing nothing. unsetenv=true removes the variables
//   so child processes do not notify on our behalf.
// - After init nothing allocates and nothing blocks (sendto MSG_DONTWAIT); a
//   full socket buffer returns kTxFull, other errors kError; all are counted.
// - watchdog_tick(now_ns) is meant to be called once per loop tick from the
//   loop thread, AFTER the tick's work: it sends WATCHDOG=1 at most every
//   half watchdog interval (interval from WATCHDOG_USEC, microseconds), so a
//   loop that stops ticking stops feeding the watchdog and systemd restarts it.
//   Times are on the HAL Clock's monotonic base, ns.
// - Not thread-safe; one instance per process (the loop owns it).
#include <sys/socket.h>
#include <sys/un.h>
#include <cstdint>

#include "bins/hal/status.hpp"

namespace bins::hal::linux_backend {

struct SdNotifyCounters {
  std::uint64_t sent = 0;
  std::uint64_t watchdog_kicks = 0;
  std::uint64_t tx_full = 0;  // EAGAIN/ENOBUFS: datagram dropped
  std::uint64_t errors = 0;   // other sendto failures
  int last_errno = 0;
};

class SdNotifier {
 public:
  SdNotifier() = default;
  ~SdNotifier();
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;

  // Returns kOk (enabled or cleanly disabled), kInvalid when NOTIFY_SOCKET or
  // WATCHDOG_USEC is malformed (notifier then stays disabled), kError when the
  // socket cannot be created.
  Status init(bool unset_env = false);

  bool enabled() const { return fd_ >= 0; }
  // 0 when systemd's watchdog is not enabled for this process.
  std::int64_t watchdog_interval_ns() const { return watchdog_ns_; }

  Status ready() { return send("READY=1"); }
  Status stopping() { return send("STOPPING=1"); }
  // Free-form STATUS=... line (text must not contain a newline; truncated to
  // the internal buffer of 200 bytes).
  Status status(const char* text);
  // WATCHDOG=1 when due (see the contract above); kEmpty when not due/disabled.
  Status watchdog_tick(std::int64_t now_ns);
  // Raw message, e.g. "READY=1\nSTATUS=running".
  Status send(const char* msg);

  const SdNotifyCounters& counters() const { return counters_; }

 private:
  int fd_ = -1;
  sockaddr_un addr_{};
  socklen_t addr_len_ = 0;
  std::int64_t watchdog_ns_ = 0;
  std::int64_t last_kick_ns_ = 0;
  bool kicked_ = false;
  SdNotifyCounters counters_{};
};

}  // namespace bins::hal::linux_backend
