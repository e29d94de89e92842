#include "bench_report.hpp"
#include "bins/sim/text_util.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace bins::bench {

using sim::json_number;
namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += c;
    }
  }
  return o;
}

std::string dist_json(const Distribution& d) {
  return "{\"n\": " + std::to_string(d.n) + ", \"min\": " + json_number(d.min) + ", \"p50\": " + json_number(d.p50) +
         ", \"p90\": " + json_number(d.p90) + ", \"p99\": " + json_number(d.p99) + ", \"max\": " + json_number(d.max) +
         "}";
}

std::vector<double> latencies_ms(const Record& rec) {
  std::vector<double> out;
  for (const FwTick& t : rec.ticks) {
    if (!t.valid) continue;
    const int si = sample_before(rec, t.t_s);
    if (si >= 0) out.push_back((t.t_s - rec.sent[static_cast<std::size_t>(si)].t_s) * 1e3);
  }
  return out;
}

// Minimal SVG line plot: series of (x, y) in data units.
struct Series {
  std::string name, color;
  std::vector<std::pair<double, double>> pts;
  bool dashed = false;
};

std::string svg_plot(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                     const std::vector<Series>& series) {
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  for (const auto& s : series)
    for (const auto& [x, y] : s.pts) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  if (!(x1 > x0)) {
    x0 = 0;
    x1 = 1;
  }
  if (!std::isfinite(y0)) {
    y0 = -1;
    y1 = 1;
  }
  if (!(y1 > y0)) {
    y0 -= 1;
    y1 += 1;
  }
  const double W = 900, H = 420, L = 80, R = 160, T = 40, B = 50;
  auto px = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto py = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << title << "</text>\n"
    << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (int i = 0; i <= 4; ++i) {
    const double x = x0 + (x1 - x0) * i / 4, y = y0 + (y1 - y0) * i / 4;
    o << "<text x=\"" << px(x) << "\" y=\"" << H - B + 15 << "\" text-anchor=\"middle\">" << json_number(x)
      << "</text>\n"
      << "<text x=\"" << L - 5 << "\" y=\"" << py(y) + 4 << "\" text-anchor=\"end\">" << json_number(y) << "</text>\n"
      << "<line x1=\"" << L << "\" x2=\"" << W - R << "\" y1=\"" << py(y) << "\" y2=\"" << py(y)
      << "\" stroke=\"#ddd\"/>\n";
  }
  o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">" << xlabel << "</text>\n"
    << "<text x=\"15\" y=\"" << H / 2 << "\" transform=\"rotate(-90 15 " << H / 2 << ")\" text-anchor=\"middle\">"
    << ylabel << "</text>\n";
  int k = 0;
  for (const auto& s : series) {
    o << "<polyline fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"1\""
      << (s.dashed ? " stroke-dasharray=\"4 3\"" : "") << " points=\"";
    for (const auto& [x, y] : s.pts)
      if (std::isfinite(x) && std::isfinite(y)) o << px(x) << ',' << py(y) << ' ';
    o << "\"/>\n<text x=\"" << W - R + 10 << "\" y=\"" << T + 15 + 16 * k << "\" fill=\"" << s.color << "\">" << s.name
      << "</text>\n";
    ++k;
  }
  o << "</svg>\n";
  return o.str();
}

bool write_file(const std::string& path, const std::string& text, std::string& error) {
  std::ofstream f(path);
  f << text;
  if (!f) {
    error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace

Distribution distribution(const std::vector<double>& v) {
  Distribution d;
  d.n = static_cast<int>(v.size());
  d.min = percentile(v, 0);
  d.p50 = percentile(v, 0.5);
  d.p90 = percentile(v, 0.9);
  d.p99 = percentile(v, 0.99);
  d.max = percentile(v, 1);
  return d;
}

std::vector<double> tick_periods_ms(const Record& rec) {
  std::vector<double> p;
  for (std::size_t i = 1; i < rec.ticks.size(); ++i) p.push_back((rec.ticks[i].t_s - rec.ticks[i - 1].t_s) * 1e3);
  return p;
}

std::string report_json(const ReportMeta& meta, const Scenario& sc, const Record& rec, const PlatformFloor& floor,
                        const Verdict& v) {
  std::ostringstream j;
  j << "{\"schema\": \"bins-bench/1\",\n \"scenario\": \"" << esc(sc.name) << "\", \"interface\": \"" << esc(meta.iface)
    << "\", \"firmware_config\": \"" << esc(meta.firmware_config) << "\", \"started_utc\": \"" << esc(meta.started_utc)
    << "\",\n \"passed\": " << (v.failed() == 0 ? "true" : "false") << ", \"failed\": " << v.failed()
    << ", \"abort_reason\": \"" << esc(rec.abort_reason) << "\",\n \"checks\": [\n";
  for (std::size_t i = 0; i < v.checks.size(); ++i) {
    const Check& c = v.checks[i];
    j << "  {\"name\": \"" << esc(c.name) << "\", \"pass\": " << (c.pass ? "true" : "false")
      << ", \"figure\": " << json_number(c.figure) << ", \"relation\": \"" << esc(c.relation)
      << "\", \"limit\": " << json_number(c.limit) << ", \"unit\": \"" << esc(c.unit) << "\", \"what\": \""
      << esc(c.what) << "\"}" << (i + 1 < v.checks.size() ? ",\n" : "\n");
  }
  const auto periods = tick_periods_ms(rec);
  // Period histogram, 1 ms bins.
  std::vector<std::pair<int, int>> hist;
  for (double p : periods) {
    const int b = static_cast<int>(std::floor(p));
    auto it = std::find_if(hist.begin(), hist.end(), [&](auto& h) { return h.first == b; });
    if (it == hist.end()) hist.push_back({b, 1});
    else ++it->second;
  }
  std::sort(hist.begin(), hist.end());
  j << " ],\n \"figures\": {\n  \"nominal_period_ms\": " << json_number(meta.nominal_period_s * 1e3)
    << ",\n  \"period_ms\": " << dist_json(distribution(periods)) << ",\n  \"period_histogram_ms\": [";
  for (std::size_t i = 0; i < hist.size(); ++i)
    j << (i ? ", " : "") << "[" << hist[i].first << ", " << hist[i].second << "]";
  j << "],\n  \"latency_ms\": " << dist_json(distribution(latencies_ms(rec)))
    << ",\n  \"platform_floor_lateness_us\": {\"measured\": " << (floor.measured ? "true" : "false")
    << ", \"n\": " << floor.n << ", \"p50\": " << json_number(floor.median_us)
    << ", \"p99\": " << json_number(floor.p99_us) << ", \"max\": " << json_number(floor.max_us)
    << ", \"missed\": " << floor.missed << "},\n  \"samples_sent\": " << rec.sent.size()
    << ", \"ticks_received\": " << rec.ticks.size() << ", \"flag_reads\": " << rec.flags.size()
    << ",\n  \"liftoff_request_t_s\": " << json_number(rec.liftoff_request_t_s)
    << ", \"run_s\": " << json_number(rec.end_t_s) << ",\n  \"bus\": {\"firmware_frames\": " << rec.bus.fw_frames
    << ", \"decode_errors\": " << rec.bus.decode_errors << ", \"other_frames\": " << rec.bus.other_frames
    << ", \"error_frames\": " << rec.bus.error_frames << ", \"bus_off\": " << rec.bus.bus_off
    << ", \"error_passive\": " << rec.bus.error_passive << ", \"controller_problems\": " << rec.bus.controller_problems
    << ", \"tx_full\": " << rec.bus.tx_full << ", \"tx_errors\": " << rec.bus.tx_errors << "}\n }\n}\n";
  return j.str();
}

std::string report_markdown(const ReportMeta& meta, const Record& rec, const PlatformFloor& floor, const Verdict& v) {
  std::ostringstream m;
  const int f = v.failed();
  m << "# bins-bench: " << meta.scenario_name << " — " << (f == 0 ? "PASS" : "FAIL") << "\n\n"
    << "Interface `" << meta.iface << "`, started " << meta.started_utc << ", " << rec.ticks.size()
    << " firmware ticks, " << rec.sent.size() << " gyro samples, " << v.checks.size() << " checks, " << f
    << " failed.\n\n";
  if (!rec.abort_reason.empty()) m << "**Aborted:** " << rec.abort_reason << "\n\n";
  const Distribution p = distribution(tick_periods_ms(rec)), l = distribution(latencies_ms(rec));
  char b[512];
  std::snprintf(b, sizeof b,
                "Tick period ms: min %.2f, p50 %.2f, p90 %.2f, p99 %.2f, max %.2f (n=%d). "
                "Latency ms: p50 %.2f, p99 %.2f, max %.2f.",
                p.min, p.p50, p.p90, p.p99, p.max, p.n, l.p50, l.p99, l.max);
  m << b << "\n";
  if (floor.measured) {
    std::snprintf(b, sizeof b,
                  "Platform clock_nanosleep lateness (same boot) us: p50 %.0f, p99 %.0f, max %.0f, missed %d/%d.",
                  floor.median_us, floor.p99_us, floor.max_us, floor.missed, floor.n);
    m << b << "\n";
  }
  m << "\n| check | result | figure | limit | what |\n|---|---|---|---|---|\n";
  for (const Check& c : v.checks) {
    m << "| " << c.name << " | " << (c.pass ? "ok" : "**FAIL**") << " | " << json_number(c.figure) << " " << c.unit
      << " | " << c.relation << " " << json_number(c.limit) << " | " << c.what << " |\n";
  }
  return m.str();
}

bool write_report(const std::string& dir, const ReportMeta& meta, const Scenario& sc, const Record& rec,
                  const PlatformFloor& floor, const Verdict& v, std::string& error) {
  ::mkdir(dir.c_str(), 0755);
  if (!write_file(dir + "/report.json", report_json(meta, sc, rec, floor, v), error)) return false;
  if (!write_file(dir + "/report.md", report_markdown(meta, rec, floor, v), error)) return false;
  // Estimate errors against truth, per axis, with the published 3 sigma.
  std::vector<Series> es = {{"x err", "#d62728", {}},
                            {"y err", "#2ca02c", {}},
                            {"z err", "#1f77b4", {}},
                            {"+3 sigma z", "#1f77b4", {}, true},
                            {"-3 sigma z", "#1f77b4", {}, true}};
  std::ostringstream csv;
  csv << "t_s,t_read_s,flight_time_s,counter,mode,health,visibility,valid,rate_x,rate_y,rate_z,sigma_x,sigma_y,sigma_z,"
         "truth_x,truth_y,truth_z,sample_t_s\n";
  for (const FwTick& t : rec.ticks) {
    const int si = sample_before(rec, t.t_s);
    const SentSample* s = si >= 0 ? &rec.sent[static_cast<std::size_t>(si)] : nullptr;
    csv << json_number(t.t_s) << ',' << json_number(t.t_read_s) << ',' << (s ? json_number(s->flight_time_s) : "")
        << ',' << int(t.counter) << ',' << int(t.mode) << ',' << t.health << ',' << t.visibility << ',' << t.valid;
    for (double r : t.rate_dps) csv << ',' << json_number(r);
    for (double r : t.sigma_dps) csv << ',' << json_number(r);
    for (int a = 0; a < 3; ++a) csv << ',' << (s ? json_number(s->truth_dps[static_cast<std::size_t>(a)]) : "");
    csv << ',' << (s ? json_number(s->t_s) : "") << '\n';
    if (!s || !t.valid || s->flight_time_s < 0) continue;
    for (std::size_t a = 0; a < 3; ++a) es[a].pts.push_back({s->flight_time_s, t.rate_dps[a] - s->truth_dps[a]});
    es[3].pts.push_back({s->flight_time_s, 3 * t.sigma_dps[2]});
    es[4].pts.push_back({s->flight_time_s, -3 * t.sigma_dps[2]});
  }
  if (!write_file(dir + "/ticks.csv", csv.str(), error)) return false;
  std::ostringstream sv;
  sv << "t_s,flight_time_s,seq,fault,sent,truth_x,truth_y,truth_z,measured_x,measured_y,measured_z\n";
  for (const SentSample& s : rec.sent) {
    sv << json_number(s.t_s) << ',' << json_number(s.flight_time_s) << ',' << int(s.seq) << ',' << to_string(s.fault)
       << ',' << s.sent;
    for (double x : s.truth_dps) sv << ',' << json_number(x);
    for (double x : s.measured_dps) sv << ',' << json_number(x);
    sv << '\n';
  }
  if (!write_file(dir + "/samples.csv", sv.str(), error)) return false;
  if (!write_file(dir + "/errors.svg",
                  svg_plot("estimate - truth (" + meta.scenario_name + ")", "time from lift-off, s", "deg/s", es),
                  error))
    return false;
  Series ps{"period", "#444", {}};
  for (std::size_t i = 1; i < rec.ticks.size(); ++i)
    ps.pts.push_back({rec.ticks[i].t_s, (rec.ticks[i].t_s - rec.ticks[i - 1].t_s) * 1e3});
  return write_file(dir + "/period.svg", svg_plot("firmware tick period", "bench time, s", "ms", {ps}), error);
}

}  // namespace bins::bench
