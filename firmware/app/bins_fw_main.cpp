// bins-fw: the flight program. Wires the firmware (fw_app.hpp) to the Linux
// backends only: CLOCK_MONOTONIC, SocketCAN, libgpiod (when built and
// [gpio] enabled) and systemd's notify socket. Simulated-sensor runs are
// bins-sitl's (sim_hal/app); this binary contains no simulation code.
// SIGTERM/SIGINT end the loop (final counters line, exit 0); SIGHUP takes
// updated TLE files (visibility).
#include "cli.hpp"

#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "bins/config/config_loader.hpp"
#include "file_restart_store.hpp"
#include "fw_app.hpp"
#include "posix_clock.hpp"
#include "sd_notify.hpp"
#include "socketcan_iface.hpp"
#ifdef BINS_HAVE_GPIOD
#include "gpio_discrete.hpp"
#endif

using namespace bins;

namespace {

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_reload = 0;
void on_signal(int) { g_stop = 1; }
void on_reload(int) { g_reload = 1; }

// systemd: READY once the loop is about to run, WATCHDOG=1 from the loop (a
// stuck loop stops feeding it), STOPPING on exit. Inert outside systemd.
class SystemdHooks final : public app::LoopHooks {
 public:
  SystemdHooks() {
    if (sd_.init(true) != hal::Status::kOk) {
      std::fprintf(
          stderr, "bins-fw: warning: sd_notify unavailable (NOTIFY_SOCKET/WATCHDOG_USEC malformed or socket failed)\n");
    }
  }
  void ready() override { sd_.ready(); }
  void on_tick(hal::MonoNs now) override { sd_.watchdog_tick(now); }
  void stopping() override { sd_.stopping(); }

 private:
  hal::linux_backend::SdNotifier sd_;
};

const char* timestamp_name(hal_linux::TimestampSource s) {
  switch (s) {
    case hal_linux::TimestampSource::kNanoseconds: return "ns";
    case hal_linux::TimestampSource::kMicroseconds: return "us";
    default: return "clock";
  }
}

// Opens the SocketCAN interface; false only when no CAN socket can be made at
// all (a missing or down interface is retried by the backend).
bool open_can(hal_linux::SocketCanIface& sock, const protocol::CanParams& can) {
  const hal::Status st = sock.open();
  if (st == hal::Status::kError) {
    std::fprintf(stderr, "bins-fw: cannot create a CAN socket: %s\n", std::strerror(sock.counters().last_errno));
    return false;
  }
  if (st != hal::Status::kOk) {
    std::fprintf(stderr, "bins-fw: warning: %s: %s; retrying every %.3f s\n", can.interface.data(), hal::to_string(st),
                 can.reopen_interval_s);
  }
  std::fprintf(stderr, "bins-fw: socketcan %s: kernel filter %s, timestamps %s, overflow counting %s\n",
               can.interface.data(), sock.kernel_filter() ? "yes" : "no (user space)",
               timestamp_name(sock.timestamp_source()), sock.overflow_counting() ? "yes" : "no");
  return true;
}

hal_linux::SocketCanConfig socket_config(const Params& p) {
  hal_linux::SocketCanConfig cc;
  cc.interface = p.can.interface.data();
  cc.rx_ids[cc.num_rx_ids++] = p.can.gyro_id;
  cc.rx_ids[cc.num_rx_ids++] = p.can.command_id;
  cc.retry_interval_ns = std::llround(p.can.reopen_interval_s * 1e9);
  return cc;
}

}  // namespace

int main(int argc, char** argv) {
  bins::cli::App cli{"bins-fw: BINS angular-rate firmware (25 Hz loop, SocketCAN in/out)"};
  cli.footer(
      "Restart: at lift-off the firmware writes a checked restart record to runtime.restart_record_path\n"
      "(default /run/bins-fw/restart.rec; \"\" disables it). Started again in the same boot (watchdog restart,\n"
      "crash), it resumes in flight from a valid record (health bit 'restarted'); with no valid record and\n"
      "the lift-off discrete already asserted it flies with the lift-off time unknown ('restarted' +\n"
      "'not_aligned', programme not followed, sigma from the nominal bias). A clean stop removes the record.\n"
      "Details: firmware/executive/README.md, \"Restart\".");
  std::string config_path, iface;
  app::RunOptions opt;
  cli.add_option("--config", config_path, "firmware TOML config").required().existing_file();
  cli.add_option("--iface", iface, "SocketCAN interface (overrides can.interface)");
  cli.add_option("--once", opt.once, "run this many ticks, then exit");
  if (const auto rc = cli.parse(argc, argv)) return *rc;

  Params params;
  if (const ConfigResult r = load_config_file(config_path, params); !r.ok) {
    std::cerr << "bins-fw: " << r.error << "\n";
    return 2;
  }
  if (!iface.empty() && !protocol::set_interface(params.can, iface.c_str())) {
    std::cerr << "bins-fw: --iface '" << iface << "': must be 1.." << protocol::kIfNameMax << " characters\n";
    return 2;
  }
  app::apply_runtime(params.runtime);

  hal_linux::PosixClock clock;
  hal_linux::SocketCanIface sock(clock, socket_config(params));
  if (!open_can(sock, params.can)) return 1;
  app::Backends b;
  b.clock = &clock;
  b.can = &sock;
#ifdef BINS_HAVE_GPIOD
  hal_linux::GpiodDiscrete gpio;  // lift-off discrete in, flags/heartbeat out
  if (params.gpio.enabled) {
    std::string gerr;
    if (!gpio.open(params.gpio, clock, gerr)) {
      std::cerr << "bins-fw: " << gerr << "\n";
      return 1;
    }
    b.discretes = &gpio;
    std::fprintf(stderr, "bins-fw: gpio %s: %u output line(s), lift-off input %s\n", params.gpio.chip.c_str(),
                 params.gpio.num_outputs, params.gpio.liftoff_enabled ? "yes" : "no");
  }
#else
  if (params.gpio.enabled) {
    std::cerr << "bins-fw: [gpio] enabled but this build has no libgpiod backend\n";
    return 1;
  }
#endif
  hal_linux::FileRestartStore restart(params.runtime.restart_record_path.data());
  if (params.runtime.restart_record_path[0] != '\0') b.restart = &restart;
  SystemdHooks hooks;
  opt.hooks = &hooks;
  opt.stop = &g_stop;
  struct sigaction sa {};
  sa.sa_handler = on_signal;  // no SA_RESTART: the sleep is retried to its deadline
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  // Installed before READY: a reload (SIGHUP) must never meet the default action (exit).
  struct sigaction hup {};
  hup.sa_handler = on_reload;
  sigaction(SIGHUP, &hup, nullptr);
  opt.reload = &g_reload;
  return app::run_firmware(params, b, opt);
}
