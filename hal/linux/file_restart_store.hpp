#pragma once
// hal::RestartStore on Linux: one file (default /run/bins-fw/restart.rec,
// [runtime] restart_record_path), written as <path>.tmp then rename()d over
// the record, so a crash mid-write leaves the old record or the new one,
// never a torn one (the decode's CRC catches anything else). No fsync: the
// record must survive a process restart, which the page cache does; a
// reboot makes it useless anyway (boot id). /run is tmpfs: each call is a
// few microseconds of local file work, never a wait on a device.
// The boot id is read once from /proc/sys/kernel/random/boot_id (a UUID).
// Construction creates the record's directory if missing (one level, 0700;
// under systemd it is the unit's RuntimeDirectory). No heap; not thread-safe.
#include <array>

#include "bins/hal/restart_store.hpp"

namespace bins::hal_linux {

inline constexpr const char* kBootIdPath = "/proc/sys/kernel/random/boot_id";

// "xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx" (hex, either case, trailing
// whitespace allowed) -> 16 bytes. False on anything else.
bool parse_boot_id(const char* text, std::size_t n, hal::BootId& out);

class FileRestartStore final : public hal::RestartStore {
 public:
  static constexpr std::size_t kMaxPath = 240;
  // path: the record's file (absolute, < kMaxPath characters); boot_id_path:
  // where the boot id is read (tests point it elsewhere).
  explicit FileRestartStore(const char* path, const char* boot_id_path = kBootIdPath);
  // False when the path was empty or too long (every call then fails).
  bool ok() const { return ok_; }

  hal::Status read(std::uint8_t* buf, std::size_t cap, std::size_t& n) override;
  hal::Status write(const std::uint8_t* buf, std::size_t n) override;
  hal::Status boot_id(hal::BootId& out) override;
  hal::Status clear() override;
  const hal::RestartStoreCounters& counters() const override { return c_; }

 private:
  hal::Status fail_write(int err, bool unlink_tmp);
  std::array<char, kMaxPath> path_{}, tmp_{}, boot_path_{};
  bool ok_ = false;
  bool have_boot_ = false;
  hal::BootId boot_{};
  hal::RestartStoreCounters c_{};
};

}  // namespace bins::hal_linux
