#pragma once
// Input formats of bins-replay. CSV is read here; candump logs are decoded by
// the protocol codec (firmware/protocol) when it is built in.
#include <string>
#include <vector>

#include "bins/config/params.hpp"
#include "bins/hal/gyro_input.hpp"
#include "bins/sim/replay_csv.hpp"

namespace bins::sim {

struct ReplayInput {
  bool ok = false;
  std::string error;
  std::vector<hal::GyroSample> samples;
};

inline ReplayInput read_replay_input(const std::string& text, const std::string& format,
                                     const Params& params) {
  (void)params;
  ReplayInput r;
  const bool looks_candump = !text.empty() && text[0] == '(';
  if (format == "candump" || (format == "auto" && looks_candump)) {
    r.error = "candump logs are not supported by this build";
    return r;
  }
  CsvReadResult c = read_gyro_csv(text.data(), text.size());
  r.ok = c.ok;
  r.error = c.error;
  r.samples = std::move(c.samples);
  return r;
}

}  // namespace bins::sim
