// [visibility] config section (init only; allocates).
#include <set>
#include <string>

#include "bins/config/table_reader.hpp"
#include "bins/visibility/flag_source.hpp"

namespace bins::visibility {

void load_visibility_section(bins::config::TableReader& root, VisibilityParams& out) {
  if (!root.has("visibility")) return;
  bins::config::TableReader t = root.sub("visibility");
  VisibilityParams p = out;
  t.boolean("enabled", p.enabled);
  t.string_array("tle_files", p.tle_files, kMaxTleFiles);
  // Relative to the config file's directory (installed side by side).
  const std::string& src = root.source();
  const std::size_t slash = src.rfind('/');
  if (slash != std::string::npos)
    for (std::string& f : p.tle_files)
      if (!f.empty() && f[0] != '/') f.insert(0, src, 0, slash + 1);
  t.number("horizon_h", p.horizon_h, 1.0, 168.0);
  t.number("refresh_lead_h", p.refresh_lead_h, 0.1, 167.0);
  t.integer("max_propagations_per_service", p.max_propagations_per_service, 10, 100000);
  t.number("propagation_cost_ns", p.propagation_cost_ns, 10.0, 1e7);
  t.number("max_tle_age_h", p.max_tle_age_h, 1.0, 8760.0);
  if (!t.failed() && p.refresh_lead_h >= p.horizon_h) t.fail("refresh_lead_h", "must be smaller than horizon_h");
  p.stations.clear();
  std::set<std::string> names;
  t.table_array("station", kMaxStations, [&](bins::config::TableReader& s, std::size_t) {
    VisibilityStationParams st;
    s.string("name", st.name, kStationNameMax);
    s.number("lat_deg", st.lat_deg, -90.0, 90.0);
    s.number("lon_deg", st.lon_deg, -180.0, 360.0);
    s.number("alt_m", st.alt_m, -500.0, 9000.0);
    s.number("mask_deg", st.mask_deg, -5.0, 89.0);
    for (const char* k : {"name", "lat_deg", "lon_deg"})
      if (!s.has(k)) s.fail(k, "is required");
    if (!s.failed() && !names.insert(st.name).second) s.fail("name", "duplicate station name '" + st.name + "'");
    p.stations.push_back(st);
  });
  p.flags.clear();
  std::set<std::uint32_t> pairs_seen;
  t.table_array("flag", kMaxFlagPairs, [&](bins::config::TableReader& f, std::size_t) {
    VisibilityFlagParams m;
    f.string("satellite", m.satellite, kTleNameMax);
    f.string("station", m.station, kStationNameMax);
    f.integer("bit", m.bit, 0, 31);
    for (const char* k : {"satellite", "station", "bit"})
      if (!f.has(k)) f.fail(k, "is required");
    if (!f.failed() && names.count(m.station) == 0) f.fail("station", "unknown station '" + m.station + "'");
    p.flags.push_back(m);
  });
  if (!t.failed() && p.enabled) {
    if (p.tle_files.empty()) t.fail("tle_files", "at least one file is required when enabled");
    else if (p.stations.empty()) t.fail("station", "at least one [[visibility.station]] is required when enabled");
    else if (p.flags.empty()) t.fail("flag", "at least one [[visibility.flag]] is required when enabled");
  }
  t.finish();
  if (!t.failed()) out = p;
}

}  // namespace bins::visibility
