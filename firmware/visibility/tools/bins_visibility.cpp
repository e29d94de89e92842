// bins-visibility: AOS/LOS windows of TLE satellites over ground stations, and
// a Walker-delta TLE generator. Host tool (allocates, uses exceptions via
// CLI11); the computation is the firmware's heap-free visibility module.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bins/visibility/constellation.hpp"
#include "bins/visibility/schedule.hpp"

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
    if (*s == '"' || *s == '\\') { o += '\\'; o += *s; }
    else if (static_cast<unsigned char>(*s) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", *s); o += b; }
    else o += *s;
  }
  return o;
}

bool parse_station(const std::string& spec, double mask, bv::Station& st, std::string& err) {
  std::vector<std::string> f;
  std::stringstream ss(spec);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  if (f.size() != 4) { err = "--station '" + spec + "': expected NAME,LAT_DEG,LON_DEG,ALT_M"; return false; }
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
  if (e != bv::StationError::kOk) { err = "--station '" + spec + "': " + bv::to_string(e); return false; }
  return true;
}

// Static storage: the module's containers are large fixed-capacity arrays.
bv::Constellation g_con;
bv::WindowList g_windows;
bv::Scheduler g_sched;
bv::Tle g_tles[bv::kMaxSatellites];

int run_walker(unsigned total, unsigned planes, unsigned phasing, double alt, double inc,
               const std::string& epoch, const std::string& out) {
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ground-station visibility windows from TLEs (SGP4, WGS-72, TEME->ECEF by GMST82, UT1=UTC)"};
  app.require_subcommand(0, 1);
  std::vector<std::string> tles, stations;
  double mask = 0.0, duration_h = 0.0;
  std::string start, method = "fast", format = "json", out;
  app.add_option("--tle", tles, "TLE file (two- or three-line), repeatable");
  app.add_option("--station", stations, "NAME,LAT_DEG,LON_DEG,ALT_M (WGS-84), repeatable");
  app.add_option("--min-elevation", mask, "elevation mask, deg [-5, 89]");
  app.add_option("--start", start, "span start, ISO 8601 UTC");
  app.add_option("--duration-h", duration_h, "span length, hours (0, 744]");
  app.add_option("--method", method, "fast|scan")->check(CLI::IsMember({"fast", "scan"}));
  app.add_option("--format", format, "json|csv|table")->check(CLI::IsMember({"json", "csv", "table"}));
  app.add_option("--out", out, "output file (default stdout)");
  bool stats = false;
  app.add_flag("--stats", stats, "print work counters to stderr");

  auto* walker = app.add_subcommand("walker", "write a Walker-delta constellation as TLEs");
  unsigned total = 0, planes = 0, phasing = 0;
  double alt = 0, inc = 0;
  std::string epoch, export_tle;
  walker->add_option("--total", total, "T: number of satellites")->required();
  walker->add_option("--planes", planes, "P: number of planes")->required();
  walker->add_option("--phasing", phasing, "F: phasing factor [0, P-1]")->required();
  walker->add_option("--altitude-km", alt, "circular altitude, km")->required();
  walker->add_option("--inclination-deg", inc, "inclination, deg")->required();
  walker->add_option("--epoch", epoch, "epoch, ISO 8601 UTC")->required();
  walker->add_option("--export-tle", export_tle, "output TLE file")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (walker->parsed()) return run_walker(total, planes, phasing, alt, inc, epoch, export_tle);

  if (tles.empty()) return fail("at least one --tle FILE is required");
  if (stations.empty()) return fail("at least one --station is required");
  if (start.empty()) return fail("--start is required");
  if (!app.count("--min-elevation")) return fail("--min-elevation is required");
  if (!app.count("--duration-h")) return fail("--duration-h is required");
  if (!(duration_h > 0.0) || duration_h > bv::kMaxSpanS / 3600.0)
    return fail("--duration-h must be in (0, 744] hours");
  double t0 = 0;
  if (!bv::parse_iso8601(start.c_str(), t0))
    return fail("--start '" + start + "': expected ISO 8601 UTC, e.g. 2026-12-14T00:00:00Z (years 1957..2056)");
  const double t1 = t0 + duration_h * 3600.0;

  if (stations.size() > bv::kMaxStations) return fail("more than 16 stations");
  std::vector<bv::Station> st(stations.size());
  std::set<std::string> st_names;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    std::string err;
    if (!parse_station(stations[i], mask, st[i], err)) return fail(err);
    if (!st_names.insert(st[i].name).second) return fail(std::string("duplicate station name '") + st[i].name + "'");
  }

  for (const std::string& path : tles) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return fail("cannot read TLE file '" + path + "'");
    std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::size_t n = 0;
    const std::size_t room = bv::kMaxSatellites - g_con.size();
    const bv::TleParseError pe = bv::parse_tle_buffer(data.data(), data.size(), g_tles, room, n);
    if (pe.code != bv::TleError::kOk) {
      std::ostringstream m;
      m << path << ":" << pe.text_line << ": TLE line " << int(pe.line) << ", field '" << pe.field
        << "': " << bv::to_string(pe.code);
      if (std::string(pe.field) == "count") m << " (at most " << bv::kMaxSatellites << " satellites)";
      return fail(m.str());
    }
    if (n == 0) return fail("'" + path + "' holds no TLE");
    for (std::size_t i = 0; i < n; ++i) {
      bv::Sgp4Error se;
      const bv::AddStatus a = g_con.add(g_tles[i], se);
      if (a == bv::AddStatus::kDuplicateName)
        return fail(path + ": duplicate satellite name '" + g_tles[i].name + "'");
      if (a == bv::AddStatus::kFull) return fail("more than 256 satellites");
      if (a == bv::AddStatus::kSgp4)
        return fail(path + ": satellite '" + g_tles[i].name + "': SGP4 rejects the elements at epoch: " + bv::to_string(se));
    }
  }
  g_con.group();
  if (g_sched.bind(&g_con, st.data(), st.size()) != bv::ScheduleStatus::kOk) return fail("no input");

  const auto w0 = std::chrono::steady_clock::now();
  const bv::ScheduleStatus s = method == "fast" ? g_sched.fast(t0, t1, g_windows) : g_sched.scan(t0, t1, g_windows);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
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
              << " margin_violations " << k.margin_violations << " windows " << g_windows.size()
              << " wall_s " << wall << "\n";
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
      << "\", \"method\": \"" << method << "\", \"propagations\": " << c.propagations
      << ", \"wall_time_s\": " << wall << ", \"windows\": [";
    for (std::size_t i = 0; i < g_windows.size(); ++i) {
      const bv::Window& w = g_windows[i];
      std::snprintf(buf, sizeof buf,
                    "%s\n {\"sat\": \"%s\", \"station\": \"%s\", \"aos\": \"%s\", \"los\": \"%s\", "
                    "\"max_el_deg\": %.4f, \"max_el_time\": \"%s\", \"aos_clipped\": %s, \"los_clipped\": %s}",
                    i ? "," : "", json_escape(g_con.sat(w.sat).tle.name).c_str(), json_escape(st[w.station].name).c_str(),
                    iso(w.aos_s).c_str(), iso(w.los_s).c_str(), w.max_el_deg, iso(w.max_el_time_s).c_str(),
                    w.aos_clipped ? "true" : "false", w.los_clipped ? "true" : "false");
      o << buf;
    }
    o << "]}\n";
  } else if (format == "csv") {
    o << "sat,station,aos,los,max_el_deg,max_el_time,aos_clipped,los_clipped\n";
    for (std::size_t i = 0; i < g_windows.size(); ++i) {
      const bv::Window& w = g_windows[i];
      std::snprintf(buf, sizeof buf, "\"%s\",\"%s\",%s,%s,%.4f,%s,%d,%d\n", g_con.sat(w.sat).tle.name,
                    st[w.station].name, iso(w.aos_s).c_str(), iso(w.los_s).c_str(), w.max_el_deg,
                    iso(w.max_el_time_s).c_str(), w.aos_clipped, w.los_clipped);
      o << buf;
    }
  } else {
    std::snprintf(buf, sizeof buf, "%-24s %-16s %-24s %-24s %8s  %s\n", "SAT", "STATION", "AOS", "LOS", "MAX_EL", "CLIP");
    o << buf;
    for (std::size_t i = 0; i < g_windows.size(); ++i) {
      const bv::Window& w = g_windows[i];
      std::snprintf(buf, sizeof buf, "%-24s %-16s %-24s %-24s %8.3f  %s%s\n", g_con.sat(w.sat).tle.name, st[w.station].name,
                    iso(w.aos_s).c_str(), iso(w.los_s).c_str(), w.max_el_deg, w.aos_clipped ? "A" : "-",
                    w.los_clipped ? "L" : "-");
      o << buf;
    }
    std::snprintf(buf, sizeof buf, "# %zu windows, method %s, %llu propagations, %.3f s\n", g_windows.size(), method.c_str(),
                  static_cast<unsigned long long>(c.propagations), wall);
    o << buf;
  }
  if (!out.empty()) {
    fo.close();
    if (!fo) return fail("write to '" + out + "' failed");
  }
  return 0;
}
