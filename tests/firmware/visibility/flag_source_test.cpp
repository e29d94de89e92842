// Visibility flag source: config section, flags vs an independent scan, the
// sliced refresh during a simulated 25 Hz run, no allocation on the loop path.
#include <gtest/gtest.h>

#include <toml++/toml.h>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>

#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <vector>

#include "bins/config/table_reader.hpp"
#include "bins/core/mode.hpp"
#include "bins/executive/executive.hpp"
#include "bins/visibility/flag_source.hpp"

namespace bv = bins::visibility;

// Counting global allocator: armed only around the loop-path calls.
namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocs{0};
}  // namespace
void* operator new(std::size_t n) {
  if (g_armed.load()) ++g_allocs;
  void* p = std::malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

double t0() {
  double t = 0;
  bv::parse_iso8601("2026-12-14T00:00:00Z", t);
  return t;
}
bins::hal::UtcNs ns(double s) { return static_cast<bins::hal::UtcNs>(std::llround(s * 1e9)); }

std::string walker_text(unsigned total, unsigned planes, double alt, double inc, double epoch_s = t0() - 600.0) {
  bv::WalkerParams p;
  p.total = total;
  p.planes = planes;
  p.phasing = 1;
  p.altitude_km = alt;
  p.inclination_deg = inc;
  p.epoch_unix_s = epoch_s;
  static bv::Tle tl[bv::kMaxSatellites];
  EXPECT_EQ(bv::walker_delta(p, tl, bv::kMaxSatellites), bv::WalkerError::kOk);
  std::string s;
  for (unsigned i = 0; i < total; ++i) {
    char a[70], b[70];
    EXPECT_TRUE(bv::format_tle(tl[i], a, b));
    s += std::string(tl[i].name) + "\n" + a + "\n" + b + "\n";
  }
  return s;
}

bv::VisibilityParams params() {
  bv::VisibilityParams p;
  p.enabled = true;
  p.tle_files = {"mem:walker"};
  p.stations = {{"EQ", 0.0, -40.0, 0.0, 5.0}, {"NORTH", 78.2, 15.4, 100.0, 10.0}};
  p.flags = {{"WALKER-001-001", "EQ", 3},
             {"WALKER-002-003", "EQ", 3},
             {"WALKER-003-005", "NORTH", 7},
             {"WALKER-001-002", "NORTH", 31}};
  p.horizon_h = 24.0;
  p.refresh_lead_h = 12.0;
  return p;
}

struct Fixture {
  bv::VisibilityFlagSource src;
};

std::string load(const std::string& toml_text, bv::VisibilityParams& p, const char* source = "test.toml") {
  auto res = toml::parse(toml_text);
  if (!res) return "toml parse error";
  bins::config::ErrorSink err;
  err.source = source;
  bins::config::TableReader root(&res.table(), "", err);
  bv::load_visibility_section(root, p);
  return err.message;
}

}  // namespace

TEST(VisibilityConfig, LoadsAllKeys) {
  bv::VisibilityParams p;
  const std::string e = load(R"(
[visibility]
enabled = true
tle_files = ["a.tle", "b.tle"]
horizon_h = 48
refresh_lead_h = 6
max_propagations_per_service = 250
propagation_cost_ns = 3000
[[visibility.station]]
name = "EQ"
lat_deg = 0.5
lon_deg = -40
alt_m = 12
mask_deg = 7.5
[[visibility.flag]]
satellite = "SAT-1"
station = "EQ"
bit = 31
)",
                             p);
  ASSERT_EQ(e, "");
  EXPECT_TRUE(p.enabled);
  ASSERT_EQ(p.tle_files.size(), 2u);
  EXPECT_DOUBLE_EQ(p.horizon_h, 48.0);
  EXPECT_DOUBLE_EQ(p.refresh_lead_h, 6.0);
  EXPECT_EQ(p.max_propagations_per_service, 250u);
  ASSERT_EQ(p.stations.size(), 1u);
  EXPECT_DOUBLE_EQ(p.stations[0].mask_deg, 7.5);
  ASSERT_EQ(p.flags.size(), 1u);
  EXPECT_EQ(p.flags[0].bit, 31u);
}

TEST(VisibilityConfig, RejectsBadValues) {
  const char* base =
      "[visibility]\nenabled = true\ntle_files = [\"a\"]\n"
      "[[visibility.station]]\nname = \"EQ\"\nlat_deg = 0\nlon_deg = 0\n";
  struct C {
    const char* extra;
    const char* key;
  };
  const C cases[] = {
      {"[[visibility.flag]]\nsatellite = \"S\"\nstation = \"EQ\"\nbit = 32\n", "visibility.flag[0].bit"},
      {"[[visibility.flag]]\nsatellite = \"S\"\nstation = \"XX\"\nbit = 1\n", "visibility.flag[0].station"},
      {"[[visibility.flag]]\nsatellite = \"S\"\nbit = 1\n", "visibility.flag[0].station"},
      {"[[visibility.station]]\nname = \"EQ\"\nlat_deg = 1\nlon_deg = 1\n", "visibility.station[1].name"},
      {"[[visibility.station]]\nname = \"B\"\nlat_deg = 91\nlon_deg = 1\n", "visibility.station[1].lat_deg"},
  };
  for (const C& c : cases) {
    bv::VisibilityParams p;
    const std::string e = load(std::string(base) + c.extra, p);
    EXPECT_NE(e.find(c.key), std::string::npos) << c.extra << " -> " << e;
    EXPECT_FALSE(p.enabled) << "nothing half-applied";
  }
  bv::VisibilityParams p;
  EXPECT_NE(load("[visibility]\nhorizon_h = 0.5\n", p).find("horizon_h"), std::string::npos);
  EXPECT_NE(load("[visibility]\nhorizon_h = 10\nrefresh_lead_h = 10\n", p).find("refresh_lead_h"), std::string::npos);
  EXPECT_NE(load("[visibility]\nbogus = 1\n", p).find("bogus"), std::string::npos);
  EXPECT_NE(load("[visibility]\nenabled = true\n", p).find("tle_files"), std::string::npos);
  EXPECT_EQ(load("[other]\n", p), "") << "absent section keeps defaults";
  EXPECT_NE(load("[visibility]\nmax_tle_age_h = 0.5\n", p).find("max_tle_age_h"), std::string::npos);
  EXPECT_NE(load("[visibility]\nmax_tle_age_h = 9000\n", p).find("max_tle_age_h"), std::string::npos);
}

TEST(VisibilityConfig, TleFilesRelativeToTheConfigFile) {
  bv::VisibilityParams p;
  ASSERT_EQ(load("[visibility]\ntle_files = [\"a.tle\", \"/abs/b.tle\", \"sub/c.tle\"]\nmax_tle_age_h = 24\n", p,
                 "/etc/bins/bins.toml"),
            "");
  ASSERT_EQ(p.tle_files.size(), 3u);
  EXPECT_EQ(p.tle_files[0], "/etc/bins/a.tle");
  EXPECT_EQ(p.tle_files[1], "/abs/b.tle");
  EXPECT_EQ(p.tle_files[2], "/etc/bins/sub/c.tle");
  EXPECT_DOUBLE_EQ(p.max_tle_age_h, 24.0);
  bv::VisibilityParams q;
  ASSERT_EQ(load("[visibility]\ntle_files = [\"a.tle\"]\n", q, "bins.toml"), "");
  EXPECT_EQ(q.tle_files[0], "a.tle") << "config in the working directory: unchanged";
}

// Under qemu-user the reference scan (every satellite at a 1 s step) takes
// most of a minute over 24 h: cross trees check BINS_TEST_SPAN_SCALE of it.
#ifndef BINS_TEST_SPAN_SCALE
#define BINS_TEST_SPAN_SCALE 1.0
#endif

TEST(VisibilityFlagSource, FlagsMatchAnIndependentScan) {
  auto f = std::make_unique<Fixture>();
  const auto p = params();
  const auto rep = f->src.init(p, {walker_text(24, 3, 1414.0, 52.0)}, ns(t0()));
  ASSERT_TRUE(rep.ok) << rep.error;
  EXPECT_TRUE(rep.warnings.empty());
  EXPECT_EQ(f->src.pair_count(), 4u);

  // Reference: scan over the same horizon (or its scaled start), all satellites, both stations.
  const double span_s = 86400.0 * BINS_TEST_SPAN_SCALE;
  auto sched = std::make_unique<bv::Scheduler>();
  auto wl = std::make_unique<bv::WindowList>();
  const auto& con = f->src.constellation();
  bv::Station st[2];
  bv::make_station("EQ", 0.0, -40.0, 0.0, 5.0, st[0]);
  bv::make_station("NORTH", 78.2, 15.4, 100.0, 10.0, st[1]);
  ASSERT_EQ(sched->bind(&con, st, 2), bv::ScheduleStatus::kOk);
  ASSERT_EQ(sched->scan(t0(), t0() + span_s, *wl), bv::ScheduleStatus::kOk);
  // Each flag's windows, selected once (the check below queries ~12,000 times).
  struct FlagWindows {
    std::uint32_t bit;
    std::vector<bv::Window> windows;
  };
  std::vector<FlagWindows> by_flag;
  for (const auto& fl : p.flags) {
    by_flag.push_back({fl.bit, {}});
    for (std::size_t i = 0; i < wl->size(); ++i) {
      const bv::Window& w = (*wl)[i];
      if (std::string(con.sat(w.sat).tle.name) == fl.satellite && std::string(st[w.station].name) == fl.station)
        by_flag.back().windows.push_back(w);
    }
  }
  auto expected = [&](double t, bool& near_edge) {
    std::uint32_t m = 0;
    near_edge = false;
    for (const auto& fw : by_flag) {
      for (const bv::Window& w : fw.windows) {
        if (std::fabs(t - w.aos_s) < 0.02 || std::fabs(t - w.los_s) < 0.02) near_edge = true;
        if (t >= w.aos_s && t < w.los_s) m |= 1u << fw.bit;
      }
    }
    return m;
  };
  int ones = 0, checked = 0;
  for (double t = t0(); t < t0() + span_s; t += 7.3) {
    bool edge = false;
    const std::uint32_t e = expected(t, edge);
    if (edge) continue;
    bool valid = false;
    const std::uint32_t got = f->src.flags(ns(t), valid);
    ASSERT_TRUE(valid);
    ASSERT_EQ(got, e) << "t=" << t - t0();
    ones += got != 0;
    ++checked;
  }
  EXPECT_GT(ones, 100 * BINS_TEST_SPAN_SCALE);
  EXPECT_GT(checked, 10000 * BINS_TEST_SPAN_SCALE);
  bool valid = true;
  EXPECT_EQ(f->src.flags(ns(t0() - 1.0), valid), 0u);
  EXPECT_FALSE(valid);
  EXPECT_EQ(f->src.flags(ns(t0() + 86400.0 + 1.0), valid), 0u);
  EXPECT_FALSE(valid);
  // Time going backwards re-seeks (counted) and stays correct.
  bool edge = false;
  const std::uint32_t e = expected(t0() + 100.0, edge);
  EXPECT_EQ(f->src.flags(ns(t0() + 100.0), valid), e);
  EXPECT_GE(f->src.counters().backward_seeks, 1u);
}

TEST(VisibilityFlagSource, SlicedRefreshAt25HzWithoutAllocation) {
  auto f = std::make_unique<Fixture>();
  auto p = params();
  p.max_propagations_per_service = 200;
  ASSERT_TRUE(f->src.init(p, {walker_text(24, 3, 1414.0, 52.0)}, ns(t0())).ok);
  const double start_stop = f->src.active_stop_s();
  // Run the 25 Hz loop from 11 h 59 min to 13 h (the refresh starts at 12 h).
  const double a = t0() + 12 * 3600.0 - 60.0, b = t0() + 13 * 3600.0;
  long ticks = 0, invalid = 0;
  g_allocs = 0;
  g_armed = true;
  for (double t = a; t < b; t += 0.04, ++ticks) {
    bool valid = false;
    (void)f->src.flags(ns(t), valid);
    invalid += !valid;
    f->src.service(ns(t), 2'000'000);  // 2 ms budget per tick
  }
  g_armed = false;
  EXPECT_EQ(g_allocs.load(), 0) << "flags()/service() allocated";
  EXPECT_EQ(invalid, 0);
  const auto& c = f->src.counters();
  EXPECT_EQ(c.refreshes_started, 2u);
  EXPECT_EQ(c.refreshes_completed, 2u);
  EXPECT_GT(f->src.active_stop_s(), start_stop + 11 * 3600.0);
  // Bounded work per tick: allowance (200) plus at most one slice.
  EXPECT_LE(c.max_service_propagations, 200u + c.max_slice_propagations);
  std::printf("[ flags ] %ld ticks, %llu slices, worst slice %llu propagations, worst service() %llu propagations\n",
              ticks, static_cast<unsigned long long>(c.slices),
              static_cast<unsigned long long>(c.max_slice_propagations),
              static_cast<unsigned long long>(c.max_service_propagations));
}

TEST(VisibilityFlagSource, BadEntriesAreRejectedAndReported) {
  auto f = std::make_unique<Fixture>();
  auto p = params();
  std::string text = walker_text(24, 3, 1414.0, 52.0);
  // Corrupt WALKER-001-002's line 2 checksum.
  const std::size_t at = text.find("WALKER-001-002");
  const std::size_t l2 = text.find("\n2 ", at) + 1;
  text[l2 + 68] = text[l2 + 68] == '0' ? '1' : '0';
  const auto rep = f->src.init(p, {text}, ns(t0()));
  ASSERT_TRUE(rep.ok) << rep.error;
  ASSERT_GE(rep.warnings.size(), 2u);
  EXPECT_NE(rep.warnings[0].find("checksum"), std::string::npos) << rep.warnings[0];
  EXPECT_NE(rep.warnings[1].find("WALKER-001-002"), std::string::npos) << rep.warnings[1];
  EXPECT_EQ(f->src.pair_count(), 3u);
  EXPECT_EQ(f->src.constellation().size(), 23u);

  auto p2 = params();
  p2.flags.push_back({"WALKER-001-001", "NOWHERE", 1});
  EXPECT_FALSE(f->src.init(p2, {walker_text(24, 3, 1414.0, 52.0)}, ns(t0())).ok);
  auto p3 = params();
  EXPECT_FALSE(f->src.init(p3, {"garbage\n"}, ns(t0())).ok);
  auto p4 = params();
  p4.stations[1].lat_deg = 95.0;
  const auto r4 = f->src.init(p4, {walker_text(24, 3, 1414.0, 52.0)}, ns(t0()));
  EXPECT_FALSE(r4.ok);
  EXPECT_NE(r4.error.find("latitude"), std::string::npos) << r4.error;
}

TEST(VisibilityFlagSource, DisabledGivesValidZero) {
  auto f = std::make_unique<Fixture>();
  bv::VisibilityParams p;
  ASSERT_TRUE(f->src.init(p, {}, ns(t0())).ok);
  bool valid = false;
  EXPECT_EQ(f->src.flags(ns(t0()), valid), 0u);
  EXPECT_TRUE(valid);
}

// --- TLE updates in service and TLE age ---------------------------------------

namespace {

// Keeps the last message in a fixed buffer (no allocation when armed).
class LastWarning final : public bins::WarningSink {
 public:
  void warn(const char* m) override {
    std::snprintf(last, sizeof last, "%s", m);
    ++n;
  }
  char last[512] = {};
  int n = 0;
};

// One file per test: ctest runs the cases of this binary in parallel.
std::string tmp_path(const char* name) {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "/bins_vis_" + t->test_suite_name() + "." + t->name() + "." + name;
}

void write_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".new";
  std::ofstream(tmp, std::ios::binary) << text;
  ASSERT_EQ(std::rename(tmp.c_str(), path.c_str()), 0);  // atomic replacement, as documented
}

// Line `n` (1-based) of `text`, changed by `edit`, with its checksum recomputed when `fix`.
template <typename F>
std::string edit_line(std::string text, int n, F&& edit, bool fix = true) {
  std::size_t b = 0;
  for (int k = 1; k < n; ++k) b = text.find('\n', b) + 1;
  const std::size_t e = text.find('\n', b);
  std::string line = text.substr(b, e - b);
  edit(line);
  if (fix && line.size() == 69) line[68] = static_cast<char>('0' + bv::tle_checksum(line.data(), 68));
  return text.replace(b, e - b, line);
}

struct Update {
  bv::VisibilityFlagSource src;
  LastWarning sink;
  std::string path = tmp_path("set.tle");
  double t = t0();
  long ticks = 0, invalid = 0, calls_for_update = 0;
  bv::VisibilityParams params_for(const std::string& text, double max_age_h = 72.0) {
    write_file(path, text);
    auto p = params();
    p.tle_files = {path};
    p.max_tle_age_h = max_age_h;
    return p;
  }
  void tick() {
    bool valid = false;
    (void)src.flags(ns(t), valid);
    invalid += !valid;
    src.service(ns(t), 2'000'000);
    t += 0.04;
    ++ticks;
  }
  // Requests an update and runs 25 Hz ticks until it is over (bounded).
  void update(const std::string& text) {
    write_file(path, text);
    src.request_reload();
    calls_for_update = 0;
    for (int k = 0; k < 5000 && src.reload_in_progress(); ++k, ++calls_for_update) tick();
  }
};

double first_epoch(const bv::VisibilityFlagSource& s) { return bv::tle_epoch_unix_s(s.constellation().sat(0).tle); }

}  // namespace

TEST(VisibilityTleUpdate, SwapDuringA25HzRunWithoutAllocationOrInvalidTick) {
  auto u = std::make_unique<Update>();
  const std::string a = walker_text(24, 3, 1414.0, 52.0, t0() - 600.0);
  const std::string b = walker_text(24, 3, 1414.0, 52.0, t0() - 300.0);  // every pass ~5 min earlier
  auto p = u->params_for(a);
  ASSERT_TRUE(u->src.init(p, {a}, ns(t0()), &u->sink).ok);
  // Reference windows of both sets over the first 3 h (independent scan).
  auto windows = [&](const std::string& text, std::vector<std::pair<double, double>>& on, std::uint32_t bit) {
    auto f = std::make_unique<Fixture>();
    auto q = params();
    EXPECT_TRUE(f->src.init(q, {text}, ns(t0())).ok);
    auto sched = std::make_unique<bv::Scheduler>();
    auto wl = std::make_unique<bv::WindowList>();
    bv::Station st[2];
    bv::make_station("EQ", 0.0, -40.0, 0.0, 5.0, st[0]);
    bv::make_station("NORTH", 78.2, 15.4, 100.0, 10.0, st[1]);
    const auto& con = f->src.constellation();
    ASSERT_EQ(sched->bind(&con, st, 2), bv::ScheduleStatus::kOk);
    ASSERT_EQ(sched->scan(t0(), t0() + 3 * 3600.0, *wl), bv::ScheduleStatus::kOk);
    for (const auto& fl : q.flags)
      for (std::size_t i = 0; i < wl->size(); ++i) {
        const bv::Window& w = (*wl)[i];
        if (fl.bit == bit && fl.satellite == con.sat(w.sat).tle.name && fl.station == st[w.station].name)
          on.emplace_back(w.aos_s, w.los_s);
      }
  };
  std::vector<std::pair<double, double>> on_a, on_b;
  windows(a, on_a, 3);
  windows(b, on_b, 3);
  ASSERT_FALSE(on_b.empty());
  auto expect_bit = [](const std::vector<std::pair<double, double>>& on, double t, bool& near) {
    near = false;
    bool v = false;
    for (const auto& w : on) {
      if (std::fabs(t - w.first) < 0.05 || std::fabs(t - w.second) < 0.05) near = true;
      v = v || (t >= w.first && t < w.second);
    }
    return v;
  };
  write_file(u->path, b);  // replaced on disk: nothing changes until the request
  g_allocs = 0;
  g_armed = true;
  int mismatches_a = 0, mismatches_b = 0, checked_b = 0, on_seen = 0;
  bool requested = false;
  long swap_tick = -1;
  for (; u->t < t0() + 3 * 3600.0;) {
    if (!requested && u->t >= t0() + 600.0) {
      u->src.request_reload();
      requested = true;
    }
    const bool before = u->src.counters().reloads_accepted == 0;
    bool valid = false;
    const std::uint32_t f = u->src.flags(ns(u->t), valid);
    u->invalid += !valid;
    bool near = false;
    const bool bit = (f >> 3) & 1u;
    if (before) {
      mismatches_a += bit != expect_bit(on_a, u->t, near) && !near;
    } else {
      if (swap_tick < 0) swap_tick = u->ticks;
      const bool e = expect_bit(on_b, u->t, near);
      if (!near) {
        mismatches_b += bit != e;
        ++checked_b;
        on_seen += e;
      }
    }
    u->src.service(ns(u->t), 2'000'000);
    u->t += 0.04;
    ++u->ticks;
  }
  g_armed = false;
  const auto& c = u->src.counters();
  EXPECT_EQ(g_allocs.load(), 0) << "flags()/service()/request_reload() allocated";
  EXPECT_EQ(u->invalid, 0) << "a tick without a valid schedule";
  EXPECT_EQ(c.reloads_requested, 1u);
  EXPECT_EQ(c.reloads_accepted, 1u);
  EXPECT_EQ(c.reloads_rejected, 0u) << u->src.last_reload_error();
  EXPECT_NEAR(first_epoch(u->src), t0() - 300.0, 1e-3) << "set B in service (epochs written to 1e-8 day)";
  EXPECT_EQ(mismatches_a, 0) << "before the swap the flags follow set A";
  EXPECT_EQ(mismatches_b, 0) << "after the swap the flags follow set B";
  EXPECT_GT(checked_b, 100000);
  EXPECT_GT(on_seen, 1000);
  EXPECT_GE(c.reload_read_slices, 2u) << "open, reads and EOF are separate slices";
  EXPECT_GE(c.reload_parse_slices, 1u);
  EXPECT_LE(c.max_service_propagations, 400u + c.max_slice_propagations) << "bounded work per tick";
  EXPECT_NE(std::string(u->sink.last).find("TLE update taken: 24 satellites, 4 flag pairs"), std::string::npos)
      << u->sink.last;
  const long ticks_taken = swap_tick - static_cast<long>(600.0 / 0.04);
  EXPECT_GT(ticks_taken, 3);
  EXPECT_LT(ticks_taken, 200) << "the update completes within a few seconds of 25 Hz slices";
  std::printf(
      "[ update ] swap %ld ticks after the request; %llu read + %llu parse slices, %llu bytes, worst "
      "service() %llu propagations\n",
      ticks_taken, static_cast<unsigned long long>(c.reload_read_slices),
      static_cast<unsigned long long>(c.reload_parse_slices), static_cast<unsigned long long>(c.reload_bytes),
      static_cast<unsigned long long>(c.max_service_propagations));
}

TEST(VisibilityTleUpdate, EveryBadFileKeepsTheOldSetAndNamesLineAndField) {
  const std::string good = walker_text(24, 3, 1414.0, 52.0);
  // Line numbers in `good`: TLE k (0-based) = name 3k+1, line 1 3k+2, line 2 3k+3.
  struct Case {
    const char* name;
    std::string text;  // empty: special (see below)
    const char* expect;
  };
  std::string big(bv::kMaxTleTextBytes, '#');
  big += "\n" + good;
  std::string many = walker_text(24, 3, 1414.0, 52.0);
  {  // 264 satellites: 11 copies with distinct names and catalogue numbers
    std::string m;
    for (int c = 0; c < 11; ++c) {
      std::string x = walker_text(24, 3, 1414.0, 52.0);
      for (std::size_t at = x.find("WALKER-"); at != std::string::npos; at = x.find("WALKER-", at + 1))
        x[at] = "ABCDEFGHIJK"[c];
      m += x;
    }
    many = m;
  }
  // WALKER-001-001 lowered to 16.3 rev/day with a huge drag term: decays a few hours in.
  const std::string decaying = edit_line(edit_line(good, 2, [](std::string& l) { l.replace(53, 8, " 99999+0"); }), 3,
                                         [](std::string& l) { l.replace(52, 11, "16.30000000"); });
  const Case cases[] = {
      {"checksum",
       edit_line(
           good, 9, [](std::string& l) { l[68] = l[68] == '0' ? '1' : '0'; }, false),
       ":9: TLE line 2, field 'checksum': checksum mismatch"},
      {"field range", edit_line(good, 6, [](std::string& l) { l.replace(8, 8, "198.0000"); }),
       ":6: TLE line 2, field 'inclination': field out of range"},
      {"field format", edit_line(good, 5, [](std::string& l) { l.replace(18, 2, "x6"); }),
       ":5: TLE line 1, field 'epoch year': malformed field"},
      {"missing line", good.substr(0, good.rfind("\n2 ") + 1), ":72: TLE line 2, field 'line': missing line"},
      {"duplicate", good + good.substr(0, good.find("\n2 ") + 71), ":74: duplicate satellite 'WALKER-001-001'"},
      {"unknown mapped satellite", good.substr(0, good.find("WALKER-003-005")),
       "visibility.flag[2]: satellite 'WALKER-003-005' (flag bit 7) is not in the new TLE files"},
      {"too many satellites", many, "more than 256 satellites"},
      {"too large", big, "bytes, more than the"},
      {"empty", "# nothing here\n", "no TLE in the files"},
      {"SGP4 epoch error", edit_line(good, 3, [](std::string& l) { l.replace(26, 7, "9990000"); }),
       ":2: satellite 'WALKER-001-001': SGP4 rejects the elements at epoch"},
      {"decays inside the horizon", decaying, "satellite 'WALKER-001-001' cannot be propagated at"},
      {"unreadable", "", ": cannot open: no such file"},
      {"not a regular file", "", ": not a regular file"},
  };
  auto u = std::make_unique<Update>();
  ASSERT_TRUE(u->src.init(u->params_for(good), {good}, ns(t0()), &u->sink).ok);
  const double epoch = first_epoch(u->src);
  std::uint64_t rejected = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    if (std::string(c.name) == "unreadable") {
      std::remove(u->path.c_str());
      u->src.request_reload();
      for (int k = 0; k < 100 && u->src.reload_in_progress(); ++k) u->tick();
    } else if (std::string(c.name) == "not a regular file") {
      std::remove(u->path.c_str());
      ASSERT_EQ(::mkfifo(u->path.c_str(), 0600), 0);  // must not block the loop
      u->src.request_reload();
      for (int k = 0; k < 100 && u->src.reload_in_progress(); ++k) u->tick();
      std::remove(u->path.c_str());
    } else {
      u->update(c.text);
    }
    EXPECT_FALSE(u->src.reload_in_progress());
    std::printf("[ reject ] %-26s %s\n", c.name, u->src.last_reload_error());
    EXPECT_EQ(u->src.counters().reloads_rejected, ++rejected);
    EXPECT_EQ(u->src.counters().reloads_accepted, 0u);
    EXPECT_NE(std::string(u->src.last_reload_error()).find(c.expect), std::string::npos) << u->src.last_reload_error();
    EXPECT_NE(std::string(u->sink.last).find("TLE update rejected, the 24-satellite set in service is kept"),
              std::string::npos)
        << u->sink.last;
    EXPECT_EQ(u->src.constellation().size(), 24u);
    EXPECT_DOUBLE_EQ(first_epoch(u->src), epoch);
    EXPECT_EQ(u->src.pair_count(), 4u);
    u->t += 1.0;  // past the warning rate limit
  }
  EXPECT_EQ(u->invalid, 0);
  // The old set still serves flags that match a fresh init on the good file.
  auto ref = std::make_unique<Fixture>();
  ASSERT_TRUE(ref->src.init(params(), {good}, ns(t0())).ok);
  for (double t = u->t; t < u->t + 3600.0; t += 5.0) {
    bool v1 = false, v2 = false;
    ASSERT_EQ(u->src.flags(ns(t), v1), ref->src.flags(ns(t), v2)) << t - t0();
    ASSERT_TRUE(v1 && v2);
  }
  // And a good file after all that is taken.
  u->update(walker_text(24, 3, 1414.0, 52.0, t0() - 120.0));
  EXPECT_EQ(u->src.counters().reloads_accepted, 1u) << u->src.last_reload_error();
  EXPECT_NEAR(first_epoch(u->src), t0() - 120.0, 1e-3);
}

TEST(VisibilityTleUpdate, RequestsDuringAnUpdateAreCoalescedAndARefreshIsSuperseded) {
  auto u = std::make_unique<Update>();
  auto p = u->params_for(walker_text(24, 3, 1414.0, 52.0));
  p.horizon_h = 2.0;
  p.refresh_lead_h = 1.0;
  ASSERT_TRUE(u->src.init(p, {walker_text(24, 3, 1414.0, 52.0)}, ns(t0())).ok);
  u->t = t0() + 3600.0 + 1.0;  // a horizon refresh starts at the next service()
  u->tick();
  ASSERT_TRUE(u->src.refreshing());
  write_file(u->path, walker_text(24, 3, 1414.0, 52.0, t0() - 60.0));
  u->src.request_reload();
  u->tick();
  u->src.request_reload();  // during the update: one more after it
  u->src.request_reload();
  for (int k = 0; k < 5000 && u->src.reload_in_progress(); ++k) u->tick();
  const auto& c = u->src.counters();
  EXPECT_EQ(c.refreshes_aborted, 1u);
  EXPECT_EQ(c.reloads_requested, 3u);
  EXPECT_EQ(c.reloads_coalesced, 1u);
  EXPECT_EQ(c.reloads_accepted, 2u);
  EXPECT_EQ(u->invalid, 0);
  EXPECT_GT(u->src.active_stop_s(), u->t + 1.5 * 3600.0) << "the update's schedule starts at the update";
}

TEST(VisibilityTleAge, StaleTleRaisesHealthAndWarnsRateLimitedFlagsStillPublished) {
  auto u = std::make_unique<Update>();
  const std::string text = walker_text(24, 3, 1414.0, 52.0, t0() - 600.0);
  ASSERT_TRUE(u->src.init(u->params_for(text, 1.0), {text}, ns(t0()), &u->sink).ok);
  u->tick();
  EXPECT_EQ(u->src.stale_mask(), 0u);
  EXPECT_EQ(u->src.health(), 0u);
  // Epoch t0 - 600 s, limit 1 h: stale from t0 + 3000 s.
  u->t = t0() + 2999.0;
  u->tick();
  EXPECT_EQ(u->src.stale_mask(), 0u);
  EXPECT_EQ(u->sink.n, 0);
  u->t = t0() + 3001.5;
  u->tick();
  EXPECT_EQ(u->src.stale_mask(), (1u << 3) | (1u << 7) | (1u << 31)) << "every mapped bit";
  EXPECT_EQ(u->src.health(), bins::health_mask(bins::kHealthTleStale));
  ASSERT_EQ(u->sink.n, 1);
  EXPECT_NE(std::string(u->sink.last).find("is 1.0 h old (limit 1.0 h): flags 0x80000088"), std::string::npos)
      << u->sink.last;
  // Rate limit: nothing more for kStaleWarnIntervalS, then again (with the count).
  // The flags are those of the same set without an age limit.
  auto ref = std::make_unique<Fixture>();
  ASSERT_TRUE(ref->src.init(params(), {text}, ns(t0())).ok);
  for (int k = 0; k < 25 * 599; ++k) {
    bool valid = false, v2 = false;
    ASSERT_EQ(u->src.flags(ns(u->t), valid), ref->src.flags(ns(u->t), v2));
    ASSERT_TRUE(valid);
    u->src.service(ns(u->t), 2'000'000);
    u->t += 0.04;
  }
  EXPECT_EQ(u->sink.n, 1);
  std::uint32_t seen = 0;
  for (double t = u->t; t < t0() + 6 * 3600.0; t += 5.0) {
    bool valid = false;
    seen |= u->src.flags(ns(t), valid);
  }
  EXPECT_NE(seen, 0u) << "flags of the stale set are still published";
  u->t += 2.0;
  u->tick();
  EXPECT_EQ(u->sink.n, 2);
  EXPECT_NE(std::string(u->sink.last).find("similar suppressed"), std::string::npos) << u->sink.last;
  // A fresh set clears it.
  u->update(walker_text(24, 3, 1414.0, 52.0, u->t - 60.0));
  u->tick();
  EXPECT_EQ(u->src.counters().reloads_accepted, 1u) << u->src.last_reload_error();
  EXPECT_EQ(u->src.stale_mask(), 0u);
  EXPECT_EQ(u->src.health(), 0u);
}

TEST(VisibilityTleAge, EpochFarInTheFutureIsStaleTooAndInitReportsIt) {
  auto u = std::make_unique<Update>();
  const std::string text = walker_text(24, 3, 1414.0, 52.0, t0() + 2 * 3600.0);
  const auto rep = u->src.init(u->params_for(text, 1.0), {text}, ns(t0()), &u->sink);
  ASSERT_TRUE(rep.ok) << rep.error;
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_NE(rep.warnings[0].find("is 2.0 h in the future (limit 1.0 h)"), std::string::npos) << rep.warnings[0];
  EXPECT_EQ(u->src.health(), bins::health_mask(bins::kHealthTleStale));
  u->tick();
  EXPECT_EQ(u->sink.n, 0) << "init reported it; the sink gets it after the interval";
}
