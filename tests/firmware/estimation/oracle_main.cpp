// bins-oracle: the acceptance matrix's hindsight oracle (oracle.hpp) for one
// truth profile; JSON on stdout.
//   bins-oracle --dynamics NAME [--config F] [--runs N] [--seed S] [--jobs J]
#include <iostream>
#include <thread>
#include "cli.hpp"

#include "bins/config/config_loader.hpp"
#include "bins/sim/text_util.hpp"
#include "oracle.hpp"

using namespace bins;

int main(int argc, char** argv) {
  bins::cli::App app{"bins-oracle: the best hindsight-tuned linear Kalman filter of a family, per truth profile"};
  std::string dynamics, config_path;
  std::uint32_t runs = 200;
  std::uint64_t seed = 1;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  app.add_option("--dynamics", dynamics, "truth vehicle motion (bins-sim --dynamics)")
      .one_of(std::vector<std::string>(kDynamicsModelNames.begin(), kDynamicsModelNames.end()));
  app.add_option("--config", config_path, "TOML config (the sensor model and the programme)").existing_file();
  app.add_option("--runs", runs, "runs (the same seeds as bins-sim's)").range(1u, 100000u);
  app.add_option("--seed", seed, "base seed");
  app.add_option("--jobs", jobs, "worker threads").range(1u, 64u);
  if (const auto rc = app.parse(argc, argv)) return *rc;
  Params p;
  if (!config_path.empty()) {
    const ConfigResult r = load_config_file(config_path, p);
    if (!r.ok) {
      std::cerr << "bins-oracle: " << r.error << "\n";
      return 2;
    }
  }
  for (std::size_t i = 0; i < kDynamicsModelNames.size(); ++i) {
    if (dynamics == kDynamicsModelNames[i]) p.sim.dynamics.model = static_cast<DynamicsModel>(i);
  }
  const oracle::Result r = oracle::run(p, seed, runs, jobs);
  using sim::json_number;
  std::cout << "{\"schema\": \"bins-oracle/1\", \"profile\": \"" << to_string(p.sim.dynamics.model)
            << "\", \"runs\": " << runs << ", \"seed\": " << seed
            << ",\n \"best\": {\"q_dps2\": " << json_number(r.best.q_dps2)
            << ", \"step_sigma_dps\": " << json_number(r.best.step_sigma_dps)
            << ", \"rms_dps\": " << json_number(r.best.rms_dps) << ", \"rms_axis_dps\": ["
            << json_number(r.rms_axis_dps[0]) << ", " << json_number(r.rms_axis_dps[1]) << ", "
            << json_number(r.rms_axis_dps[2]) << "], \"p99_abs_error_dps\": " << json_number(r.p99_abs_error_dps)
            << ", \"max_abs_error_dps\": " << json_number(r.max_abs_error_dps) << "},\n \"grid\": [";
  for (std::size_t i = 0; i < r.grid.size(); ++i) {
    std::cout << (i ? ",\n  " : "\n  ") << "{\"q_dps2\": " << json_number(r.grid[i].q_dps2)
              << ", \"step_sigma_dps\": " << json_number(r.grid[i].step_sigma_dps)
              << ", \"rms_dps\": " << json_number(r.grid[i].rms_dps) << "}";
  }
  std::cout << "]}\n";
  return 0;
}
