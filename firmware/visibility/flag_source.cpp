#include "bins/visibility/flag_source.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "bins/core/mode.hpp"
#include "bins/executive/executive.hpp"

namespace bins::visibility {

namespace {
constexpr char kPrefix[] = "visibility: ";  // of every sink message
constexpr std::size_t kPrefixLen = sizeof kPrefix - 1;
// errno text without strerror (which may translate, and so allocate).
const char* errno_text(int e) {
  switch (e) {
    case ENOENT: return "no such file";
    case EACCES: return "permission denied";
    case EISDIR: return "is a directory";
    case ELOOP: return "too many symbolic links";
    case ENAMETOOLONG: return "name too long";
    case EIO: return "I/O error";
    case EMFILE:
    case ENFILE: return "too many open files";
    default: return "open/read failed";
  }
}
}  // namespace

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

VisibilityFlagSource::~VisibilityFlagSource() {
  if (rl_fd_ >= 0) ::close(rl_fd_);
}

bool VisibilityFlagSource::map_flag(const ElementSet& e, std::size_t i, Pair& out) const {
  const auto& m = p_.flags[i];
  std::size_t s = 0;
  while (s < e.con.size() && m.satellite != e.con.sat(s).tle.name) ++s;
  if (s == e.con.size()) return false;
  out = Pair{static_cast<std::uint16_t>(s), flag_station_[i], static_cast<std::uint8_t>(m.bit)};
  return true;
}

InitReport VisibilityFlagSource::init(const VisibilityParams& p, const std::vector<std::string>& texts, hal::UtcNs now,
                                      WarningSink* warnings) {
  InitReport r;
  p_ = p;
  sink_ = warnings;
  for (ElementSet& e : sets_) {
    e.con.clear();
    e.npairs = 0;
  }
  cur_ = bset_ = 0;
  nst_ = 0;
  have_active_ = false;
  building_ = false;
  if (rl_fd_ >= 0) ::close(rl_fd_);
  rl_fd_ = -1;
  rl_ = Reload::kIdle;
  rl_pending_ = false;
  rl_error_[0] = '\0';
  stale_mask_ = 0;
  std::fill(next_warn_s_, next_warn_s_ + kWarnKinds, 0.0);
  std::fill(suppressed_, suppressed_ + kWarnKinds, 0);
  c_ = {};
  if (!p.enabled) {
    r.ok = true;
    return r;
  }
  if (texts.size() != p.tle_files.size() || p.tle_files.size() > kMaxTleFiles) {
    r.error = "visibility: TLE file contents missing (or more than 16 files)";
    return r;
  }
  std::size_t total = 0;
  for (const std::string& t : texts) total += t.size();
  if (total > kMaxTleTextBytes) {
    r.error = "visibility.tle_files: " + std::to_string(total) + " bytes in all, more than " +
              std::to_string(kMaxTleTextBytes);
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
  if (p.flags.size() > kMaxFlagPairs) {
    r.error = "visibility.flag: more than 128 mappings";
    return r;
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
    flag_station_[i] = static_cast<std::uint16_t>(k);
  }
  ElementSet& set = sets_[0];
  std::vector<Tle> tl(kMaxSatellites);
  for (std::size_t f = 0; f < texts.size(); ++f) {
    std::size_t n = 0;
    TleParseError errs[8];
    const std::size_t room = kMaxSatellites - set.con.size();
    const std::size_t nbad = parse_tle_buffer_skip_bad(texts[f].data(), texts[f].size(), tl.data(), room, n, errs, 8);
    for (std::size_t k = 0; k < std::min<std::size_t>(nbad, 8); ++k) {
      char b[256];
      std::snprintf(b, sizeof b, "%s:%u: TLE line %u, field '%s': %s (entry rejected)", p.tle_files[f].c_str(),
                    errs[k].text_line, errs[k].line, errs[k].field, to_string(errs[k].code));
      r.warnings.emplace_back(b);
    }
    if (nbad > 8) r.warnings.push_back(p.tle_files[f] + ": " + std::to_string(nbad - 8) + " more bad TLE entries");
    for (std::size_t k = 0; k < n; ++k) {
      Sgp4Error se{};
      const AddStatus a = set.con.add(tl[k], se);
      if (a == AddStatus::kDuplicateName)
        r.warnings.push_back(p.tle_files[f] + ": duplicate satellite '" + tl[k].name + "' (entry rejected)");
      else if (a == AddStatus::kSgp4)
        r.warnings.push_back(p.tle_files[f] + ": satellite '" + tl[k].name + "': " + to_string(se) +
                             " (entry rejected)");
      else if (a == AddStatus::kFull)
        r.warnings.push_back(p.tle_files[f] + ": more than 256 satellites (rest rejected)");
    }
  }
  for (std::size_t i = 0; i < p.flags.size(); ++i) {
    Pair pr{};
    if (!map_flag(set, i, pr)) {
      r.warnings.push_back("visibility.flag[" + std::to_string(i) + "]: satellite '" + p.flags[i].satellite +
                           "' not loaded; flag bit " + std::to_string(p.flags[i].bit) + " stays 0 for it");
      continue;
    }
    set.epoch_s[set.npairs] = tle_epoch_unix_s(set.con.sat(pr.sat).tle);
    set.pairs[set.npairs++] = pr;
  }
  if (set.con.size() == 0) {
    r.error = "visibility: no usable satellite in the TLE files";
    return r;
  }
  set.con.group();
  const double s = static_cast<double>(now) / 1e9;
  now_s_ = s;
  if (sched_.bind(&set.con, st_, nst_) != ScheduleStatus::kOk) {
    r.error = "visibility: schedule cannot be set up";
    return r;
  }
  begin_build(s, 0);
  while (run_slice()) {}
  if (c_.capacity_errors != 0) {
    r.error = "visibility: schedule capacity exceeded (reduce horizon_h or mappings)";
    return r;
  }
  if (c_.sat_failures != 0)
    r.warnings.push_back("visibility: " + std::to_string(c_.sat_failures) +
                         " mapped pair(s) cannot be propagated over the horizon; their flags stay 0");
  r.ok = have_active_;
  if (!r.ok) r.error = "visibility: first schedule not built";
  // Init reports its own stale finding; service() warns again after the interval.
  WarningSink* sink = sink_;
  sink_ = nullptr;
  check_age(s);
  sink_ = sink;
  if (stale_mask_ != 0) r.warnings.emplace_back(msg_ + kPrefixLen);
  return r;
}

void VisibilityFlagSource::begin_build(double start, int set) {
  building_ = true;
  build_failed_ = false;
  prepared_ = false;
  bset_ = set;
  (void)sched_.bind(&sets_[set].con, st_, nst_);  // cheap (bounds per satellite); the set is non-empty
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
  const ElementSet& set = sets_[bset_];
  const bool update = have_active_ && bset_ != cur_;  // a TLE update (not init, not a refresh)
  const std::uint64_t p0 = sched_.counters().propagations;
  if (!prepared_) {
    if (sched_.prepare_fast(bstart_, bstop_) != ScheduleStatus::kOk) {
      ++c_.capacity_errors;
      build_failed_ = true;
    }
    prepared_ = true;
  } else if (bpair_ < set.npairs) {
    const Pair& pr = set.pairs[bpair_];
    if (bslice_ == 0) build_win_start_[bpair_] = build_.size();
    const double lo = bstart_ + static_cast<double>(bslice_) * kSliceS;
    const double hi = std::min(bstop_, lo + kSliceS);
    const std::size_t before = build_.size();
    const ScheduleStatus s = sched_.fast_pair(pr.sat, pr.station, build_, lo, hi);
    if (s == ScheduleStatus::kSgp4Error) {
      ++c_.sat_failures;
      build_failed_ = true;
      build_.truncate(build_win_start_[bpair_]);  // a failed satellite's flags stay 0
      bslice_ = nslices_;
    } else if (s == ScheduleStatus::kCapacity) {
      ++c_.capacity_errors;
      build_failed_ = true;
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
    // A TLE update is all or nothing: stop at its first failure.
    if (update && build_failed_) bpair_ = set.npairs;
  } else {
    finish_build();
  }
  const std::uint64_t used = sched_.counters().propagations - p0;
  c_.propagations += used;
  c_.max_slice_propagations = std::max(c_.max_slice_propagations, used);
  return building_;
}

// The windows of the build as +1/-1 flag events in raw_; false on overflow.
bool VisibilityFlagSource::collect_events(const ElementSet& set, std::size_t& n) {
  n = 0;
  for (std::size_t p = 0; p < set.npairs; ++p) {
    const std::size_t end = p + 1 < set.npairs ? build_win_start_[p + 1] : build_.size();
    for (std::size_t k = build_win_start_[p]; k < end && k < build_.size(); ++k) {
      if (n + 2 > kMaxFlagEvents) return false;
      raw_[n++] = RawEvent{build_[k].aos_s, set.pairs[p].bit, +1};
      // A window clipped at the horizon's end keeps its flag up to the end.
      raw_[n++] = RawEvent{build_[k].los_clipped ? bstop_ : build_[k].los_s, set.pairs[p].bit, -1};
    }
  }
  return true;
}

// raw_[0..n) -> the change list `t` over [bstart_, bstop_) (OR per bit).
void VisibilityFlagSource::fill_table(Table& t, std::size_t n) {
  std::sort(raw_, raw_ + n,
            [](const RawEvent& a, const RawEvent& b) { return a.t != b.t ? a.t < b.t : a.delta > b.delta; });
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
}

void VisibilityFlagSource::finish_build() {
  building_ = false;
  const bool update = have_active_ && bset_ != cur_;
  const ElementSet& set = sets_[bset_];
  if (update && build_failed_) {
    const ScheduleFault& f = sched_.fault();
    char t[25];
    format_iso8601_ms(f.t_s, t);
    if (f.error != Sgp4Error::kNone)
      reject("satellite '%s' cannot be propagated at %s: %s", set.con.sat(f.sat).tle.name, t, to_string(f.error));
    else reject("schedule capacity exceeded (reduce horizon_h or mappings)");
    return;
  }
  std::size_t n = 0;
  if (!collect_events(set, n)) {
    ++c_.capacity_errors;
    if (update) {
      reject("more than %zu flag changes over the horizon (reduce horizon_h or mappings)", kMaxFlagEvents);
      return;
    }
  }
  Table& t = tables_[have_active_ ? 1 - active_ : active_];
  fill_table(t, n);
  // The swap: from the next flags() call on, table and set are the new ones.
  active_ = static_cast<int>(&t - tables_);
  have_active_ = true;
  ++c_.refreshes_completed;
  if (!update) return;
  cur_ = bset_;
  rl_ = Reload::kIdle;
  ++c_.reloads_accepted;
  double oldest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < set.npairs; ++k) oldest = std::min(oldest, set.epoch_s[k]);
  char e[25] = "-";
  if (set.npairs > 0) format_iso8601_ms(oldest, e);
  warn(kWarnReload, now_s_, "TLE update taken: %zu satellites, %zu flag pairs, oldest mapped epoch %s", set.con.size(),
       set.npairs, e);
  next_age_check_s_ = 0.0;  // re-check the ages at the next service()
}

std::uint32_t VisibilityFlagSource::flags(hal::UtcNs now, bool& valid) {
  ++c_.flag_calls;
  if (!p_.enabled) {
    valid = true;
    return 0;
  }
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
      const Event* e =
          std::upper_bound(t.ev + t.cursor, t.ev + t.n, s, [](double v, const Event& x) { return v < x.t; });
      t.cursor = static_cast<std::size_t>(e - t.ev) - 1;
      break;
    }
    ++t.cursor;
  }
  return t.ev[t.cursor].mask;
}

std::uint32_t VisibilityFlagSource::health() const { return stale_mask_ != 0 ? health_mask(kHealthTleStale) : 0u; }

void VisibilityFlagSource::run_build(std::uint64_t allowance) {
  std::uint64_t used = 0;
  while (building_ && used < allowance) {
    // The plane-interval and the change-list slices cost no propagation but
    // are the largest ones: each gets a call of its own.
    const bool heavy = !prepared_ || bpair_ >= sets_[bset_].npairs;
    const std::uint64_t p0 = c_.propagations;
    run_slice();
    used += c_.propagations - p0;
    if (heavy) break;
  }
  c_.max_service_propagations = std::max(c_.max_service_propagations, used);
}

void VisibilityFlagSource::service(hal::UtcNs now, std::int64_t budget_ns) {
  ++c_.service_calls;
  if (!p_.enabled || !have_active_) return;
  const double s = static_cast<double>(now) / 1e9;
  now_s_ = s;
  if (s >= next_age_check_s_ || s < next_age_check_s_ - 1.0) check_age(s);  // (or UTC stepped back)
  const bool update = rl_ != Reload::kIdle || rl_pending_;
  if (!update && !building_) {
    if (s < act().stop - p_.refresh_lead_h * 3600.0) return;  // the common tick: nothing to do
    begin_build(s, cur_);
  }
  const double by_budget = budget_ns > 0 ? static_cast<double>(budget_ns) / p_.propagation_cost_ns : 0.0;
  const std::uint64_t allowance = std::max<std::uint64_t>(
      1, std::min<std::uint64_t>(p_.max_propagations_per_service, static_cast<std::uint64_t>(by_budget)));
  if (update) reload_slice(s, allowance);
  else run_build(allowance);
}

// --- TLE age ---------------------------------------------------------------

void VisibilityFlagSource::check_age(double s) {
  ++c_.stale_checks;
  next_age_check_s_ = s + 1.0;
  const ElementSet& e = sets_[cur_];
  const double lim = p_.max_tle_age_h * 3600.0;
  std::uint32_t m = 0;
  std::size_t worst = e.npairs;
  double worst_age = 0.0;
  for (std::size_t k = 0; k < e.npairs; ++k) {
    const double age = s - e.epoch_s[k];
    if (!(std::fabs(age) <= lim)) {
      m |= 1u << e.pairs[k].bit;
      if (worst == e.npairs || std::fabs(age) > std::fabs(worst_age)) {
        worst = k;
        worst_age = age;
      }
    }
  }
  stale_mask_ = m;
  if (m == 0) return;
  warn(kWarnStale, s,
       "TLE of '%s' (flag bit %u) is %.1f h %s (limit %.1f h): flags 0x%08x are published from "
       "stale element sets",
       e.con.sat(e.pairs[worst].sat).tle.name, static_cast<unsigned>(e.pairs[worst].bit), std::fabs(worst_age) / 3600.0,
       worst_age >= 0.0 ? "old" : "in the future", p_.max_tle_age_h, static_cast<unsigned>(m));
}

// --- warnings ----------------------------------------------------------------

void VisibilityFlagSource::warn(WarnKind k, double s, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::memcpy(msg_, kPrefix, kPrefixLen);
  std::vsnprintf(msg_ + kPrefixLen, sizeof msg_ - kPrefixLen, fmt, ap);
  va_end(ap);
  const double interval = k == kWarnStale ? kStaleWarnIntervalS : kReloadWarnIntervalS;
  if (s < next_warn_s_[k] && s >= next_warn_s_[k] - interval) {  // (a UTC step back re-arms it)
    ++suppressed_[k];
    ++c_.warnings_suppressed;
    return;
  }
  next_warn_s_[k] = s + interval;
  ++c_.warnings;
  if (sink_ == nullptr) return;
  if (suppressed_[k] != 0) {
    const std::size_t n = std::strlen(msg_);
    std::snprintf(msg_ + n, sizeof msg_ - n, " (%llu similar suppressed)",
                  static_cast<unsigned long long>(suppressed_[k]));
    suppressed_[k] = 0;
  }
  sink_->warn(msg_);
}

// --- TLE update --------------------------------------------------------------

void VisibilityFlagSource::request_reload() {
  ++c_.reloads_requested;
  if (!p_.enabled) return;
  if (rl_pending_) ++c_.reloads_coalesced;
  rl_pending_ = true;
}

void VisibilityFlagSource::reject(const char* fmt, ...) {
  char why[256];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(why, sizeof why, fmt, ap);
  va_end(ap);
  std::snprintf(rl_error_, sizeof rl_error_, "%s", why);
  if (rl_fd_ >= 0) ::close(rl_fd_);
  rl_fd_ = -1;
  building_ = false;
  rl_ = Reload::kIdle;
  sets_[1 - cur_].con.clear();
  sets_[1 - cur_].npairs = 0;
  ++c_.reloads_rejected;
  warn(kWarnReload, now_s_, "TLE update rejected, the %zu-satellite set in service is kept: %s", sets_[cur_].con.size(),
       why);
}

void VisibilityFlagSource::reload_slice(double s, std::uint64_t allowance) {
  if (rl_ == Reload::kIdle) {  // start the pending update
    rl_pending_ = false;
    if (building_) {  // a horizon refresh of the old set: the update supersedes it
      building_ = false;
      ++c_.refreshes_aborted;
    }
    ElementSet& e = sets_[1 - cur_];
    e.con.clear();
    e.npairs = 0;
    rl_file_ = 0;
    text_n_ = 0;
    file_begin_[0] = 0;
    rl_ = Reload::kRead;
  }
  switch (rl_) {
    case Reload::kRead: read_slice(); break;
    case Reload::kParse: parse_slice(); break;
    case Reload::kMap: map_slice(s); break;
    case Reload::kBuild: run_build(allowance); break;
    case Reload::kIdle: break;
  }
}

void VisibilityFlagSource::read_slice() {
  ++c_.reload_read_slices;
  if (rl_file_ >= p_.tle_files.size()) {
    rl_file_ = 0;
    rl_cur_ = TleCursor{};
    rl_ = Reload::kParse;
    return;
  }
  const char* path = p_.tle_files[rl_file_].c_str();
  if (rl_fd_ < 0) {
    // O_NONBLOCK: opening a FIFO must not wait for a writer; non-regular files are refused.
    rl_fd_ = ::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (rl_fd_ < 0) {
      reject("%s: cannot open: %s", path, errno_text(errno));
      return;
    }
    struct stat st {};
    if (::fstat(rl_fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      reject("%s: not a regular file", path);
      return;
    }
    if (static_cast<std::uint64_t>(st.st_size) > kMaxTleTextBytes - text_n_) {
      reject("%s: %lld bytes, more than the %zu left of the %zu-byte TLE buffer", path,
             static_cast<long long>(st.st_size), kMaxTleTextBytes - text_n_, kMaxTleTextBytes);
      return;
    }
    return;
  }
  const std::size_t room = kMaxTleTextBytes - text_n_;
  const ssize_t got = ::read(rl_fd_, text_ + text_n_, std::min(room, kReadChunkBytes));
  if (got < 0) {
    if (errno == EINTR || errno == EAGAIN) return;  // next slice
    reject("%s: read error: %s", path, errno_text(errno));
    return;
  }
  if (got > 0) {
    text_n_ += static_cast<std::size_t>(got);
    c_.reload_bytes += static_cast<std::uint64_t>(got);
    if (text_n_ == kMaxTleTextBytes)
      reject("%s: more than the %zu-byte TLE buffer (file growing?)", path, kMaxTleTextBytes);
    return;
  }
  ::close(rl_fd_);
  rl_fd_ = -1;
  file_begin_[++rl_file_] = text_n_;
}

void VisibilityFlagSource::parse_slice() {
  ++c_.reload_parse_slices;
  ElementSet& e = sets_[1 - cur_];
  for (std::size_t k = 0; k < kParsePerSlice; ++k) {
    if (rl_file_ >= p_.tle_files.size()) {
      if (e.con.size() == 0) {
        reject("no TLE in the files");
        return;
      }
      rl_ = Reload::kMap;
      return;
    }
    const char* path = p_.tle_files[rl_file_].c_str();
    const char* data = text_ + file_begin_[rl_file_];
    const std::size_t len = file_begin_[rl_file_ + 1] - file_begin_[rl_file_];
    Tle t;
    TleParseError err;
    if (!parse_next_tle(data, len, rl_cur_, t, err)) {
      ++rl_file_;
      rl_cur_ = TleCursor{};
      continue;
    }
    if (err.code != TleError::kOk) {
      reject("%s:%u: TLE line %u, field '%s': %s", path, err.text_line, static_cast<unsigned>(err.line), err.field,
             to_string(err.code));
      return;
    }
    Sgp4Error se = Sgp4Error::kNone;
    const AddStatus a = e.con.add(t, se);
    if (a == AddStatus::kDuplicateName) {
      reject("%s:%u: duplicate satellite '%s'", path, rl_cur_.entry_line, t.name);
      return;
    }
    if (a == AddStatus::kFull) {
      reject("%s:%u: more than %zu satellites", path, rl_cur_.entry_line, kMaxSatellites);
      return;
    }
    if (a == AddStatus::kSgp4) {
      reject("%s:%u: satellite '%s': SGP4 rejects the elements at epoch: %s", path, rl_cur_.entry_line, t.name,
             to_string(se));
      return;
    }
  }
}

void VisibilityFlagSource::map_slice(double s) {
  ElementSet& e = sets_[1 - cur_];
  e.npairs = 0;
  for (std::size_t i = 0; i < p_.flags.size(); ++i) {
    Pair pr{};
    if (!map_flag(e, i, pr)) {
      reject("visibility.flag[%zu]: satellite '%s' (flag bit %u) is not in the new TLE files", i,
             p_.flags[i].satellite.c_str(), static_cast<unsigned>(p_.flags[i].bit));
      return;
    }
    e.epoch_s[e.npairs] = tle_epoch_unix_s(e.con.sat(pr.sat).tle);
    e.pairs[e.npairs++] = pr;
  }
  e.con.group();
  begin_build(s, 1 - cur_);
  rl_ = Reload::kBuild;
}

}  // namespace bins::visibility
