#include "bins/visibility/flag_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace bins::visibility {

bool read_tle_files(const VisibilityParams& p, std::vector<std::string>& texts, std::string& error) {
  texts.clear();
  for (const std::string& f : p.tle_files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) {
      error = "visibility.tle_files: cannot read '" + f + "'";
      return false;
    }
    std::ostringstream s;
    s << in.rdbuf();
    texts.push_back(s.str());
  }
  return true;
}

InitReport VisibilityFlagSource::init(const VisibilityParams& p, const std::vector<std::string>& texts,
                                      hal::UtcNs now) {
  InitReport r;
  p_ = p;
  con_.clear();
  npairs_ = 0;
  nst_ = 0;
  have_active_ = false;
  building_ = false;
  c_ = {};
  if (!p.enabled) {
    r.ok = true;
    return r;
  }
  if (texts.size() != p.tle_files.size()) {
    r.error = "visibility: TLE file contents missing";
    return r;
  }
  if (p.stations.empty() || p.stations.size() > kMaxStations) {
    r.error = "visibility.station: 1 to 16 stations required";
    return r;
  }
  for (const auto& s : p.stations) {
    for (std::size_t k = 0; k < nst_; ++k)
      if (s.name == st_[k].name) {
        r.error = "visibility.station: duplicate name '" + s.name + "'";
        return r;
      }
    const StationError e = make_station(s.name.c_str(), s.lat_deg, s.lon_deg, s.alt_m, s.mask_deg, st_[nst_]);
    if (e != StationError::kOk) {
      r.error = "visibility.station '" + s.name + "': " + to_string(e);
      return r;
    }
    ++nst_;
  }
  std::vector<Tle> tl(kMaxSatellites);
  for (std::size_t f = 0; f < texts.size(); ++f) {
    std::size_t n = 0;
    TleParseError errs[8];
    const std::size_t room = kMaxSatellites - con_.size();
    const std::size_t nbad =
        parse_tle_buffer_skip_bad(texts[f].data(), texts[f].size(), tl.data(), room, n, errs, 8);
    for (std::size_t k = 0; k < std::min<std::size_t>(nbad, 8); ++k) {
      char b[256];
      std::snprintf(b, sizeof b, "%s:%u: TLE line %u, field '%s': %s (entry rejected)", p.tle_files[f].c_str(),
                    errs[k].text_line, errs[k].line, errs[k].field, to_string(errs[k].code));
      r.warnings.emplace_back(b);
    }
    if (nbad > 8) r.warnings.push_back(p.tle_files[f] + ": " + std::to_string(nbad - 8) + " more bad TLE entries");
    for (std::size_t k = 0; k < n; ++k) {
      Sgp4Error se;
      const AddStatus a = con_.add(tl[k], se);
      if (a == AddStatus::kDuplicateName)
        r.warnings.push_back(p.tle_files[f] + ": duplicate satellite '" + tl[k].name + "' (entry rejected)");
      else if (a == AddStatus::kSgp4)
        r.warnings.push_back(p.tle_files[f] + ": satellite '" + tl[k].name + "': " + to_string(se) + " (entry rejected)");
      else if (a == AddStatus::kFull)
        r.warnings.push_back(p.tle_files[f] + ": more than 256 satellites (rest rejected)");
    }
  }
  for (std::size_t i = 0; i < p.flags.size(); ++i) {
    const auto& m = p.flags[i];
    std::size_t k = 0;
    while (k < nst_ && m.station != st_[k].name) ++k;
    if (k == nst_) {
      r.error = "visibility.flag[" + std::to_string(i) + "]: unknown station '" + m.station + "'";
      return r;
    }
    if (m.bit > 31) {
      r.error = "visibility.flag[" + std::to_string(i) + "]: bit must be 0..31";
      return r;
    }
    std::size_t s = 0;
    while (s < con_.size() && m.satellite != con_.sat(s).tle.name) ++s;
    if (s == con_.size()) {
      r.warnings.push_back("visibility.flag[" + std::to_string(i) + "]: satellite '" + m.satellite +
                           "' not loaded; flag bit " + std::to_string(m.bit) + " stays 0 for it");
      continue;
    }
    if (npairs_ >= kMaxFlagPairs) {
      r.error = "visibility.flag: more than 128 mappings";
      return r;
    }
    pairs_[npairs_++] = Pair{static_cast<std::uint16_t>(s), static_cast<std::uint16_t>(k),
                             static_cast<std::uint8_t>(m.bit)};
  }
  if (con_.size() == 0) {
    r.error = "visibility: no usable satellite in the TLE files";
    return r;
  }
  con_.group();
  if (sched_.bind(&con_, st_, nst_) != ScheduleStatus::kOk) {
    r.error = "visibility: schedule cannot be set up";
    return r;
  }
  begin_build(static_cast<double>(now) / 1e9);
  while (run_slice()) {
  }
  if (c_.capacity_errors != 0) {
    r.error = "visibility: schedule capacity exceeded (reduce horizon_h or mappings)";
    return r;
  }
  if (c_.sat_failures != 0)
    r.warnings.push_back("visibility: " + std::to_string(c_.sat_failures) +
                         " mapped pair(s) cannot be propagated over the horizon; their flags stay 0");
  r.ok = have_active_;
  if (!r.ok) r.error = "visibility: first schedule not built";
  return r;
}

void VisibilityFlagSource::begin_build(double start) {
  building_ = true;
  prepared_ = false;
  bstart_ = start;
  bstop_ = start + p_.horizon_h * 3600.0;
  bpair_ = 0;
  bslice_ = 0;
  nslices_ = static_cast<std::size_t>(std::ceil((bstop_ - bstart_) / kSliceS));
  build_.clear();
  ++c_.refreshes_started;
}

bool VisibilityFlagSource::run_slice() {
  if (!building_) return false;
  ++c_.slices;
  const std::uint64_t p0 = sched_.counters().propagations;
  if (!prepared_) {
    if (sched_.prepare_fast(bstart_, bstop_) != ScheduleStatus::kOk) ++c_.capacity_errors;
    prepared_ = true;
  } else if (bpair_ < npairs_) {
    const Pair& pr = pairs_[bpair_];
    if (bslice_ == 0) build_win_start_[bpair_] = build_.size();
    const double lo = bstart_ + static_cast<double>(bslice_) * kSliceS;
    const double hi = std::min(bstop_, lo + kSliceS);
    const std::size_t before = build_.size();
    const ScheduleStatus s = sched_.fast_pair(pr.sat, pr.station, build_, lo, hi);
    if (s == ScheduleStatus::kSgp4Error) {
      ++c_.sat_failures;
      build_.truncate(build_win_start_[bpair_]);  // a failed satellite's flags stay 0
      bslice_ = nslices_;
    } else if (s == ScheduleStatus::kCapacity) {
      ++c_.capacity_errors;
    } else if (bslice_ > 0 && before > build_win_start_[bpair_] && build_.size() > before) {
      // One window cut at the slice boundary `lo`: join the halves.
      Window& a = build_[before - 1];
      const Window b = build_[before];
      if (a.los_clipped && b.aos_clipped && a.los_s == lo && b.aos_s == lo) {
        a.los_s = b.los_s;
        a.los_clipped = b.los_clipped;
        if (b.max_el_deg > a.max_el_deg) {
          a.max_el_deg = b.max_el_deg;
          a.max_el_time_s = b.max_el_time_s;
        }
        for (std::size_t k = before; k + 1 < build_.size(); ++k) build_[k] = build_[k + 1];
        build_.truncate(build_.size() - 1);
      }
    }
    if (++bslice_ >= nslices_) {
      bslice_ = 0;
      ++bpair_;
    }
  } else {
    finish_build();
  }
  const std::uint64_t used = sched_.counters().propagations - p0;
  c_.propagations += used;
  c_.max_slice_propagations = std::max(c_.max_slice_propagations, used);
  return building_;
}

void VisibilityFlagSource::finish_build() {
  Table& t = tables_[have_active_ ? 1 - active_ : active_];
  std::size_t n = 0;
  bool overflow = false;
  for (std::size_t p = 0; p < npairs_; ++p) {
    const std::size_t end = p + 1 < npairs_ ? build_win_start_[p + 1] : build_.size();
    for (std::size_t k = build_win_start_[p]; k < end && k < build_.size(); ++k) {
      if (n + 2 > kMaxFlagEvents) { overflow = true; break; }
      raw_[n++] = RawEvent{build_[k].aos_s, pairs_[p].bit, +1};
      // A window clipped at the horizon's end keeps its flag up to the end.
      raw_[n++] = RawEvent{build_[k].los_clipped ? bstop_ : build_[k].los_s, pairs_[p].bit, -1};
    }
  }
  if (overflow) ++c_.capacity_errors;
  std::sort(raw_, raw_ + n, [](const RawEvent& a, const RawEvent& b) {
    return a.t != b.t ? a.t < b.t : a.delta > b.delta;
  });
  int cnt[32] = {};
  std::uint32_t mask = 0;
  t.n = 0;
  t.ev[t.n++] = Event{bstart_, 0};
  for (std::size_t k = 0; k < n; ++k) {
    cnt[raw_[k].bit] += raw_[k].delta;
    mask = cnt[raw_[k].bit] > 0 ? (mask | (1u << raw_[k].bit)) : (mask & ~(1u << raw_[k].bit));
    if (k + 1 < n && raw_[k + 1].t == raw_[k].t) continue;
    if (t.ev[t.n - 1].t == raw_[k].t) t.ev[t.n - 1].mask = mask;
    else if (t.n < kMaxFlagEvents) t.ev[t.n++] = Event{raw_[k].t, mask};
  }
  t.start = bstart_;
  t.stop = bstop_;
  t.cursor = 0;
  active_ = static_cast<int>(&t - tables_);
  have_active_ = true;
  building_ = false;
  ++c_.refreshes_completed;
}

std::uint32_t VisibilityFlagSource::flags(hal::UtcNs now, bool& valid) {
  ++c_.flag_calls;
  if (!p_.enabled) { valid = true; return 0; }
  Table& t = tables_[active_];
  const double s = static_cast<double>(now) / 1e9;
  if (!have_active_ || !(s >= t.start) || !(s < t.stop)) {
    ++c_.invalid_lookups;
    valid = false;
    return 0;
  }
  valid = true;
  if (s < t.ev[t.cursor].t) {
    ++c_.backward_seeks;
    t.cursor = 0;
  }
  // Bounded forward walk; a long jump re-seeks by binary search.
  int steps = 0;
  while (t.cursor + 1 < t.n && t.ev[t.cursor + 1].t <= s) {
    if (++steps > 8) {
      const Event* e = std::upper_bound(t.ev + t.cursor, t.ev + t.n, s,
                                        [](double v, const Event& x) { return v < x.t; });
      t.cursor = static_cast<std::size_t>(e - t.ev) - 1;
      break;
    }
    ++t.cursor;
  }
  return t.ev[t.cursor].mask;
}

void VisibilityFlagSource::service(hal::UtcNs now, std::int64_t budget_ns) {
  ++c_.service_calls;
  if (!p_.enabled || !have_active_) return;
  const double s = static_cast<double>(now) / 1e9;
  if (!building_ && s >= act().stop - p_.refresh_lead_h * 3600.0) begin_build(s);
  if (!building_) return;
  const double by_budget = budget_ns > 0 ? static_cast<double>(budget_ns) / p_.propagation_cost_ns : 0.0;
  const std::uint64_t allowance =
      std::max<std::uint64_t>(1, std::min<std::uint64_t>(p_.max_propagations_per_service,
                                                         static_cast<std::uint64_t>(by_budget)));
  std::uint64_t used = 0;
  while (building_ && used < allowance) {
    // The plane-interval and the change-list slices cost no propagation but
    // are the largest ones: each gets a call of its own.
    const bool heavy = !prepared_ || bpair_ >= npairs_;
    const std::uint64_t p0 = c_.propagations;
    run_slice();
    used += c_.propagations - p0;
    if (heavy) break;
  }
  c_.max_service_propagations = std::max(c_.max_service_propagations, used);
}

}  // namespace bins::visibility
