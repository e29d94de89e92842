#pragma once
// bins-bench outputs: DIR/report.json (schema "bins-bench/1": every check
// with its figure and limit, plus the distributions), DIR/report.md (short
// summary), DIR/errors.svg (estimate - truth per axis with +-3 sigma),
// DIR/period.svg (tick period over the run), DIR/ticks.csv and DIR/samples.csv
// (the raw record: firmware ticks, gyro samples sent).
#include <string>

#include "bench_judge.hpp"

namespace bins::bench {

struct ReportMeta {
  std::string scenario_name;
  std::string iface;
  std::string firmware_config;
  std::string started_utc;  // ISO 8601
  double nominal_period_s = 0.04;
};

struct Distribution {
  int n = 0;
  double min = kNaN, p50 = kNaN, p90 = kNaN, p99 = kNaN, max = kNaN;
};
Distribution distribution(const std::vector<double>& v);
std::vector<double> tick_periods_ms(const Record& rec);

// Writes every file; false (with a message) when the directory is not writable.
bool write_report(const std::string& dir, const ReportMeta& meta, const Scenario& sc, const Record& rec,
                  const PlatformFloor& floor, const Verdict& v, std::string& error);
std::string report_json(const ReportMeta& meta, const Scenario& sc, const Record& rec, const PlatformFloor& floor,
                        const Verdict& v);
std::string report_markdown(const ReportMeta& meta, const Record& rec, const PlatformFloor& floor, const Verdict& v);

}  // namespace bins::bench
