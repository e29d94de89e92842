#include "bench_io.hpp"
#include "bins/sim/text_util.hpp"

#include <dirent.h>
#include <gpiod.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace bins::bench {

using sim::trim;
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

double mono_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

class DebugfsSensor final : public FlagSensor {
 public:
  explicit DebugfsSensor(const Scenario& sc) : sc_(sc) {
    for (const auto& l : sc.flag_lines) offsets_.push_back(l.offset);
  }
  FlagSample read(double t_s) override {
    FlagSample s;
    s.t_s = t_s;
    std::vector<DebugfsLine> lines;
    if (!parse_debugfs_gpio(slurp("/sys/kernel/debug/gpio"), sc_.flags_chip, offsets_, lines)) return s;
    s.ok = true;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto bit = sc_.flag_lines[i].bit;
      if (!lines[i].found || !lines[i].output || lines[i].level < 0) {
        s.ok = false;
        continue;
      }
      if (s.consumer.empty() || lines[i].consumer != sc_.expect_consumer) s.consumer = lines[i].consumer;
      s.known |= 1ull << bit;
      if (lines[i].level == 1) s.word |= 1ull << bit;
    }
    return s;
  }

 private:
  const Scenario& sc_;
  std::vector<std::uint32_t> offsets_;
};

class GpiodSensor final : public FlagSensor {
 public:
  GpiodSensor(const Scenario& sc, gpiod_chip* chip, std::vector<gpiod_line*> lines)
      : sc_(sc), chip_(chip), lines_(std::move(lines)) {}
  ~GpiodSensor() override {
    for (auto* l : lines_) gpiod_line_release(l);
    gpiod_chip_close(chip_);
  }
  FlagSample read(double t_s) override {
    FlagSample s;
    s.t_s = t_s;
    s.ok = true;
    s.consumer = sc_.expect_consumer;  // not observable through wired inputs
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const int v = gpiod_line_get_value(lines_[i]);
      const auto bit = sc_.flag_lines[i].bit;
      if (v < 0) {
        s.ok = false;
        continue;
      }
      s.known |= 1ull << bit;
      if (v == 1) s.word |= 1ull << bit;
    }
    return s;
  }

 private:
  const Scenario& sc_;
  gpiod_chip* chip_;
  std::vector<gpiod_line*> lines_;
};

class ExecLiftoff final : public LiftoffDriver {
 public:
  explicit ExecLiftoff(std::string cmd) : cmd_(std::move(cmd)) {}
  ~ExecLiftoff() override {
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  bool trigger(std::string& error) override {
    const char* argv[] = {"/bin/sh", "-c", cmd_.c_str(), nullptr};
    const int rc = posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ);
    if (rc != 0) {
      error = "lift-off command '" + cmd_ + "' could not start: " + std::strerror(rc);
      pid_ = -1;
      return false;
    }
    return true;
  }
  void poll(double) override {
    if (pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == pid_) pid_ = -1;
  }

 private:
  std::string cmd_;
  pid_t pid_ = -1;
};

class GpioLiftoff final : public LiftoffDriver {
 public:
  GpioLiftoff(gpiod_chip* chip, gpiod_line* line, bool active_low, double pulse_s)
      : chip_(chip), line_(line), active_(active_low ? 0 : 1), pulse_s_(pulse_s) {}
  ~GpioLiftoff() override {
    gpiod_line_release(line_);
    gpiod_chip_close(chip_);
  }
  bool trigger(std::string& error) override {
    if (gpiod_line_set_value(line_, active_) != 0) {
      error = std::string("lift-off line set failed: ") + std::strerror(errno);
      return false;
    }
    t_end_ = mono_s() + pulse_s_;
    return true;
  }
  void poll(double) override {
    if (t_end_ > 0 && mono_s() >= t_end_) {
      gpiod_line_set_value(line_, 1 - active_);
      t_end_ = 0;
    }
  }

 private:
  gpiod_chip* chip_;
  gpiod_line* line_;
  int active_;
  double pulse_s_;
  double t_end_ = 0;
};

}  // namespace

std::unique_ptr<FlagSensor> make_flag_sensor(const Scenario& sc, std::string& error) {
  if (sc.flags == FlagSenseMethod::kDebugfs) {
    std::vector<DebugfsLine> l;
    std::vector<std::uint32_t> offs;
    for (const auto& x : sc.flag_lines) offs.push_back(x.offset);
    if (!parse_debugfs_gpio(slurp("/sys/kernel/debug/gpio"), sc.flags_chip, offs, l)) {
      error =
          "flags: " + sc.flags_chip + " not listed in /sys/kernel/debug/gpio (debugfs not mounted, or no such chip)";
      return nullptr;
    }
    return std::make_unique<DebugfsSensor>(sc);
  }
  if (sc.flags == FlagSenseMethod::kGpiod) {
    gpiod_chip* chip = gpiod_chip_open_lookup(sc.flags_chip.c_str());
    if (chip == nullptr) {
      error = "flags: cannot open GPIO chip '" + sc.flags_chip + "': " + std::strerror(errno);
      return nullptr;
    }
    std::vector<gpiod_line*> lines;
    for (const auto& x : sc.flag_lines) {
      gpiod_line* l = gpiod_chip_get_line(chip, x.offset);
      if (l == nullptr || gpiod_line_request_input(l, "bins-bench") != 0) {
        error = "flags: cannot request " + sc.flags_chip + " line " + std::to_string(x.offset) +
                " as input: " + std::strerror(errno);
        for (auto* r : lines) gpiod_line_release(r);
        gpiod_chip_close(chip);
        return nullptr;
      }
      lines.push_back(l);
    }
    return std::make_unique<GpiodSensor>(sc, chip, std::move(lines));
  }
  return nullptr;
}

std::unique_ptr<LiftoffDriver> make_liftoff_driver(const Scenario& sc, std::string& error) {
  if (sc.liftoff == LiftoffMethod::kExec) return std::make_unique<ExecLiftoff>(sc.liftoff_exec);
  if (sc.liftoff == LiftoffMethod::kGpio) {
    gpiod_chip* chip = gpiod_chip_open_lookup(sc.liftoff_gpio_chip.c_str());
    if (chip == nullptr) {
      error = "lift-off: cannot open GPIO chip '" + sc.liftoff_gpio_chip + "': " + std::strerror(errno);
      return nullptr;
    }
    gpiod_line* l = gpiod_chip_get_line(chip, sc.liftoff_gpio_line);
    const int idle = sc.liftoff_gpio_active_low ? 1 : 0;
    if (l == nullptr || gpiod_line_request_output(l, "bins-bench", idle) != 0) {
      error = "lift-off: cannot request " + sc.liftoff_gpio_chip + " line " + std::to_string(sc.liftoff_gpio_line) +
              " as output: " + std::strerror(errno);
      gpiod_chip_close(chip);
      return nullptr;
    }
    return std::make_unique<GpioLiftoff>(chip, l, sc.liftoff_gpio_active_low, sc.liftoff_pulse_s);
  }
  return nullptr;
}

std::vector<std::string> can_interfaces() {
  std::vector<std::string> out;
  DIR* d = opendir("/sys/class/net");
  if (d == nullptr) return out;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    if (trim(slurp(std::string("/sys/class/net/") + e->d_name + "/type")).rfind("280", 0) == 0)
      out.push_back(e->d_name);
  }
  closedir(d);
  return out;
}

std::string interface_problem(const std::string& iface) {
  const std::string dir = "/sys/class/net/" + iface;
  if (access(dir.c_str(), F_OK) != 0) {
    std::string names;
    for (const auto& n : can_interfaces()) names += (names.empty() ? "" : ", ") + n;
    return "interface '" + iface + "' does not exist (CAN interfaces here: " + (names.empty() ? "none" : names) + ")";
  }
  if (trim(slurp(dir + "/type")).rfind("280", 0) != 0) return "interface '" + iface + "' is not a CAN interface";
  const long flags = std::strtol(slurp(dir + "/flags").c_str(), nullptr, 16);
  if ((flags & 0x1) == 0)
    return "interface '" + iface + "' is down (e.g. ip link set " + iface + " type can bitrate 500000; ip link set " +
           iface + " up)";
  return "";
}

}  // namespace bins::bench
