#pragma once
// Scenario files (TOML) for bins-bench. Unknown keys and out-of-range values
// are errors naming the key. See sim_hal/bench/scenarios/*.toml.
#include <string>

#include "bench_types.hpp"

namespace bins::bench {

struct ScenarioResult {
  bool ok = false;
  std::string error;
};
ScenarioResult load_scenario_file(const std::string& path, Scenario& out);
ScenarioResult load_scenario_string(const std::string& text, const std::string& source, Scenario& out);

}  // namespace bins::bench
