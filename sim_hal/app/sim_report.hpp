#pragma once
// bins-sim report writers: the per-stage table, summary.json
// (schema bins-sim-summary/1), errors.csv, gyro.csv, truth.csv and the
// gnuplot figure.
#include <ostream>
#include <string>

#include "bins/config/params.hpp"
#include "bins/sim/monte_carlo.hpp"

namespace bins::sim {

struct ReportInfo {
  std::string profile;
  std::string filter;
  std::uint32_t runs;
  std::uint64_t seed;
  double period_s;
  bool alloc_counted;
};

// The paper's published error band for stage i (0-based) of the paper2012 profile.
double paper_band_dps(std::size_t stage);

void print_table(std::ostream& os, const McResult& r, const ReportInfo& info, const Params& p);
// Returns "" on success, else an error message. Files are written whole or not at all.
std::string write_outputs(const std::string& dir, const McResult& r, const ReportInfo& info, const Params& p,
                          bool plot);
std::string summary_json(const McResult& r, const ReportInfo& info, const Params& p);

}  // namespace bins::sim
