#pragma once
// Input formats of bins-replay. CSV is read here; candump logs are decoded by
// the protocol codec (firmware/protocol) when it is built in.
#include <string>
#include <vector>

#include "bins/config/params.hpp"
#include "bins/hal/gyro_input.hpp"
#include "bins/protocol/candump_log.hpp"
#include "bins/sim/replay_csv.hpp"

namespace bins::sim {

struct ReplayInput {
  bool ok = false;
  std::string error;
  std::vector<hal::GyroSample> samples;
  bool candump = false;  // read as a candump log: times are bus receive times, seq the sensor's count
};

inline ReplayInput read_replay_input(const std::string& text, const std::string& format, const Params& params) {
  ReplayInput r;
  const bool looks_candump = !text.empty() && text[0] == '(';
  if (format == "candump" || (format == "auto" && looks_candump)) {
    // Same codec and CanGyroInput as the live firmware (ids from [can]).
    protocol::CandumpGyro g = protocol::gyro_from_candump(text.data(), text.size(), "candump", params.can);
    r.ok = g.ok;
    r.error = g.error;
    r.samples = std::move(g.samples);
    r.candump = true;
    return r;
  }
  CsvReadResult c = read_gyro_csv(text.data(), text.size());
  r.ok = c.ok;
  r.error = c.error;
  r.samples = std::move(c.samples);
  return r;
}

}  // namespace bins::sim
