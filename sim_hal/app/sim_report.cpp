#include "sim_report.hpp"
#include "bins/sim/text_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace bins::sim {

namespace fs = std::filesystem;

double paper_band_dps(std::size_t stage) {
  constexpr double kBands[] = {0.083, 0.066, 0.056};
  return stage < 3 ? kBands[stage] : kNan;
}

namespace {
std::string vec(const std::array<double, 3>& v) {
  return "[" + json_number(v[0]) + ", " + json_number(v[1]) + ", " + json_number(v[2]) + "]";
}
std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_number(v[i]);
  return s + "]";
}
std::array<double, 3> per_axis(const StageStats& s, bool settled, bool p99) {
  std::array<double, 3> o{};
  for (std::size_t a = 0; a < 3; ++a) {
    const AbsErrorHistogram& h = settled ? s.axis[a].settled : s.axis[a].all;
    o[a] = p99 ? h.percentile(0.99) : h.max;
  }
  return o;
}
bool write_atomic(const fs::path& path, const std::string& text, std::string& err) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.flush();
    if (!f) {
      err = "cannot write " + tmp.string();
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    err = "cannot rename " + tmp.string() + ": " + ec.message();
    return false;
  }
  return true;
}
std::string fmt17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}  // namespace

void print_table(std::ostream& os, const McResult& r, const ReportInfo& info, const Params& p) {
  (void)p;
  char line[256];
  std::snprintf(line, sizeof line, "bins-sim: profile %s, filter %s, %u run(s), seed %llu, %.1f s wall\n",
                info.profile.c_str(), info.filter.c_str(), info.runs, static_cast<unsigned long long>(info.seed),
                r.wall_time_s);
  os << line;
  os << "|eps| in deg/s; settled = excluding the first 2 s after each stage start\n";
  os << "stage  t_s          axis   max      p99      settled_max  settled_p99  paper_band\n";
  for (std::size_t s = 0; s < r.stages.size(); ++s) {
    const StageStats& st = r.stages[s];
    for (std::size_t a = 0; a < 3; ++a) {
      std::snprintf(
          line, sizeof line, "%-6d %-12s %-6c %-8.4f %-8.4f %-12.4f %-12.4f %s\n", st.stage,
          a == 0 ? (std::to_string(static_cast<int>(st.t_start_s)) + "-" + std::to_string(static_cast<int>(st.t_end_s)))
                       .c_str()
                 : "",
          "xyz"[a], st.axis[a].all.max, st.axis[a].all.percentile(0.99), st.axis[a].settled.max,
          st.axis[a].settled.percentile(0.99), a == 0 ? json_number(paper_band_dps(s)).c_str() : "");
      os << line;
    }
  }
  std::snprintf(line, sizeof line,
                "NEES mean %.3f (95%% band %.3f..%.3f), ticks %llu, overruns %llu, slips %llu, rejected %llu (gate "
                "%llu), outliers injected %llu\n",
                r.nees_mean, r.nees_band95[0], r.nees_band95[1], static_cast<unsigned long long>(r.ticks),
                static_cast<unsigned long long>(r.overruns), static_cast<unsigned long long>(r.slips),
                static_cast<unsigned long long>(r.rejected), static_cast<unsigned long long>(r.rejected_gate),
                static_cast<unsigned long long>(r.outliers_injected));
  os << line;
  for (const DetectionStats& d : r.detection) {
    if (d.delays_s.empty() && d.missed == 0) continue;
    double mx = 0, sum = 0;
    for (double v : d.delays_s) {
      mx = std::max(mx, v);
      sum += v;
    }
    std::snprintf(line, sizeof line,
                  "staging %d: filter reacted in %zu run(s), delay mean %.3f s max %.3f s, no reaction in %u\n",
                  d.event, d.delays_s.size(), d.delays_s.empty() ? kNan : sum / static_cast<double>(d.delays_s.size()),
                  mx, d.missed);
    os << line;
  }
  const FlightStats& f = r.flight;
  std::snprintf(
      line, sizeof line,
      "whole flight (every sample, all axes): RMS %.4f p99 %.4f max %.4f deg/s; NEES %.2f (x %.2f y %.2f z %.2f, "
      "1 dof); manoeuvre entries %llu, runs DEGRADED in flight %u\n",
      f.rms_dps(), f.abs_all.percentile(0.99), f.abs_all.max, f.nees_mean(), f.nees_axis_mean(0), f.nees_axis_mean(1),
      f.nees_axis_mean(2), static_cast<unsigned long long>(r.manoeuvre_entries), r.runs_degraded_in_flight);
  os << line;
  std::snprintf(
      line, sizeof line, "heap allocations after init: %s\n",
      info.alloc_counted ? std::to_string(r.heap_allocations_after_init).c_str() : "not counted (sanitizer build)");
  os << line;
}

std::string summary_json(const McResult& r, const ReportInfo& info, const Params& p) {
  (void)p;
  std::ostringstream j;
  j << "{\"schema\": \"bins-sim-summary/1\", \"profile\": \"" << info.profile << "\", \"filter\": \"" << info.filter
    << "\",\n \"runs\": " << info.runs << ", \"seed\": " << info.seed
    << ", \"period_s\": " << json_number(info.period_s) << ",\n \"stages\": [";
  for (std::size_t s = 0; s < r.stages.size(); ++s) {
    const StageStats& st = r.stages[s];
    j << (s ? ",\n  " : "\n  ") << "{\"stage\": " << st.stage << ", \"t_start_s\": " << json_number(st.t_start_s)
      << ", \"t_end_s\": " << json_number(st.t_end_s) << ", \"max_abs_error_dps\": " << vec(per_axis(st, false, false))
      << ", \"p99_abs_error_dps\": " << vec(per_axis(st, false, true))
      << ", \"settled_max_abs_error_dps\": " << vec(per_axis(st, true, false))
      << ", \"settled_p99_abs_error_dps\": " << vec(per_axis(st, true, true))
      << ", \"paper_band_dps\": " << json_number(paper_band_dps(s))
      << ", \"nees_mean\": " << json_number(st.nees_n ? st.nees_sum / static_cast<double>(st.nees_n) : kNan) << "}";
  }
  j << "],\n \"nees\": {\"mean\": " << json_number(r.nees_mean) << ", \"band95\": [" << json_number(r.nees_band95[0])
    << ", " << json_number(r.nees_band95[1]) << "]},\n";
  const FlightStats& f = r.flight;
  j << " \"flight\": {\"rms_dps\": " << json_number(f.rms_dps())
    << ", \"rms_axis_dps\": " << vec({f.rms_axis_dps(0), f.rms_axis_dps(1), f.rms_axis_dps(2)})
    << ", \"p99_abs_error_dps\": " << json_number(f.abs_all.percentile(0.99))
    << ", \"max_abs_error_dps\": " << json_number(f.abs_all.max) << ", \"nees_mean\": " << json_number(f.nees_mean())
    << ", \"nees_axis_mean\": " << vec({f.nees_axis_mean(0), f.nees_axis_mean(1), f.nees_axis_mean(2)})
    << ", \"samples\": " << f.n << "},\n";
  j << " \"manoeuvre_entries\": " << r.manoeuvre_entries << ", \"reopenings\": " << r.reopenings
    << ", \"covariance_repairs\": " << r.covariance_repairs
    << ", \"runs_degraded_in_flight\": " << r.runs_degraded_in_flight << ",\n";
  j << " \"detection\": [";
  for (std::size_t e = 0; e < r.detection.size(); ++e) {
    const DetectionStats& d = r.detection[e];
    double mx = 0, sum = 0;
    for (double v : d.delays_s) {
      mx = std::max(mx, v);
      sum += v;
    }
    j << (e ? ", " : "") << "{\"event_stage\": " << d.event + 1 << ", \"reacted_runs\": " << d.delays_s.size()
      << ", \"missed_runs\": " << d.missed
      << ", \"delay_mean_s\": " << json_number(d.delays_s.empty() ? kNan : sum / static_cast<double>(d.delays_s.size()))
      << ", \"delay_max_s\": " << json_number(d.delays_s.empty() ? kNan : mx) << "}";
  }
  j << "],\n \"ticks\": " << r.ticks << ", \"overruns\": " << r.overruns << ", \"slips\": " << r.slips
    << ", \"rejected_samples\": " << r.rejected << ", \"rejected_gate\": " << r.rejected_gate
    << ", \"outliers_injected\": " << r.outliers_injected << ", \"samples_dropped\": " << r.samples_dropped
    << ", \"outliers_accepted\": " << r.outliers_accepted << ", \"good_samples_rejected\": " << r.good_samples_rejected
    << ", \"degraded_entries\": " << r.degraded_entries << ",\n \"heap_allocations_after_init\": "
    << (info.alloc_counted ? std::to_string(r.heap_allocations_after_init) : std::string("null"))
    << ",\n \"first_degraded_s\": " << list(r.first_degraded_s)
    << ",\n \"first_recovered_s\": " << list(r.first_recovered_s)
    << ",\n \"wall_time_s\": " << json_number(r.wall_time_s) << "}\n";
  return j.str();
}

std::string write_outputs(const std::string& dir, const McResult& r, const ReportInfo& info, const Params& p,
                          bool plot) {
  std::string err;
  const fs::path d(dir);
  if (!write_atomic(d / "summary.json", summary_json(r, info, p), err)) return err;
  if (!r.run0.empty()) {
    std::string csv;
    csv.reserve(r.run0.size() * 260);
    csv +=
        "t_s,flight_time_s,truth_x_dps,truth_y_dps,truth_z_dps,est_x_dps,est_y_dps,est_z_dps,"
        "sigma_x_dps,sigma_y_dps,sigma_z_dps,mode,health,nees,nees_1s\n";
    // nees_1s: the NEES averaged over the last second (25 samples at 25 Hz),
    // what the plot shows (one sample's NEES is a chi-square(3) draw).
    const std::size_t win = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(1.0 / info.period_s)));
    double wsum = 0.0;
    std::size_t wn = 0;
    for (std::size_t i = 0; i < r.run0.size(); ++i) {
      const Run0Row& row = r.run0[i];
      if (std::isfinite(row.nees)) {
        wsum += row.nees;
        ++wn;
      }
      if (i >= win && std::isfinite(r.run0[i - win].nees)) {
        wsum -= r.run0[i - win].nees;
        --wn;
      }
      csv += fmt17(row.t_s) + "," + fmt17(row.flight_time_s);
      for (int a = 0; a < 3; ++a) csv += "," + fmt17(row.truth[a]);
      for (int a = 0; a < 3; ++a) csv += "," + fmt17(row.est[a]);
      for (int a = 0; a < 3; ++a) csv += "," + fmt17(row.sigma[a]);
      csv += "," + std::to_string(row.mode) + "," + std::to_string(row.health) + "," + fmt17(row.nees) + "," +
             fmt17(wn > 0 ? wsum / static_cast<double>(wn) : kNan) + "\n";
    }
    if (!write_atomic(d / "errors.csv", csv, err)) return err;
  }
  if (!r.run0_samples.empty()) {
    std::string csv = "t_s,gx_dps,gy_dps,gz_dps\n";
    for (const hal::GyroSample& s : r.run0_samples) {
      csv += fmt17(static_cast<double>(s.t_ns) / 1e9) + "," + fmt17(s.rate_dps[0]) + "," + fmt17(s.rate_dps[1]) + "," +
             fmt17(s.rate_dps[2]) + "\n";
    }
    if (!write_atomic(d / "gyro.csv", csv, err)) return err;
  }
  if (!r.run0_truth.empty()) {
    // One row per delivered sample: the truth the estimate is judged on, the
    // [program] rate the firmware knows, and the sensor model's output (before
    // any injected outlier).
    std::string csv;
    csv.reserve(r.run0_truth.size() * 420);
    csv +=
        "t_s,flight_time_s,truth_x_dps,truth_y_dps,truth_z_dps,nominal_x_dps,nominal_y_dps,nominal_z_dps,"
        "measured_x_dps,measured_y_dps,measured_z_dps\n";
    for (const GyroTruthSample& s : r.run0_truth) {
      csv += fmt17(s.t_s) + "," + fmt17(s.flight_time_s);
      for (const Vec3* v : {&s.truth_dps, &s.nominal_dps, &s.measured_dps}) {
        for (int a = 0; a < 3; ++a) csv += "," + fmt17((*v)[a]);
      }
      csv += "\n";
    }
    if (!write_atomic(d / "truth.csv", csv, err)) return err;
  }
  if (plot && !r.run0.empty()) {
    std::ostringstream g;
    const fs::path png = d / "errors.png";
    const fs::path csvp = d / "errors.csv";
    g << "set terminal pngcairo size 1200,900 font ',10'\nset output '" << png.string() << "'\n"
      << "set datafile separator ','\nset key top right\nset grid\nset multiplot layout 3,1 title '"
      << "Estimation error, run 0 (" << info.filter << " filter), with +-3 sigma'\n";
    const char* ax[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const int e = 6 + a, t = 3 + a, sg = 9 + a;
      g << "set ylabel 'eps_" << ax[a] << " [deg/s]'\n"
        << (a == 2 ? "set xlabel 'flight time [s]'\n" : "unset xlabel\n") << "set xrange [0:" << p.program.end_s
        << "]\n"
        << "plot '" << csvp.string() << "' every ::1 using 2:($2>=0 ? $" << e << "-$" << t
        << " : NaN) with lines lw 1 lc rgb '#1f77b4' title 'eps', "
        << "'' every ::1 using 2:($2>=0 ? 3*$" << sg << " : NaN) with lines lc rgb '#d62728' dt 2 title '+3 sigma', "
        << "'' every ::1 using 2:($2>=0 ? -3*$" << sg << " : NaN) with lines lc rgb '#d62728' dt 2 notitle\n";
    }
    g << "unset multiplot\n";
    // The rates themselves: truth, estimate and its +-3 sigma band per axis,
    // and the NEES over time against its honest range.
    const fs::path rpng = d / "rates.png";
    g << "set output '" << rpng.string() << "'\nset multiplot layout 4,1 title '"
      << "Run 0 (" << info.profile << " truth, " << info.filter << " filter): rate, estimate +-3 sigma, NEES'\n"
      << "set xrange [0:" << p.program.end_s << "]\nunset xlabel\n";
    for (int a = 0; a < 3; ++a) {
      const int e = 6 + a, t = 3 + a, sg = 9 + a;
      g << "set ylabel 'w_" << ax[a] << " [deg/s]'\nset yrange [*:*]\nunset logscale y\n"
        << "plot '" << csvp.string() << "' every ::1 using 2:($2>=0 ? $" << e << "-3*$" << sg << " : NaN):($" << e
        << "+3*$" << sg << ") with filledcurves lc rgb '#ffcccc' title 'estimate +-3 sigma', "
        << "'' every ::1 using 2:($2>=0 ? $" << t << " : NaN) with lines lw 1 lc rgb 'black' title 'truth', "
        << "'' every ::1 using 2:($2>=0 ? $" << e << " : NaN) with lines lw 1 lc rgb '#1f77b4' title 'estimate'\n";
    }
    g << "set ylabel 'NEES (3 dof, 1 s mean)'\nset xlabel 'flight time [s]'\nset logscale y\nset yrange [0.1:*]\n"
      << "plot '" << csvp.string()
      << "' every ::1 using 2:($2>=0 ? $15 : NaN) with lines lc rgb '#1f77b4' title 'NEES', "
      << "1.5 with lines dt 2 lc rgb '#2ca02c' title 'honest range 1.5-6', 6 with lines dt 2 lc rgb '#2ca02c' notitle, "
      << "3 with lines lc rgb 'gray' title 'expected 3'\n";
    g << "unset multiplot\n";
    const fs::path gp = d / "errors.gp";
    if (!write_atomic(gp, g.str(), err)) return err;
    const std::string cmd = "gnuplot '" + gp.string() + "' 2>'" + (d / "gnuplot.log").string() + "'";
    if (std::system(cmd.c_str()) != 0) {
      return "gnuplot failed (see " + (d / "gnuplot.log").string() + "); is gnuplot installed? (toolchain/setup.sh)";
    }
  }
  return "";
}

}  // namespace bins::sim
