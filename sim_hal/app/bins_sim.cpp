// bins-sim: the executive on the simulated HAL in virtual time, Monte-Carlo.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include "cli.hpp"

#include "bins/config/config_loader.hpp"
#include "bins/sim/alloc_hook.hpp"
#include "bins/sim/monte_carlo.hpp"
#include "sim_report.hpp"

namespace fs = std::filesystem;
using namespace bins;

int main(int argc, char** argv) {
  bins::cli::App app{"bins-sim: run the BINS executive on the simulated HAL (virtual time, Monte-Carlo)"};
  std::string profile = "paper2012", dynamics, filter = "", out_dir = "out/sim", config_path;
  std::uint32_t runs = 1;
  std::uint64_t seed = 1;
  bool seed_given = false;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  double outliers = 0.0, outlier_dps = 5.0;
  std::vector<std::string> dropouts;
  bool no_plot = false, quiet = false;
  app.add_option("--profile", profile, "truth profile (paper2012: Table 1 program, Table 2 gyro)")
      .one_of({"paper2012"});
  app.add_option("--dynamics", dynamics,
                 "truth vehicle motion (default: the config's sim.dynamics.model, paper; sim_hal/README.md)")
      .one_of(std::vector<std::string>(kDynamicsModelNames.begin(), kDynamicsModelNames.end()));
  app.add_option("--filter", filter, "filter kind (default: the config's filter.kind)").one_of({"paper", "flight"});
  app.add_option("--runs", runs, "Monte-Carlo runs").range(1u, 100000u);
  app.add_option_function(
      "--seed",
      [&](std::uint64_t s) {
        seed = s;
        seed_given = true;
      },
      "base seed (default: the config's sim.seed)");
  app.add_option("--out", out_dir, "output directory (summary.json, errors.csv, gyro.csv, truth.csv, errors.png)");
  app.add_option("--config", config_path, "TOML config (default: built-in defaults = firmware/config/default.toml)")
      .existing_file();
  app.add_option("--jobs", jobs, "worker threads").range(1u, 64u);
  app.add_option("--outliers", outliers, "fraction of samples replaced by outliers").range(0.0, 1.0);
  app.add_option("--outlier-dps", outlier_dps, "outlier value magnitude, deg/s").range(0.0, 300.0);
  app.add_option("--dropout", dropouts, "sensor silence START_S:LEN_S (power-on time), repeatable");
  bool true_cal = false;
  app.add_flag("--true-calibration", true_cal,
               "give each run's filters that run's true triad (I + H0): the paper's 'perfectly calibrated H'");
  app.add_flag("--no-plot", no_plot, "do not run gnuplot");
  app.add_flag("--quiet", quiet, "no table on stdout");
  if (const auto rc = app.parse(argc, argv)) return *rc;

  Params params;
  if (!config_path.empty()) {
    ConfigResult r = load_config_file(config_path, params);
    if (!r.ok) {
      std::cerr << "bins-sim: " << r.error << "\n";
      return 2;
    }
  }
  for (std::size_t i = 0; i < kDynamicsModelNames.size(); ++i) {
    if (dynamics == kDynamicsModelNames[i]) params.sim.dynamics.model = static_cast<DynamicsModel>(i);
  }
  // The truth profile reported: the paper's name for its own truth, else the dynamics model's.
  if (params.sim.dynamics.model != DynamicsModel::kPaper) profile = to_string(params.sim.dynamics.model);
  sim::McOptions opt;
  opt.params = params;
  opt.kind = params.filter.kind;
  if (filter == "paper") opt.kind = FilterKind::kPaper;
  if (filter == "flight") opt.kind = FilterKind::kFlight;
  opt.runs = runs;
  opt.true_calibration = true_cal;
  opt.seed = seed_given ? seed : params.sim.seed;
  opt.jobs = jobs;
  opt.faults.outlier_fraction = outliers;
  opt.faults.outlier_dps = outlier_dps;
  for (const std::string& d : dropouts) {
    double a = 0, b = 0;
    char colon = 0;
    std::istringstream is(d);
    if (!(is >> a >> colon >> b) || colon != ':' || a < 0 || b <= 0 ||
        opt.faults.num_dropouts >= sim::SimFaults::kMaxDropouts) {
      std::cerr << "bins-sim: --dropout '" << d << "': expected START_S:LEN_S (at most " << sim::SimFaults::kMaxDropouts
                << ")\n";
      return 2;
    }
    const auto i = static_cast<std::size_t>(opt.faults.num_dropouts++);
    opt.faults.dropout_start_s[i] = a;
    opt.faults.dropout_len_s[i] = b;
  }
  const bool tty = isatty(STDERR_FILENO) != 0;
  if (tty && runs > 1) {
    opt.progress = [](std::uint32_t done, std::uint32_t total) {
      const int w = 40;
      const int f = static_cast<int>(w * done / total);
      std::fprintf(stderr, "\r[%.*s%*s] %u/%u runs", f, "########################################", w - f, "", done,
                   total);
      if (done == total) std::fputc('\n', stderr);
    };
  }

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "bins-sim: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 2;
  }
  sim::McResult res = sim::run_monte_carlo(opt);
  sim::ReportInfo info{profile, to_string(opt.kind), runs, opt.seed, params.executive.period_s, alloc::hook_linked()};
  if (!quiet) sim::print_table(std::cout, res, info, params);
  const std::string err = sim::write_outputs(out_dir, res, info, params, !no_plot);
  if (!err.empty()) {
    std::cerr << "bins-sim: " << err << "\n";
    return 1;
  }
  if (!quiet)
    std::cout << "report: " << fs::path(out_dir) / "summary.json"
              << "\n";
  return 0;
}
