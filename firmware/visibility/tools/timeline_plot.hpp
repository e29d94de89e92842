#pragma once
// The windows of a schedule drawn with gnuplot (bins-visibility --format png):
// one row per (satellite, station) pair, windows as bars over UTC coloured by
// station, the flag bits a pair drives labelled on the right, and optionally
// the elevation profile of one pair underneath (sampled from SGP4, with the
// exact window maxima marked). Host tool code: allocates, runs gnuplot.
#include <cstddef>
#include <string>
#include <vector>

#include "bins/visibility/constellation.hpp"
#include "bins/visibility/schedule.hpp"

namespace bins::visibility::tools {

struct TimelineRow {
  std::size_t sat = 0, station = 0;
  std::string bits;  // e.g. "bit 3" or "bits 3,7"; empty: not mapped
};

struct TimelineInput {
  double start_s = 0, stop_s = 0;  // UTC
  const Constellation* con = nullptr;
  const std::vector<Station>* stations = nullptr;
  const WindowList* windows = nullptr;
  std::vector<TimelineRow> rows;   // top to bottom
  std::size_t rows_not_drawn = 0;  // pairs left out (row limit), named in the title
  int profile_row = -1;            // index into rows: elevation panel, or -1
  std::string subtitle;            // method, counts
};

// Writes `png` (a gnuplot script in a temporary file, removed on success).
// Returns "" or an error message.
std::string write_timeline_png(const TimelineInput& in, const std::string& png);

}  // namespace bins::visibility::tools
