#pragma once
// [can] section of the TOML: the flight bus and the frame identifiers
// (defaults = firmware/protocol/bins.dbc). Loaded once at init. bins-fw runs
// on SocketCAN `interface`; bins-sitl on the in-memory bus (interface unused).
//
//   [can]
//   interface = "vcan0"        # SocketCAN interface name (1..15 chars)
//   gyro_id = 0x100            # GyroSample      (11-bit ids, 0..0x7FF, all distinct)
//   rate_id = 0x210            # BinsRate
//   sigma_id = 0x211           # BinsSigma
//   status_id = 0x212          # BinsStatus
//   counters_id = 0x213        # BinsCounters
//   tick_id = 0x214            # BinsTick  (replay record, once per tick)
//   start_id = 0x215           # BinsStart (time origin, at start and on a clock step)
//   command_id = 0x300         # BinsCommand
//   max_frames_per_poll = 256  # bound on frames read per input poll (1..4096)
//   reopen_interval_s = 0.2    # retry period while the interface is down/gone
#include <array>
#include <cstdint>

namespace bins::config {
class TableReader;
}

namespace bins::protocol {

inline constexpr std::size_t kIfNameMax = 15;  // IFNAMSIZ - 1

struct CanParams {
  std::array<char, kIfNameMax + 1> interface { 'v', 'c', 'a', 'n', '0', '\0' };
  std::uint32_t gyro_id = 0x100;
  std::uint32_t rate_id = 0x210;
  std::uint32_t sigma_id = 0x211;
  std::uint32_t status_id = 0x212;
  std::uint32_t counters_id = 0x213;
  std::uint32_t tick_id = 0x214;
  std::uint32_t start_id = 0x215;
  std::uint32_t command_id = 0x300;
  std::uint32_t max_frames_per_poll = 256;
  double reopen_interval_s = 0.2;
  bool operator==(const CanParams&) const = default;
};

// [runtime] section: how bins-fw runs on Linux.
//   [runtime]
//   rt_priority = 0            # 1..99: SCHED_FIFO priority; 0: normal scheduling
//   lock_memory = false        # mlockall(MCL_CURRENT | MCL_FUTURE)
//   stats_interval_s = 0.0     # >0: a counters line on stderr every interval
// Failing to get SCHED_FIFO or mlockall is a warning, not an error. (The
// phase lock and capture window are the executive's: [executive].)
inline constexpr std::size_t kRestartPathMax = 200;

struct RuntimeParams {
  static constexpr std::array<char, kRestartPathMax + 1> make_path(const char* s) {
    std::array<char, kRestartPathMax + 1> a{};
    for (std::size_t i = 0; i < kRestartPathMax && s[i] != '\0'; ++i) a[i] = s[i];
    return a;
  }
  std::uint32_t rt_priority = 0;
  bool lock_memory = false;
  double stats_interval_s = 0.0;
  // The restart record's file (hal/linux/file_restart_store.hpp): absolute,
  // up to kRestartPathMax characters; empty: no record (no resume in flight).
  std::array<char, kRestartPathMax + 1> restart_record_path = make_path("/run/bins-fw/restart.rec");
  bool operator==(const RuntimeParams&) const = default;
};

// Sets the interface name; false (unchanged) if empty or longer than kIfNameMax.
bool set_interface(CanParams& p, const char* name);

}  // namespace bins::protocol

namespace bins::config {
// Reads the optional [can] table of `root` into `p` (range-checked; the first
// error is recorded in the reader's ErrorSink). Link bins_protocol_config.
void load_can_section(TableReader& root, protocol::CanParams& p);
// Reads the optional [runtime] table (same conventions).
void load_runtime_section(TableReader& root, protocol::RuntimeParams& p);
}  // namespace bins::config
