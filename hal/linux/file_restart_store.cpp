#include "file_restart_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>

namespace bins::hal_linux {

namespace {
bool copy_path(std::array<char, FileRestartStore::kMaxPath>& dst, const char* a, const char* b) {
  const int n = std::snprintf(dst.data(), dst.size(), "%s%s", a, b);
  return n > 0 && static_cast<std::size_t>(n) < dst.size();
}

// Reads up to cap bytes of a whole file (cap + 1 probes for a longer one).
// Returns the bytes read, -1 with errno on failure.
long read_file(const char* path, std::uint8_t* buf, std::size_t cap) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  std::size_t got = 0;
  while (got <= cap) {
    std::uint8_t probe = 0;
    std::uint8_t* to = got < cap ? buf + got : &probe;
    const ssize_t r = ::read(fd, to, got < cap ? cap - got : 1);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  const int err = errno;
  ::close(fd);
  errno = err;
  return static_cast<long>(got);
}
}  // namespace

bool parse_boot_id(const char* text, std::size_t n, hal::BootId& out) {
  // 8-4-4-4-12 hex digits, as the kernel writes /proc/sys/kernel/random/boot_id.
  constexpr std::size_t kLen = 36;
  if (n < kLen) return false;
  std::size_t i = 0;
  for (auto& byte : out) {
    if (i == 8 || i == 13 || i == 18 || i == 23) {
      if (text[i] != '-') return false;
      ++i;
    }
    const auto [end, ec] = std::from_chars(text + i, text + i + 2, byte, 16);
    if (ec != std::errc() || end != text + i + 2) return false;
    i += 2;
  }
  for (; i < n; ++i) {
    if (text[i] != '\n' && text[i] != ' ' && text[i] != '\0') return false;
  }
  return true;
}

FileRestartStore::FileRestartStore(const char* path, const char* boot_id_path) {
  ok_ = path != nullptr && path[0] == '/' && copy_path(path_, path, "") && copy_path(tmp_, path, ".tmp") &&
        boot_id_path != nullptr && copy_path(boot_path_, boot_id_path, "");
  if (!ok_) return;
  std::array<char, kMaxPath> dir = path_;
  char* slash = std::strrchr(dir.data(), '/');
  if (slash != nullptr && slash != dir.data()) {
    *slash = '\0';
    (void)::mkdir(dir.data(), 0700);  // exists already: fine; cannot: the write reports it
  }
}

hal::Status FileRestartStore::read(std::uint8_t* buf, std::size_t cap, std::size_t& n) {
  n = 0;
  if (!ok_ || buf == nullptr) {
    ++c_.read_errors;
    return hal::Status::kError;
  }
  const long got = read_file(path_.data(), buf, cap);
  if (got < 0 && errno == ENOENT) {
    ++c_.read_empty;
    return hal::Status::kEmpty;
  }
  if (got < 0 || static_cast<std::size_t>(got) > cap) {
    c_.last_errno = got < 0 ? errno : EFBIG;
    ++c_.read_errors;
    return hal::Status::kError;
  }
  n = static_cast<std::size_t>(got);
  ++c_.reads;
  return hal::Status::kOk;
}

hal::Status FileRestartStore::fail_write(int err, bool unlink_tmp) {
  if (unlink_tmp) (void)::unlink(tmp_.data());
  c_.last_errno = err;
  ++c_.write_errors;
  return hal::Status::kError;
}

hal::Status FileRestartStore::write(const std::uint8_t* buf, std::size_t n) {
  if (!ok_ || buf == nullptr || n > hal::kRestartStoreMaxBytes) {
    ++c_.write_errors;
    return hal::Status::kInvalid;
  }
  const int fd = ::open(tmp_.data(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return fail_write(errno, false);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, buf + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int err = w < 0 ? errno : EIO;
      ::close(fd);
      return fail_write(err, true);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0) return fail_write(errno, true);
  if (::rename(tmp_.data(), path_.data()) != 0) return fail_write(errno, true);
  ++c_.writes;
  return hal::Status::kOk;
}

hal::Status FileRestartStore::boot_id(hal::BootId& out) {
  if (!have_boot_) {
    std::array<std::uint8_t, 64> text{};
    const long got = ok_ ? read_file(boot_path_.data(), text.data(), text.size()) : -1;
    if (got < 0 || static_cast<std::size_t>(got) > text.size() ||
        !parse_boot_id(reinterpret_cast<const char*>(text.data()), static_cast<std::size_t>(got), boot_)) {
      c_.last_errno = got < 0 ? errno : EINVAL;
      return hal::Status::kError;
    }
    have_boot_ = true;
  }
  out = boot_;
  return hal::Status::kOk;
}

hal::Status FileRestartStore::clear() {
  if (!ok_) return hal::Status::kError;
  if (::unlink(path_.data()) != 0 && errno != ENOENT) {
    c_.last_errno = errno;
    return hal::Status::kError;
  }
  return hal::Status::kOk;
}

}  // namespace bins::hal_linux
