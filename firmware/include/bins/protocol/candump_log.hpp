#pragma once
// Reader of can-utils `candump -l` log files, e.g.
//   (1700000000.123456) vcan0 100#0A0B0C0D0E0F1011
// so tools (bins-replay, tests) feed recorded frames through the same codec
// and the same CanGyroInput as the live firmware. Tool-side code: loading
// allocates (a vector of records); parse_candump_line itself does not.
//
// Supported: classic CAN, 3-digit (11-bit) and 8-digit (29-bit) ids, error
// frames (8 digits with CAN_ERR_FLAG 0x20000000: CanFrame::error, class bits in
// id). Remote frames (#R) and CAN FD (##) lines are reported as kUnsupported.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bins/hal/can_iface.hpp"
#include "bins/hal/clock.hpp"
#include "bins/hal/gyro_input.hpp"
#include "bins/protocol/can_params.hpp"

namespace bins::protocol {

struct CandumpRecord {
  std::int64_t t_ns = 0;         // log timestamp, ns since the Unix epoch
  std::array<char, 16> iface{};  // interface name, NUL-terminated
  hal::CanFrame frame{};         // frame.t_ns = t_ns
};

enum class CandumpLine : std::uint8_t { kFrame = 0, kBlank = 1, kUnsupported = 2, kBad = 3 };

CandumpLine parse_candump_line(std::string_view line, CandumpRecord& out);

struct CandumpLoad {
  bool ok = false;
  std::string error;            // "file:line: ..." when !ok
  std::size_t unsupported = 0;  // RTR / FD lines skipped
};
// Reads every line; a malformed line or non-monotonic timestamp fails the load.
CandumpLoad load_candump_file(const std::string& path, std::vector<CandumpRecord>& out);
// Same, from a buffer already in memory; `source` names it in messages.
CandumpLoad parse_candump_text(const char* data, std::size_t size, const std::string& source,
                               std::vector<CandumpRecord>& out);

// Gyro samples of a candump log for bins-replay, decoded by the same
// CanGyroInput as the live firmware (ids from `params`, same CRC/DLC checks
// and sequence widening). Sample times are the log's (Unix ns).
struct CandumpGyro {
  bool ok = false;
  std::string error;
  std::vector<hal::GyroSample> samples;
  std::int64_t liftoff_ns = -1;       // first valid lift-off command in the log, or -1
  hal::GyroInputCounters counters{};  // rejected frames (bad CRC/DLC, other ids, ...)
};
CandumpGyro gyro_from_candump(const char* data, std::size_t size, const std::string& source, const CanParams& params);

// Plays records as a hal::CanIface: each frame is returned once clock.now()
// reaches its timestamp + offset_ns (frame.t_ns is shifted by the same offset).
// send() accepts and counts everything. Records must outlive the object.
class CandumpCanIface final : public hal::CanIface {
 public:
  CandumpCanIface(hal::Clock& clock, const CandumpRecord* records, std::size_t n, std::int64_t offset_ns = 0)
      : clock_(clock), r_(records), n_(n), offset_ns_(offset_ns) {}
  hal::Status receive(hal::CanFrame& out) override;
  hal::Status send(const hal::CanFrame& frame) override;
  // Sleeps to the next record's time or the deadline, whichever is first.
  hal::Status wait_readable(hal::MonoNs until_ns) override;
  const hal::CanCounters& counters() const override { return c_; }
  // The log is the logger: frame.t_ns + (-offset_ns) is the logged time.
  hal::RxTimeBase rx_time_base() const override { return hal::RxTimeBase{-offset_ns_, 0, true}; }
  bool done() const { return i_ >= n_; }

 private:
  hal::Clock& clock_;
  const CandumpRecord* r_;
  std::size_t n_;
  std::int64_t offset_ns_;
  std::size_t i_ = 0;
  hal::CanCounters c_{};
};

}  // namespace bins::protocol
