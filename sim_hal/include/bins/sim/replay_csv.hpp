#pragma once
// Reader of recorded gyro sequences for bins-replay: CSV with header
// `t_s,gx_dps,gy_dps,gz_dps` (column order free, extra columns ignored),
// times in seconds (strictly increasing), rates in deg/s, all finite.
// Parses a whole buffer (fuzzable); on error nothing is returned but the
// message naming line and column.
#include <cstddef>
#include <string>
#include <vector>

#include "bins/hal/gyro_input.hpp"

namespace bins::sim {

struct CsvReadResult {
  bool ok = false;
  std::string error;  // "line N: ..." when !ok
  std::vector<hal::GyroSample> samples;
};

CsvReadResult read_gyro_csv(const char* data, std::size_t size);

}  // namespace bins::sim
