#pragma once
// Persistence of the restart record (firmware/include/bins/executive/restart_record.hpp)
// across a process restart, not a reboot: the firmware writes the record once
// when lift-off is latched and reads it once at start-up. The store keeps
// bytes only; what they mean and whether they can be trusted (magic, CRC,
// boot id, ranges) is the firmware's decode. The store also gives the boot
// id the record is bound to, so a record from an earlier boot is never used.
//
// Backends: a file under /run on Linux (hal/linux/file_restart_store.hpp:
// temp file + rename, so a crash mid-write leaves the old or the new record,
// never a torn one), in memory for the simulated HAL and the tests
// (sim_hal/include/bins/sim/sim_restart_store.hpp).
//
// Contract: no call blocks beyond one small local file operation (tmpfs),
// none throws, none allocates after construction; each returns a Status and
// is counted.
#include <array>
#include <cstddef>
#include <cstdint>

#include "bins/hal/status.hpp"

namespace bins::hal {

// Bytes a store holds at most (the record is smaller; the store never pads).
inline constexpr std::size_t kRestartStoreMaxBytes = 256;
// The kernel's boot id (/proc/sys/kernel/random/boot_id: a UUID), as 16 bytes.
using BootId = std::array<std::uint8_t, 16>;

struct RestartStoreCounters {
  std::uint64_t reads = 0;         // read() calls that returned a record
  std::uint64_t read_empty = 0;    // read() found no record
  std::uint64_t read_errors = 0;   // read() failed (I/O, record larger than the store)
  std::uint64_t writes = 0;        // records written (visible to the next read)
  std::uint64_t write_errors = 0;  // writes that failed (the previous record, if any, is kept)
  int last_errno = 0;
};

class RestartStore {
 public:
  virtual ~RestartStore() = default;
  // Copies the stored record into buf (capacity cap): kOk with n bytes,
  // kEmpty (n = 0) when there is none, kError on a read failure or a record
  // longer than cap.
  virtual Status read(std::uint8_t* buf, std::size_t cap, std::size_t& n) = 0;
  // Replaces the stored record with n bytes, atomically (the next read sees
  // the old record or this one whole). kInvalid for n > kRestartStoreMaxBytes,
  // kError on failure.
  virtual Status write(const std::uint8_t* buf, std::size_t n) = 0;
  // This boot's id: kOk, or kError when it cannot be read (then no record
  // can be trusted: the firmware neither resumes nor writes).
  virtual Status boot_id(BootId& out) = 0;
  // Removes the record (a clean stop ends the flight's record): kOk also
  // when there was none, kError on failure.
  virtual Status clear() = 0;
  virtual const RestartStoreCounters& counters() const = 0;
};

}  // namespace bins::hal
