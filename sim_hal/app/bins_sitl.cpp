// bins-sitl: the firmware (the same composition and tick driver as bins-fw,
// firmware/app/fw_app.hpp) on the in-memory CAN bus with the simulated gyro as
// a node on it, on the real monotonic clock: software in the loop on a
// machine without CAN. The sensor sends the sim model's samples (and the
// lift-off command at the end of the pad, [sim] pad_s) at its own 25 Hz
// schedule from start-up; the firmware phase-locks to it as to a real one.
#include "cli.hpp"

#include <csignal>
#include <iostream>
#include <string>

#include "bins/config/config_loader.hpp"
#include "bins/sim/can_gyro_sensor.hpp"
#include "bins/sim/sim_can.hpp"
#include "fw_app.hpp"
#include "posix_clock.hpp"

using namespace bins;

namespace {
volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_reload = 0;
void on_signal(int) { g_stop = 1; }
void on_reload(int) { g_reload = 1; }
}  // namespace

int main(int argc, char** argv) {
  bins::cli::App cli{"bins-sitl: the BINS firmware on the in-memory CAN bus with a simulated gyro (real time)"};
  std::string config_path;
  app::RunOptions opt;
  cli.add_option("--config", config_path, "firmware TOML config ([sim] configures the sensor)")
      .required()
      .existing_file();
  cli.add_option("--once", opt.once, "run this many ticks, then exit");
  if (const auto rc = cli.parse(argc, argv)) return *rc;

  Params params;
  if (const ConfigResult r = load_config_file(config_path, params); !r.ok) {
    std::cerr << "bins-sitl: " << r.error << "\n";
    return 2;
  }
  hal_linux::PosixClock clock;
  sim::SimCanBus bus(clock);
  sim::CanGyroSensor sensor(params, bus.port(0), clock.now());
  bus.set_source(&sensor);
  app::Backends b;
  b.clock = &clock;
  b.can = &bus.port(1);
  opt.stop = &g_stop;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  // Installed before READY: a reload (SIGHUP) must never meet the default action (exit).
  struct sigaction hup {};
  hup.sa_handler = on_reload;
  sigaction(SIGHUP, &hup, nullptr);
  opt.reload = &g_reload;
  return app::run_firmware(params, b, opt);
}
