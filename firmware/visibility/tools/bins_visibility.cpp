// bins-visibility: AOS/LOS windows of TLE satellites over ground stations
// (json, csv, a table, or a gnuplot timeline), and a Walker-delta TLE
// generator. --config takes the TLE files, stations and flag mapping of a
// firmware config. Host tool (allocates; CLI11 behind bins_cli); the
// computation is the firmware's heap-free visibility module.
#include "cli.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bins/config/config_loader.hpp"
#include "bins/visibility/constellation.hpp"
#include "bins/visibility/schedule.hpp"
#include "timeline_plot.hpp"

namespace bv = bins::visibility;

namespace {

int fail(const std::string& msg) {
  std::cerr << "bins-visibility: error: " << msg << "\n";
  return 2;
}

std::string iso(double t) {
  char b[25];
  bv::format_iso8601_ms(t, b);
  return b;
}

std::string json_escape(const char* s) {
  std::string o;
  for (; *s; ++s) {
    if (*s == '"' || *s == '\\') {
      o += '\\';
      o += *s;
    } else if (static_cast<unsigned char>(*s) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", *s);
      o += b;
    } else o += *s;
  }
  return o;
}

bool parse_station(const std::string& spec, double mask, bv::Station& st, std::string& err) {
  std::vector<std::string> f;
  std::stringstream ss(spec);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  if (f.size() != 4) {
    err = "--station '" + spec + "': expected NAME,LAT_DEG,LON_DEG,ALT_M";
    return false;
  }
  double v[3];
  for (int i = 0; i < 3; ++i) {
    try {
      std::size_t used = 0;
      v[i] = std::stod(f[static_cast<std::size_t>(i) + 1], &used);
      if (used != f[static_cast<std::size_t>(i) + 1].size()) throw std::invalid_argument("x");
    } catch (...) {
      err = "--station '" + spec + "': '" + f[static_cast<std::size_t>(i) + 1] + "' is not a number";
      return false;
    }
  }
  const bv::StationError e = bv::make_station(f[0].c_str(), v[0], v[1], v[2], mask, st);
  if (e != bv::StationError::kOk) {
    err = "--station '" + spec + "': " + bv::to_string(e);
    return false;
  }
  return true;
}

// Static storage: the module's containers are large fixed-capacity arrays.
bv::Constellation g_con;
bv::WindowList g_windows;
bv::Scheduler g_sched;
bv::Tle g_tles[bv::kMaxSatellites];

int run_walker(unsigned total, unsigned planes, unsigned phasing, double alt, double inc, const std::string& epoch,
               const std::string& out) {
  bv::WalkerParams p;
  p.total = total;
  p.planes = planes;
  p.phasing = phasing;
  p.altitude_km = alt;
  p.inclination_deg = inc;
  if (!bv::parse_iso8601(epoch.c_str(), p.epoch_unix_s))
    return fail("--epoch '" + epoch + "': expected ISO 8601 UTC, e.g. 2026-12-14T00:00:00Z (years 1957..2056)");
  const bv::WalkerError e = bv::walker_delta(p, g_tles, bv::kMaxSatellites);
  if (e != bv::WalkerError::kOk) return fail(std::string("walker: ") + bv::to_string(e));
  std::ofstream f(out);
  if (!f) return fail("cannot write '" + out + "'");
  for (unsigned i = 0; i < total; ++i) {
    char l1[70], l2[70];
    if (!bv::format_tle(g_tles[i], l1, l2)) return fail("walker: element set cannot be written as a TLE");
    f << g_tles[i].name << "\n" << l1 << "\n" << l2 << "\n";
  }
  f.close();
  if (!f) return fail("write to '" + out + "' failed");
  return 0;
}

// A (satellite, station) pair the config maps onto flag bits.
struct Mapping {
  std::string sat, station;
  std::uint32_t bit = 0;
};

struct Inputs {
  std::vector<std::string> tles;
  std::vector<bv::Station> stations;
  std::vector<Mapping> flags;
};

// [visibility] of a firmware config: TLE files (relative to the config), stations with their masks, mapping.
bool from_config(const std::string& path, Inputs& in, std::string& err) {
  bins::Params params;
  const bins::ConfigResult r = bins::load_config_file(path, params);
  if (!r.ok) {
    err = r.error;
    return false;
  }
  const auto& v = params.visibility;
  if (v.stations.empty()) {
    err = path + ": no [[visibility.station]]";
    return false;
  }
  in.tles.insert(in.tles.begin(), v.tle_files.begin(), v.tle_files.end());
  for (const auto& s : v.stations) {
    bv::Station st;
    const bv::StationError e = bv::make_station(s.name.c_str(), s.lat_deg, s.lon_deg, s.alt_m, s.mask_deg, st);
    if (e != bv::StationError::kOk) {
      err = path + ": station '" + s.name + "': " + bv::to_string(e);
      return false;
    }
    in.stations.push_back(st);
  }
  for (const auto& f : v.flags) in.flags.push_back({f.satellite, f.station, f.bit});
  return true;
}

bool load_tles(const std::vector<std::string>& files, std::string& err) {
  for (const std::string& path : files) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
      err = "cannot read TLE file '" + path + "'";
      return false;
    }
    std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::size_t n = 0;
    const std::size_t room = bv::kMaxSatellites - g_con.size();
    const bv::TleParseError pe = bv::parse_tle_buffer(data.data(), data.size(), g_tles, room, n);
    if (pe.code != bv::TleError::kOk) {
      std::ostringstream m;
      m << path << ":" << pe.text_line << ": TLE line " << int(pe.line) << ", field '" << pe.field
        << "': " << bv::to_string(pe.code);
      if (std::string(pe.field) == "count") m << " (at most " << bv::kMaxSatellites << " satellites)";
      err = m.str();
      return false;
    }
    if (n == 0) {
      err = "'" + path + "' holds no TLE";
      return false;
    }
    for (std::size_t i = 0; i < n; ++i) {
      bv::Sgp4Error se{};
      const bv::AddStatus a = g_con.add(g_tles[i], se);
      if (a == bv::AddStatus::kDuplicateName) {
        err = path + ": duplicate satellite name '" + g_tles[i].name + "'";
        return false;
      }
      if (a == bv::AddStatus::kFull) {
        err = "more than 256 satellites";
        return false;
      }
      if (a == bv::AddStatus::kSgp4) {
        err = path + ": satellite '" + g_tles[i].name + "': SGP4 rejects the elements at epoch: " + bv::to_string(se);
        return false;
      }
    }
  }
  return true;
}

// (sat, station) -> "bit 3" / "bits 3,7" for the mapped pairs; unknown satellites warned and skipped.
std::map<std::pair<std::size_t, std::size_t>, std::string> resolve(const Inputs& in) {
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::uint32_t>> bits;
  for (const Mapping& m : in.flags) {
    std::size_t s = 0, k = 0;
    while (s < g_con.size() && m.sat != g_con.sat(s).tle.name) ++s;
    while (k < in.stations.size() && m.station != in.stations[k].name) ++k;
    if (s == g_con.size() || k == in.stations.size()) {
      std::cerr << "bins-visibility: warning: flag bit " << m.bit << ": satellite '" << m.sat << "' or station '"
                << m.station << "' not loaded\n";
      continue;
    }
    bits[{s, k}].push_back(m.bit);
  }
  std::map<std::pair<std::size_t, std::size_t>, std::string> out;
  for (auto& [pair, b] : bits) {
    std::sort(b.begin(), b.end());
    std::string t = b.size() > 1 ? "bits " : "bit ";
    for (std::size_t i = 0; i < b.size(); ++i) t += (i ? "," : "") + std::to_string(b[i]);
    out[pair] = t;
  }
  return out;
}

// Keeps the windows of the mapped pairs only (what the firmware schedules).
void keep_mapped(const std::map<std::pair<std::size_t, std::size_t>, std::string>& mapped) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < g_windows.size(); ++i)
    if (mapped.count({g_windows[i].sat, g_windows[i].station}) != 0) g_windows[n++] = g_windows[i];
  g_windows.truncate(n);
}

int write_png(const std::string& out, double t0, double t1, const std::vector<bv::Station>& st,
              const std::map<std::pair<std::size_t, std::size_t>, std::string>& mapped, const std::string& profile,
              const std::string& subtitle) {
  bv::tools::TimelineInput in;
  in.start_s = t0;
  in.stop_s = t1;
  in.con = &g_con;
  in.stations = &st;
  in.windows = &g_windows;
  in.subtitle = subtitle;
  std::vector<bv::tools::TimelineRow> rows;
  if (!mapped.empty()) {
    for (const auto& [pair, bits] : mapped) rows.push_back({pair.first, pair.second, bits});
  } else {
    std::set<std::pair<std::size_t, std::size_t>> seen;
    for (std::size_t i = 0; i < g_windows.size(); ++i) seen.insert({g_windows[i].sat, g_windows[i].station});
    for (const auto& p : seen) rows.push_back({p.first, p.second, ""});
  }
  // Station-major, then satellite order: one station's rows together.
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a.station != b.station ? a.station < b.station : a.sat < b.sat;
  });
  constexpr std::size_t kMaxRows = 64;
  if (rows.size() > kMaxRows) {
    in.rows_not_drawn = rows.size() - kMaxRows;
    rows.resize(kMaxRows);
  }
  in.rows = rows;
  if (!profile.empty()) {
    const std::size_t comma = profile.rfind(',');
    const std::string sat = profile.substr(0, comma), stn = comma == std::string::npos ? "" : profile.substr(comma + 1);
    for (std::size_t r = 0; r < in.rows.size(); ++r)
      if (sat == g_con.sat(in.rows[r].sat).tle.name && stn == st[in.rows[r].station].name)
        in.profile_row = static_cast<int>(r);
    if (in.profile_row < 0) return fail("--elevation '" + profile + "': no such drawn pair (SATELLITE,STATION)");
  }
  const std::string e = bv::tools::write_timeline_png(in, out);
  return e.empty() ? 0 : fail(e);
}

}  // namespace

int main(int argc, char** argv) {
  bins::cli::App app{"Ground-station visibility windows from TLEs (SGP4, WGS-72, TEME->ECEF by GMST82, UT1=UTC)"};
  app.require_subcommand(0, 1);
  std::vector<std::string> tles, stations;
  double mask = 0.0, duration_h = 0.0;
  std::string start, method = "fast", format = "json", out, config, profile;
  app.add_option("--config", config,
                 "firmware TOML: its [visibility] TLE files, stations (and masks) and flag mapping");
  app.add_option("--tle", tles, "TLE file (two- or three-line), repeatable");
  app.add_option("--station", stations, "NAME,LAT_DEG,LON_DEG,ALT_M (WGS-84), repeatable");
  app.add_option("--min-elevation", mask, "elevation mask of the --station stations, deg [-5, 89]");
  app.add_option("--start", start, "span start, ISO 8601 UTC, or 'now'");
  app.add_option("--duration-h", duration_h, "span length, hours (0, 744]");
  app.add_option("--method", method, "fast|scan").one_of({"fast", "scan"});
  app.add_option("--format", format, "json|csv|table|png (png: gnuplot timeline, needs --out)")
      .one_of({"json", "csv", "table", "png"});
  app.add_option("--out", out, "output file (default stdout)");
  app.add_option("--elevation", profile, "png: elevation profile of one pair, SATELLITE,STATION");
  bool stats = false, all_pairs = false;
  app.add_flag("--stats", stats, "print work counters to stderr");
  app.add_flag("--all-pairs", all_pairs, "with --config: every satellite x station, not only the mapped pairs");

  auto& walker = app.add_subcommand("walker", "write a Walker-delta constellation as TLEs");
  unsigned total = 0, planes = 0, phasing = 0;
  double alt = 0, inc = 0;
  std::string epoch, export_tle;
  walker.add_option("--total", total, "T: number of satellites").required();
  walker.add_option("--planes", planes, "P: number of planes").required();
  walker.add_option("--phasing", phasing, "F: phasing factor [0, P-1]").required();
  walker.add_option("--altitude-km", alt, "circular altitude, km").required();
  walker.add_option("--inclination-deg", inc, "inclination, deg").required();
  walker.add_option("--epoch", epoch, "epoch, ISO 8601 UTC").required();
  walker.add_option("--export-tle", export_tle, "output TLE file").required();

  if (const auto rc = app.parse(argc, argv)) return *rc;
  if (walker.parsed()) return run_walker(total, planes, phasing, alt, inc, epoch, export_tle);

  Inputs in;
  std::string err;
  if (!config.empty() && !from_config(config, in, err)) return fail(err);
  in.tles.insert(in.tles.end(), tles.begin(), tles.end());
  if (in.tles.empty()) return fail("at least one --tle FILE (or --config) is required");
  if (in.stations.empty() && stations.empty()) return fail("at least one --station (or --config) is required");
  if (start.empty()) return fail("--start is required");
  if (!stations.empty() && app.count("--min-elevation") == 0) return fail("--min-elevation is required");
  if (app.count("--duration-h") == 0) return fail("--duration-h is required");
  if (!(duration_h > 0.0) || duration_h > bv::kMaxSpanS / 3600.0) return fail("--duration-h must be in (0, 744] hours");
  if (format == "png" && out.empty()) return fail("--format png needs --out FILE.png");
  double t0 = 0;
  if (start == "now") t0 = static_cast<double>(std::time(nullptr));
  else if (!bv::parse_iso8601(start.c_str(), t0))
    return fail("--start '" + start +
                "': expected ISO 8601 UTC, e.g. 2026-12-14T00:00:00Z (years 1957..2056), or 'now'");
  const double t1 = t0 + duration_h * 3600.0;

  for (const std::string& spec : stations) {
    bv::Station s;
    if (!parse_station(spec, mask, s, err)) return fail(err);
    in.stations.push_back(s);
  }
  if (in.stations.size() > bv::kMaxStations) return fail("more than 16 stations");
  std::set<std::string> st_names;
  for (const bv::Station& s : in.stations)
    if (!st_names.insert(s.name).second) return fail(std::string("duplicate station name '") + s.name + "'");
  const std::vector<bv::Station>& st = in.stations;

  if (!load_tles(in.tles, err)) return fail(err);
  g_con.group();
  if (g_sched.bind(&g_con, st.data(), st.size()) != bv::ScheduleStatus::kOk) return fail("no input");

  // Wall and process CPU time: on a shared machine the CPU time is the steadier measure.
  timespec c0{}, c1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
  const auto w0 = std::chrono::steady_clock::now();
  const bv::ScheduleStatus s = method == "fast" ? g_sched.fast(t0, t1, g_windows) : g_sched.scan(t0, t1, g_windows);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
  const double cpu = static_cast<double>(c1.tv_sec - c0.tv_sec) + 1e-9 * static_cast<double>(c1.tv_nsec - c0.tv_nsec);
  if (s == bv::ScheduleStatus::kSgp4Error) {
    const auto& f = g_sched.fault();
    return fail(std::string("satellite '") + g_con.sat(f.sat).tle.name + "' cannot be propagated at " + iso(f.t_s) +
                ": " + bv::to_string(f.error) + " (decayed or invalid inside the span)");
  }
  if (s != bv::ScheduleStatus::kOk) return fail(std::string("schedule: ") + bv::to_string(s));
  if (g_sched.counters().margin_violations != 0)
    std::cerr << "bins-visibility: warning: " << g_sched.counters().margin_violations
              << " pruning-bound violations (report this case)\n";

  if (stats) {
    const auto& k = g_sched.counters();
    std::cerr << "propagations " << k.propagations << " plane_evaluations " << k.plane_evaluations
              << " root_refinements " << k.root_refinements << " max_refinements " << k.max_refinements
              << " margin_violations " << k.margin_violations << " windows " << g_windows.size() << " wall_s " << wall
              << " cpu_s " << cpu << "\n";
  }
  const auto mapped = resolve(in);
  if (!mapped.empty() && !all_pairs) keep_mapped(mapped);
  if (format == "png") {
    char sub[200];
    std::snprintf(sub, sizeof sub, "%zu satellites x %zu stations, %s method, %zu windows%s", g_con.size(), st.size(),
                  method.c_str(), g_windows.size(),
                  mapped.empty() || all_pairs ? "" : "; rows: the pairs mapped onto flag bits (right)");
    return write_png(out, t0, t1, st, all_pairs ? decltype(mapped){} : mapped, profile, sub);
  }
  std::ofstream fo;
  if (!out.empty()) {
    fo.open(out);
    if (!fo) return fail("cannot write '" + out + "'");
  }
  std::ostream& o = out.empty() ? std::cout : fo;
  const auto& c = g_sched.counters();
  char buf[512];
  if (format == "json") {
    o << "{\"schema\": \"bins-visibility/1\", \"start\": \"" << iso(t0) << "\", \"stop\": \"" << iso(t1)
      << "\", \"method\": \"" << method << "\", \"propagations\": " << c.propagations << ", \"wall_time_s\": " << wall
      << ", \"cpu_time_s\": " << cpu << ", \"windows\": [";
    for (std::size_t i = 0; i < g_windows.size(); ++i) {
      const bv::Window& w = g_windows[i];
      std::snprintf(buf, sizeof buf,
                    "%s\n {\"sat\": \"%s\", \"station\": \"%s\", \"aos\": \"%s\", \"los\": \"%s\", "
                    "\"max_el_deg\": %.4f, \"max_el_time\": \"%s\", \"aos_clipped\": %s, \"los_clipped\": %s}",
                    i ? "," : "", json_escape(g_con.sat(w.sat).tle.name).c_str(),
                    json_escape(st[w.station].name).c_str(), iso(w.aos_s).c_str(), iso(w.los_s).c_str(), w.max_el_deg,
                    iso(w.max_el_time_s).c_str(), w.aos_clipped ? "true" : "false", w.los_clipped ? "true" : "false");
      o << buf;
    }
    o << "]}\n";
  } else if (format == "csv") {
    o << "sat,station,aos,los,max_el_deg,max_el_time,aos_clipped,los_clipped\n";
    for (std::size_t i = 0; i < g_windows.size(); ++i) {
      const bv::Window& w = g_windows[i];
      std::snprintf(buf, sizeof buf, "\"%s\",\"%s\",%s,%s,%.4f,%s,%d,%d\n", g_con.sat(w.sat).tle.name,
                    st[w.station].name, iso(w.aos_s).c_str(), iso(w.los_s).c_str(), w.max_el_deg,
                    iso(w.max_el_time_s).c_str(), w.aos_clipped ? 1 : 0, w.los_clipped ? 1 : 0);
      o << buf;
    }
  } else {
    std::snprintf(buf, sizeof buf, "%-24s %-16s %-24s %-24s %8s  %-4s %s\n", "SAT", "STATION", "AOS", "LOS", "MAX_EL",
                  "CLIP", mapped.empty() ? "" : "FLAG");
    o << buf;
    for (std::size_t i = 0; i < g_windows.size(); ++i) {
      const bv::Window& w = g_windows[i];
      const auto m = mapped.find({w.sat, w.station});
      std::snprintf(buf, sizeof buf, "%-24s %-16s %-24s %-24s %8.3f  %s%s   %s\n", g_con.sat(w.sat).tle.name,
                    st[w.station].name, iso(w.aos_s).c_str(), iso(w.los_s).c_str(), w.max_el_deg,
                    w.aos_clipped ? "A" : "-", w.los_clipped ? "L" : "-", m == mapped.end() ? "" : m->second.c_str());
      o << buf;
    }
    std::snprintf(buf, sizeof buf, "# %zu windows%s, method %s, %llu propagations for all %zu x %zu pairs, %.3f s\n",
                  g_windows.size(), mapped.empty() || all_pairs ? "" : " of the mapped pairs", method.c_str(),
                  static_cast<unsigned long long>(c.propagations), g_con.size(), st.size(), wall);
    o << buf;
  }
  if (!out.empty()) {
    fo.close();
    if (!fo) return fail("write to '" + out + "' failed");
  }
  return 0;
}
