#include "timeline_plot.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "bins/visibility/frames.hpp"

namespace bins::visibility::tools {

namespace {

const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
constexpr int kColourCount = 10;

// Axis tics for a span: step (s) and strftime format.
void time_tics(double span_s, double& step_s, const char*& fmt) {
  const double h = span_s / 3600.0;
  if (h <= 6) {
    step_s = 1800;
    fmt = "%H:%M";
  } else if (h <= 36) {
    step_s = 7200;
    fmt = "%H:%M";
  } else if (h <= 96) {
    step_s = 6 * 3600.0;
    fmt = "%d %b\\n%H:%M";
  } else if (h <= 240) {
    step_s = 12 * 3600.0;
    fmt = "%d %b\\n%H:%M";
  } else {
    step_s = 86400.0;
    fmt = "%d %b";
  }
}

std::string quote(const std::string& s) {  // gnuplot single-quoted string
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("''") : std::string(1, c);
  return o + "'";
}

std::string dq(const std::string& s) {  // gnuplot double-quoted string; '\n' kept as a line break
  std::string o = "\"";
  for (char c : s) {
    if (c == '\n') o += "\\n";
    else if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else o += c;
  }
  return o + "\"";
}

std::string shq(const std::string& s) {  // POSIX shell single-quoted
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string iso_minutes(double t) {
  char b[25];
  format_iso8601_ms(t, b);
  b[16] = '\0';  // YYYY-MM-DDTHH:MM
  b[10] = ' ';
  return b;
}

// Elevation (deg) of the pair at t; NaN below the horizon or on an SGP4 error.
double elevation_deg(const SatelliteInfo& s, const Station& st, double t) {
  Vec3d r, v;
  if (s.sgp4.propagate((t - s.sgp4.epoch_unix_s()) / 60.0, r, v) != Sgp4Error::kNone)
    return std::numeric_limits<double>::quiet_NaN();
  const double el = elevation_rad(st, teme_to_ecef(r, gmst82(t))) * kDegPerRad;
  return el >= 0.0 ? el : std::numeric_limits<double>::quiet_NaN();
}

void windows_block(std::ostream& g, const TimelineInput& in, double min_width_s) {
  g << "$win << EOD\n";
  char b[160];
  for (std::size_t r = 0; r < in.rows.size(); ++r) {
    for (std::size_t i = 0; i < in.windows->size(); ++i) {
      const Window& w = (*in.windows)[i];
      if (w.sat != in.rows[r].sat || w.station != in.rows[r].station) continue;
      double a = w.aos_s, z = w.los_s;
      if (z - a < min_width_s) {
        const double c = 0.5 * (a + z);
        a = c - 0.5 * min_width_s;
        z = c + 0.5 * min_width_s;
      }
      std::snprintf(b, sizeof b, "%.3f %.3f %zu %d\n", a, z, r, static_cast<int>(w.station % kColourCount) + 1);
      g << b;
    }
  }
  g << "EOD\n";
}

void profile_blocks(std::ostream& g, const TimelineInput& in) {
  const TimelineRow& row = in.rows[static_cast<std::size_t>(in.profile_row)];
  const SatelliteInfo& s = in.con->sat(row.sat);
  const Station& st = (*in.stations)[row.station];
  const double span = in.stop_s - in.start_s;
  const double dt = std::clamp(span / 6000.0, 5.0, 60.0);
  char b[96];
  g << "$el << EOD\n";
  // Times from an integer count: no rounding accumulated over the span.
  const auto steps = static_cast<long>(std::floor(span / dt));
  for (long k = 0; k <= steps; ++k) {
    const double t = in.start_s + static_cast<double>(k) * dt;
    const double e = elevation_deg(s, st, t);
    if (std::isnan(e)) g << "\n";  // a gap between passes
    else {
      std::snprintf(b, sizeof b, "%.3f %.4f\n", t, e);
      g << b;
    }
  }
  g << "EOD\n$peak << EOD\n";
  for (std::size_t i = 0; i < in.windows->size(); ++i) {
    const Window& w = (*in.windows)[i];
    if (w.sat != row.sat || w.station != row.station) continue;
    std::snprintf(b, sizeof b, "%.3f %.4f\n", w.max_el_time_s, w.max_el_deg);
    g << b;
  }
  g << "EOD\n";
}

void row_tics(std::ostream& g, const TimelineInput& in) {
  g << "set ytics (";
  for (std::size_t r = 0; r < in.rows.size(); ++r)
    g << (r ? ", " : "")
      << quote(std::string(in.con->sat(in.rows[r].sat).tle.name) + " @ " + (*in.stations)[in.rows[r].station].name)
      << " " << r;
  g << ") font ',9'\n";
  bool any = false;
  for (const TimelineRow& r : in.rows) any = any || !r.bits.empty();
  if (!any) {
    g << "unset y2tics\n";
    return;
  }
  g << "set y2tics (";
  bool first = true;
  for (std::size_t r = 0; r < in.rows.size(); ++r) {
    if (in.rows[r].bits.empty()) continue;
    g << (first ? "" : ", ") << quote(in.rows[r].bits) << " " << r;
    first = false;
  }
  g << ") font ',9' tc rgb '#444444'\nset y2range [" << static_cast<double>(in.rows.size()) - 0.5 << ":-0.5]\n";
}

std::string script(const TimelineInput& in, const std::string& png) {
  const double span = in.stop_s - in.start_s;
  const int width = 1600;
  const int row_px = in.rows.size() > 40 ? 16 : 24;
  const bool two_line = span > 36 * 3600.0;  // date and time tic labels
  const int axis_px = two_line ? 75 : 55;    // tic labels + "UTC" under a panel
  const int timeline_px = static_cast<int>(in.rows.size()) * row_px + 120 + axis_px;
  const int profile_px = in.profile_row >= 0 ? 320 + axis_px : 0;
  const int height = timeline_px + profile_px;
  const double lm = 0.20, rm = 0.93;
  double step = 0;
  const char* fmt = "";
  time_tics(span, step, fmt);
  std::ostringstream g;
  g << "set terminal pngcairo noenhanced size " << width << "," << height << " font 'Sans,10'\n"
    << "set output " << quote(png) << "\n";
  windows_block(g, in, span / (width * (rm - lm)) * 1.5);  // at least 1.5 px wide
  if (in.profile_row >= 0) profile_blocks(g, in);
  char title[400];
  std::snprintf(title, sizeof title, "Visibility windows %s to %s UTC (%.0f h)\n%s", iso_minutes(in.start_s).c_str(),
                iso_minutes(in.stop_s).c_str(), span / 3600.0, in.subtitle.c_str());
  std::string t = title;
  if (in.rows_not_drawn) t += " (" + std::to_string(in.rows_not_drawn) + " more pairs with windows not drawn)";
  g << "set multiplot title " << dq(t) << " font ',12'\n"
    << "set xdata time\nset timefmt '%s'\nset format x \"" << fmt << "\"\n"
    << "set xrange [" << std::llround(in.start_s) << ":" << std::llround(in.stop_s) << "]\n"
    << "set xtics " << step << " out nomirror\nset mxtics " << (step >= 43200 ? 2 : 4) << "\n"
    << "set lmargin at screen " << lm << "\nset rmargin at screen " << rm << "\n";
  const double bottom = profile_px ? static_cast<double>(profile_px) / height : 0.0;
  g << "set tmargin at screen " << 1.0 - 100.0 / height << "\nset bmargin at screen "
    << bottom + axis_px / static_cast<double>(height) << "\n"
    << "set yrange [" << static_cast<double>(in.rows.size()) - 0.5 << ":-0.5]\nset grid xtics mxtics lc rgb '#dddddd'\n"
    << "set style fill solid 1.0 noborder\n"
    << "set key at screen 0.5, screen " << 1.0 - 62.0 / height << " center top horizontal samplen 1 font ',10'\n"
    << "set xlabel 'UTC'\n";
  row_tics(g, in);
  for (int k = 0; k < kColourCount; ++k) g << "set linetype " << k + 1 << " lc rgb '" << kColours[k] << "'\n";
  g << "plot $win using (($1+$2)/2):3:1:2:($3-0.36):($3+0.36):4 with boxxyerror lc variable notitle";
  for (std::size_t k = 0; k < in.stations->size(); ++k) {
    const Station& st = (*in.stations)[k];
    char lab[96];
    std::snprintf(lab, sizeof lab, "%s (mask %g deg)", st.name, st.mask_deg);
    g << ", NaN with boxes lc " << k % kColourCount + 1 << " title " << quote(lab);
  }
  g << "\n";
  if (in.profile_row >= 0) {
    const TimelineRow& row = in.rows[static_cast<std::size_t>(in.profile_row)];
    const Station& st = (*in.stations)[row.station];
    g << "unset y2tics\nunset ytics\nset ytics 0,15,90 nomirror\nset yrange [0:90]\n"
      << "set key at graph 1, graph 1.01 right bottom horizontal samplen 2 font ',9'\n"
      << "set tmargin at screen " << bottom - 35.0 / height << "\nset bmargin at screen "
      << axis_px / static_cast<double>(height) << "\n"
      << "set ylabel " << dq(std::string(in.con->sat(row.sat).tle.name) + " @ " + st.name + "\nelevation [deg]")
      << "\nset grid ytics\n"
      << "plot $el using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'elevation (SGP4, sampled)', " << st.mask_deg
      << " with lines dt 2 lc rgb '#d62728' title 'mask', $peak using 1:2 with points pt 7 ps 0.6 lc rgb '#000000'"
      << " title 'window maximum (refined)'\n";
  }
  g << "unset multiplot\n";
  return g.str();
}

}  // namespace

std::string write_timeline_png(const TimelineInput& in, const std::string& png) {
  if (in.rows.empty()) return "nothing to draw: no pair has a window in the span";
  char path[] = "/tmp/bins-visibility-XXXXXX.gp";
  const int fd = ::mkstemps(path, 3);
  if (fd < 0) return "cannot create a temporary gnuplot script";
  ::close(fd);
  {
    std::ofstream f(path);
    f << script(in, png);
    if (!f) return std::string("cannot write ") + path;
  }
  const std::string log = std::string(path) + ".log";
  const std::string cmd = "gnuplot " + shq(path) + " 2>" + shq(log);
  // The command is gnuplot on this tool's own script, paths quoted by shq().
  if (std::system(cmd.c_str()) != 0)  // NOLINT(cert-env33-c)
    return std::string("gnuplot failed (script ") + path + ", messages " + log +
           "); is gnuplot installed? (toolchain/setup.sh)";
  std::remove(path);
  std::remove(log.c_str());
  return "";
}

}  // namespace bins::visibility::tools
