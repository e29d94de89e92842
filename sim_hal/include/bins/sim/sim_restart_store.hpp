#pragma once
// In-memory hal::RestartStore for the simulated HAL and the tests: the
// record survives as long as this object does, so a new executive wired to
// the same store is a "restarted" firmware. Fault knobs: a write that fails,
// a boot id that cannot be read, the stored bytes edited (corruption), the
// boot id changed (a reboot). No heap.
#include <array>
#include <cstring>

#include "bins/hal/restart_store.hpp"

namespace bins::sim {

class SimRestartStore final : public hal::RestartStore {
 public:
  explicit SimRestartStore(const hal::BootId& boot = {{0x5e, 0x11}}) : boot_(boot) {}

  hal::Status read(std::uint8_t* buf, std::size_t cap, std::size_t& n) override {
    n = 0;
    if (size_ == 0) {
      ++c_.read_empty;
      return hal::Status::kEmpty;
    }
    if (buf == nullptr || size_ > cap) {
      ++c_.read_errors;
      return hal::Status::kError;
    }
    std::memcpy(buf, data_.data(), size_);
    n = size_;
    ++c_.reads;
    return hal::Status::kOk;
  }
  hal::Status write(const std::uint8_t* buf, std::size_t n) override {
    if (buf == nullptr || n > data_.size()) {
      ++c_.write_errors;
      return hal::Status::kInvalid;
    }
    if (fail_writes_) {
      ++c_.write_errors;
      return hal::Status::kError;
    }
    std::memcpy(data_.data(), buf, n);
    size_ = n;
    ++c_.writes;
    return hal::Status::kOk;
  }
  hal::Status boot_id(hal::BootId& out) override {
    if (!boot_readable_) return hal::Status::kError;
    out = boot_;
    return hal::Status::kOk;
  }
  hal::Status clear() override {
    size_ = 0;
    return hal::Status::kOk;
  }
  const hal::RestartStoreCounters& counters() const override { return c_; }

  // Test knobs.
  void set_fail_writes(bool on) { fail_writes_ = on; }
  void set_boot_readable(bool on) { boot_readable_ = on; }
  void set_boot_id(const hal::BootId& b) { boot_ = b; }  // a reboot (the record stays)
  std::size_t size() const { return size_; }
  std::uint8_t* bytes() { return data_.data(); }  // edit the stored record in place

 private:
  hal::BootId boot_;
  std::array<std::uint8_t, hal::kRestartStoreMaxBytes> data_{};
  std::size_t size_ = 0;
  bool fail_writes_ = false;
  bool boot_readable_ = true;
  hal::RestartStoreCounters c_{};
};

}  // namespace bins::sim
