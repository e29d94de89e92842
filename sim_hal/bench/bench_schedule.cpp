#include "bench_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

#include "bins/visibility/constellation.hpp"
#include "bins/visibility/frames.hpp"
#include "bins/visibility/schedule.hpp"
#include "bins/visibility/tle.hpp"

namespace bins::bench {
namespace bv = bins::visibility;

std::uint32_t FlagSchedule::word_at(double t) const {
  std::uint32_t w = 0;
  for (const auto& i : on)
    if (t >= i.on_utc_s && t < i.off_utc_s) w |= 1u << i.bit;
  return w;
}

double FlagSchedule::edge_distance(std::uint32_t bit, double t) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& i : on) {
    if (i.bit != bit) continue;
    for (double e : {i.on_utc_s, i.off_utc_s})  // span ends are not edges (edges())
      if (e > start_utc_s && e < stop_utc_s) d = std::min(d, std::abs(e - t));
  }
  return d;
}

std::vector<FlagSchedule::Edge> FlagSchedule::edges(double a, double b) const {
  std::vector<Edge> v;
  for (const auto& i : on) {
    if (i.on_utc_s > a && i.on_utc_s < b && i.on_utc_s > start_utc_s) v.push_back({i.on_utc_s, i.bit, true});
    if (i.off_utc_s > a && i.off_utc_s < b && i.off_utc_s < stop_utc_s) v.push_back({i.off_utc_s, i.bit, false});
  }
  std::sort(v.begin(), v.end(), [](const Edge& x, const Edge& y) { return x.utc_s < y.utc_s; });
  return v;
}

bool compute_flag_schedule(const bv::VisibilityParams& p, double t0, double t1, FlagSchedule& out, std::string& error,
                           std::vector<std::string>& warnings) {
  out = FlagSchedule{};
  out.start_utc_s = t0;
  out.stop_utc_s = t1;
  if (!p.enabled) return true;
  if (p.stations.empty() || p.stations.size() > bv::kMaxStations) {
    error = "visibility: 1 to 16 stations required";
    return false;
  }
  std::vector<bv::Station> st(p.stations.size());
  for (std::size_t k = 0; k < st.size(); ++k) {
    const auto& s = p.stations[k];
    if (bv::make_station(s.name.c_str(), s.lat_deg, s.lon_deg, s.alt_m, s.mask_deg, st[k]) != bv::StationError::kOk) {
      error = "visibility.station '" + s.name + "': invalid";
      return false;
    }
  }
  // Only the mapped satellites: a satellite's windows do not depend on the others.
  auto con = std::make_unique<bv::Constellation>();
  std::vector<bv::Tle> tl(bv::kMaxSatellites);
  for (const std::string& path : p.tle_files) {
    std::ifstream f(path, std::ios::binary);
    if (!f) {
      error = "visibility: cannot read TLE file '" + path + "'";
      return false;
    }
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::size_t n = 0;
    bv::TleParseError errs[1];
    if (bv::parse_tle_buffer_skip_bad(text.data(), text.size(), tl.data(), tl.size(), n, errs, 1) > 0)
      warnings.push_back(path + ": bad TLE entries skipped (the firmware skips them too)");
    for (std::size_t k = 0; k < n; ++k) {
      const bool mapped =
          std::any_of(p.flags.begin(), p.flags.end(), [&](const auto& m) { return m.satellite == tl[k].name; });
      bv::Sgp4Error se;
      if (mapped && con->add(tl[k], se) != bv::AddStatus::kOk)
        warnings.push_back(path + ": satellite '" + std::string(tl[k].name) + "' rejected");
    }
  }
  if (con->size() == 0) {
    warnings.push_back("visibility: no mapped satellite loaded: every flag expected 0");
    return true;
  }
  con->group();
  auto sched = std::make_unique<bv::Scheduler>();
  auto wins = std::make_unique<bv::WindowList>();
  if (sched->bind(con.get(), st.data(), st.size()) != bv::ScheduleStatus::kOk ||
      sched->scan(t0, t1, *wins) != bv::ScheduleStatus::kOk) {
    error = "visibility: bench-side schedule (scan) failed";
    return false;
  }
  for (std::size_t i = 0; i < wins->size(); ++i) {
    const bv::Window& w = (*wins)[i];
    for (const auto& m : p.flags) {
      if (m.satellite != con->sat(w.sat).tle.name || m.station != p.stations[w.station].name) continue;
      out.on.push_back({m.bit, w.aos_s, w.los_s});
    }
  }
  for (const auto& m : p.flags)  // mapped to a loaded satellite: the bit is judged even if never on
    for (std::size_t s = 0; s < con->size(); ++s)
      if (m.satellite == con->sat(s).tle.name) out.mask |= 1u << m.bit;
  // Merge overlapping intervals of one bit (several pairs OR-ed onto it).
  std::sort(out.on.begin(), out.on.end(),
            [](const auto& a, const auto& b) { return a.bit != b.bit ? a.bit < b.bit : a.on_utc_s < b.on_utc_s; });
  std::vector<FlagSchedule::Interval> merged;
  for (const auto& i : out.on) {
    if (!merged.empty() && merged.back().bit == i.bit && i.on_utc_s <= merged.back().off_utc_s)
      merged.back().off_utc_s = std::max(merged.back().off_utc_s, i.off_utc_s);
    else merged.push_back(i);
  }
  out.on = std::move(merged);
  return true;
}

}  // namespace bins::bench
