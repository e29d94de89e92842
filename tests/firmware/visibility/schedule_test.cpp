// fast vs scan on the scenario list; every window must match to
// <= 10 ms at AOS and LOS, with the same clipping, and no pruning bound may
// be found exceeded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bins/visibility/constellation.hpp"
#include "bins/visibility/schedule.hpp"

namespace bv = bins::visibility;

namespace {

double t0() {
  double t = 0;
  bv::parse_iso8601("2026-12-14T00:00:00Z", t);
  return t;
}

bv::Tle make_tle(const char* name, unsigned satnum, double incl, double raan, double ecc, double argp, double ma,
                 double n_rev_day, double bstar = 0.0) {
  bv::Tle t;
  std::snprintf(t.name, sizeof t.name, "%s", name);
  t.has_name = true;
  t.satnum = satnum;
  bv::unix_to_year_day(t0() - 3600.0, t.epoch_year, t.epoch_day);
  t.inclination_deg = incl;
  t.raan_deg = raan;
  t.eccentricity = ecc;
  t.arg_perigee_deg = argp;
  t.mean_anomaly_deg = ma;
  t.mean_motion_rev_per_day = n_rev_day;
  t.bstar_per_er = bstar;
  return t;
}

struct World {
  bv::Constellation con;
  bv::Scheduler sched;
  bv::WindowList fast, scan;
  std::vector<bv::Station> st;
};

// Three stations (equator, 45 N, 78 N), each with masks 0, 5 and 10 deg.
void add_stations(World& w) {
  const double lat[3] = {0.0, 45.0, 78.2};
  const double lon[3] = {-40.0, 10.0, 15.4};
  const double mask[3] = {0.0, 5.0, 10.0};
  for (int i = 0; i < 3; ++i)
    for (int m = 0; m < 3; ++m) {
      bv::Station s;
      char name[32];
      std::snprintf(name, sizeof name, "S%d-M%d", i, static_cast<int>(mask[m]));
      ASSERT_EQ(bv::make_station(name, lat[i], lon[i], 100.0 * i, mask[m], s), bv::StationError::kOk);
      w.st.push_back(s);
    }
}

// Cross trees run this suite under qemu-user, where the long fast-vs-scan
// spans take minutes per case: there they cover BINS_TEST_SPAN_SCALE of the
// span (and of the expected window count). Same code and checks; the host
// and sanitizer builds run the full spans.
#ifndef BINS_TEST_SPAN_SCALE
#define BINS_TEST_SPAN_SCALE 1.0
#endif

void compare(World& w, double full_hours, std::size_t full_min_windows, double* ratio = nullptr) {
  const double k = full_hours > 6.0 ? BINS_TEST_SPAN_SCALE : 1.0;
  const double hours = full_hours * k;
  const auto min_windows = static_cast<std::size_t>(std::ceil(static_cast<double>(full_min_windows) * k));
  w.con.group();
  ASSERT_EQ(w.sched.bind(&w.con, w.st.data(), w.st.size()), bv::ScheduleStatus::kOk);
  const double a = t0(), b = t0() + hours * 3600.0;
  w.sched.reset_counters();
  ASSERT_EQ(w.sched.fast(a, b, w.fast), bv::ScheduleStatus::kOk);
  const auto cf = w.sched.counters();
  w.sched.reset_counters();
  ASSERT_EQ(w.sched.scan(a, b, w.scan), bv::ScheduleStatus::kOk);
  const auto cs = w.sched.counters();
  EXPECT_EQ(cf.margin_violations, 0u);
  EXPECT_EQ(cs.margin_violations, 0u);
  ASSERT_EQ(w.fast.size(), w.scan.size());
  EXPECT_GE(w.fast.size(), min_windows);
  double worst = 0.0;
  for (std::size_t i = 0; i < w.fast.size(); ++i) {
    const bv::Window& f = w.fast[i];
    const bv::Window& s = w.scan[i];
    ASSERT_EQ(f.sat, s.sat) << i;
    ASSERT_EQ(f.station, s.station) << i;
    EXPECT_LE(std::fabs(f.aos_s - s.aos_s), 0.010) << w.con.sat(f.sat).tle.name << " " << w.st[f.station].name;
    EXPECT_LE(std::fabs(f.los_s - s.los_s), 0.010) << w.con.sat(f.sat).tle.name << " " << w.st[f.station].name;
    worst = std::max({worst, std::fabs(f.aos_s - s.aos_s), std::fabs(f.los_s - s.los_s)});
    EXPECT_EQ(f.aos_clipped, s.aos_clipped);
    EXPECT_EQ(f.los_clipped, s.los_clipped);
    // Near the zenith asin(el) is ill-conditioned: max elevation agrees to 0.01 deg.
    EXPECT_NEAR(f.max_el_deg, s.max_el_deg, 1e-2);
    EXPECT_GE(f.max_el_deg, w.st[f.station].mask_deg - 1e-6);
    EXPECT_LE(f.aos_s, f.max_el_time_s + 1e-6);
    EXPECT_LE(f.max_el_time_s, f.los_s + 1e-6);
  }
  EXPECT_LT(cf.propagations, cs.propagations);
  if (ratio != nullptr) *ratio = static_cast<double>(cs.propagations) / static_cast<double>(cf.propagations);
  std::printf("[ schedule ] %zu windows, worst |fast-scan| %.4f s, propagations fast %llu scan %llu (x%.1f)\n",
              w.fast.size(), worst, static_cast<unsigned long long>(cf.propagations),
              static_cast<unsigned long long>(cs.propagations),
              static_cast<double>(cs.propagations) / static_cast<double>(cf.propagations));
}

void add(World& w, const bv::Tle& t) {
  bv::Sgp4Error e;
  ASSERT_EQ(w.con.add(t, e), bv::AddStatus::kOk) << t.name << " " << bv::to_string(e);
}

void add_walker(World& w, unsigned total, unsigned planes, unsigned f, double alt, double inc) {
  bv::WalkerParams p;
  p.total = total;
  p.planes = planes;
  p.phasing = f;
  p.altitude_km = alt;
  p.inclination_deg = inc;
  p.epoch_unix_s = t0() - 600.0;
  bv::Tle tl[bv::kMaxSatellites];
  ASSERT_EQ(bv::walker_delta(p, tl, bv::kMaxSatellites), bv::WalkerError::kOk);
  for (unsigned i = 0; i < total; ++i) add(w, tl[i]);
}

}  // namespace

TEST(Schedule, SingleSatellitesSevenDays) {
  auto w = std::make_unique<World>();
  add_stations(*w);
  add(*w, make_tle("LEO", 90001, 51.64, 120.0, 0.0007, 80.0, 10.0, 15.50, 3e-5));
  add(*w, make_tle("SSO", 90002, 98.20, 30.0, 0.0011, 90.0, 200.0, 14.57, 1e-5));
  add(*w, make_tle("MOLNIYA", 90003, 63.40, 250.0, 0.7400, 270.0, 30.0, 2.00600));
  add(*w, make_tle("GPS", 90004, 55.00, 80.0, 0.0050, 30.0, 300.0, 2.00560));
  compare(*w, 24.0 * 7, 300);
}

TEST(Schedule, Walker24of3At1414km) {
  auto w = std::make_unique<World>();
  add_stations(*w);
  add_walker(*w, 24, 3, 1, 1414.0, 52.0);
  w->con.group();
  EXPECT_EQ(w->con.family_count(), 1u);
  EXPECT_EQ(w->con.family(0).planes, 3u);
  compare(*w, 24.0, 300);
}

TEST(Schedule, IridiumLike66of6) {
  auto w = std::make_unique<World>();
  add_stations(*w);
  add_walker(*w, 66, 6, 2, 780.0, 86.4);
  compare(*w, 24.0, 1000);
}

// The speed case of the README at 24 h: 66 satellites x 3 stations, mask 5.
// Same windows as the 1 s scan, and at least 100x fewer propagations (a
// deterministic count; the time ratio is measured by speed_report.py).
TEST(Schedule, IridiumLike66of6ThreeStationsMask5OneDay) {
  auto w = std::make_unique<World>();
  const double lat[3] = {0.0, 45.0, 78.0}, lon[3] = {0.0, 10.0, 15.0}, alt[3] = {0.0, 200.0, 100.0};
  for (int i = 0; i < 3; ++i) {
    bv::Station s;
    ASSERT_EQ(bv::make_station(i == 0   ? "EQ"
                               : i == 1 ? "MID"
                                        : "NORTH",
                               lat[i], lon[i], alt[i], 5.0, s),
              bv::StationError::kOk);
    w->st.push_back(s);
  }
  add_walker(*w, 66, 6, 2, 780.0, 86.4);
  double ratio = 0;
  compare(*w, 24.0, 1400, &ratio);
  if (BINS_TEST_SPAN_SCALE == 1.0) {  // a reduced span under qemu-user: fixed costs weigh more
    EXPECT_GE(ratio, 100.0) << "fast vs 1 s scan propagations at 24 h";
  }
}

TEST(Schedule, UngroupedSatellitesAreHandledOneByOne) {
  auto w = std::make_unique<World>();
  add_stations(*w);
  // Three planes with uneven RAAN spacing: no family, each satellite alone.
  add(*w, make_tle("U1", 91001, 53.0, 0.0, 0.001, 0.0, 0.0, 15.06));
  add(*w, make_tle("U2", 91002, 53.0, 50.0, 0.001, 0.0, 90.0, 15.06));
  add(*w, make_tle("U3", 91003, 53.0, 170.0, 0.001, 0.0, 180.0, 15.06));
  w->con.group();
  EXPECT_EQ(w->con.family_count(), 3u);
  compare(*w, 24.0, 20);
}

TEST(Schedule, ClippedAtSpanEdges) {
  auto w = std::make_unique<World>();
  add_stations(*w);
  add(*w, make_tle("GEO", 92001, 0.05, 0.0, 0.0002, 0.0, 0.0, 1.00273));
  compare(*w, 6.0, 1);
  bool any = false;
  for (std::size_t i = 0; i < w->fast.size(); ++i) any = any || (w->fast[i].aos_clipped && w->fast[i].los_clipped);
  EXPECT_TRUE(any) << "a geostationary satellite over the equator station spans the whole interval";
}

TEST(Schedule, BadSpanAndInput) {
  auto w = std::make_unique<World>();
  add_stations(*w);
  add(*w, make_tle("LEO", 90001, 51.64, 120.0, 0.0007, 80.0, 10.0, 15.50));
  w->con.group();
  ASSERT_EQ(w->sched.bind(&w->con, w->st.data(), w->st.size()), bv::ScheduleStatus::kOk);
  EXPECT_EQ(w->sched.fast(t0(), t0(), w->fast), bv::ScheduleStatus::kBadSpan);
  EXPECT_EQ(w->sched.scan(t0(), t0() - 1, w->scan), bv::ScheduleStatus::kBadSpan);
  EXPECT_EQ(w->sched.fast(t0(), t0() + 32 * 86400.0, w->fast), bv::ScheduleStatus::kBadSpan);
  EXPECT_EQ(w->sched.fast(t0(), NAN, w->fast), bv::ScheduleStatus::kBadSpan);
  bv::Scheduler s2;
  EXPECT_EQ(s2.bind(&w->con, w->st.data(), 0), bv::ScheduleStatus::kNoInput);
  EXPECT_EQ(s2.bind(&w->con, w->st.data(), 17), bv::ScheduleStatus::kNoInput);
}

TEST(Schedule, DecayDuringSpanIsReported) {
  auto w = std::make_unique<World>();
  add_stations(*w);
  // Very high drag: decays within days of epoch.
  add(*w, make_tle("DECAY", 93001, 51.6, 0.0, 0.0005, 0.0, 0.0, 16.20, 0.05));
  w->con.group();
  ASSERT_EQ(w->sched.bind(&w->con, w->st.data(), w->st.size()), bv::ScheduleStatus::kOk);
  EXPECT_EQ(w->sched.fast(t0(), t0() + 20 * 86400.0, w->fast), bv::ScheduleStatus::kSgp4Error);
  EXPECT_NE(w->sched.fault().error, bv::Sgp4Error::kNone);
  EXPECT_GT(w->sched.fault().t_s, t0());
  EXPECT_EQ(w->sched.scan(t0(), t0() + 20 * 86400.0, w->scan), bv::ScheduleStatus::kSgp4Error);
}

TEST(Schedule, DuplicateNameRejected) {
  bv::Constellation c;
  bv::Sgp4Error e;
  const bv::Tle t = make_tle("A", 1, 51.6, 0, 0.001, 0, 0, 15.5);
  EXPECT_EQ(c.add(t, e), bv::AddStatus::kOk);
  EXPECT_EQ(c.add(t, e), bv::AddStatus::kDuplicateName);
  EXPECT_EQ(c.size(), 1u);
}

TEST(Iso8601, RoundTripAndErrors) {
  double t = 0;
  ASSERT_TRUE(bv::parse_iso8601("2026-12-14T08:24:47.739Z", t));
  char b[25];
  bv::format_iso8601_ms(t, b);
  EXPECT_STREQ(b, "2026-12-14T08:24:47.739Z");
  EXPECT_FALSE(bv::parse_iso8601("2026-13-01T00:00Z", t));
  EXPECT_FALSE(bv::parse_iso8601("2026-02-29T00:00:00Z", t));
  EXPECT_FALSE(bv::parse_iso8601("2026-01-01", t));
  EXPECT_FALSE(bv::parse_iso8601("2026-01-01T00:00:00Zx", t));
  EXPECT_TRUE(bv::parse_iso8601("2024-02-29T23:59:59.5", t));
}

TEST(Station, RangeChecks) {
  bv::Station s;
  EXPECT_EQ(bv::make_station("X", 91, 0, 0, 0, s), bv::StationError::kLatitude);
  EXPECT_EQ(bv::make_station("X", 0, 361, 0, 0, s), bv::StationError::kLongitude);
  EXPECT_EQ(bv::make_station("X", 0, 0, 10000, 0, s), bv::StationError::kHeight);
  EXPECT_EQ(bv::make_station("X", 0, 0, 0, 90, s), bv::StationError::kMask);
  EXPECT_EQ(bv::make_station("", 0, 0, 0, 0, s), bv::StationError::kName);
}

TEST(Grouping, ShellsPlanesAndTolerances) {
  auto c = std::make_unique<bv::Constellation>();
  bv::Sgp4Error e;
  // Walker-like 2 planes x 2 satellites (RAAN 0/180) + an odd inclination + an odd mean motion.
  const bv::Tle s[] = {
      make_tle("A1", 1, 60.0, 0.0, 0.001, 0, 0, 14.0),    make_tle("A2", 2, 60.0, 0.0, 0.001, 0, 180, 14.0),
      make_tle("B1", 3, 60.0, 180.0, 0.001, 0, 90, 14.0), make_tle("B2", 4, 60.02, 180.0, 0.001, 0, 270, 14.0),
      make_tle("C", 5, 61.0, 0.0, 0.001, 0, 0, 14.0),     make_tle("D", 6, 60.0, 0.0, 0.001, 0, 0, 14.1)};
  for (const auto& t : s) ASSERT_EQ(c->add(t, e), bv::AddStatus::kOk);
  c->group();
  ASSERT_EQ(c->family_count(), 3u);
  EXPECT_EQ(c->family(0).planes, 2u);
  EXPECT_EQ(c->family(0).satellites, 4u) << "0.02 deg inclination difference is within tolerance";
  EXPECT_TRUE(c->family(0).shifted);
  EXPECT_EQ(c->sat(2).family, c->sat(0).family);
  EXPECT_NEAR(c->sat(2).raan_offset_rad, bv::kPi, 1e-12);
  EXPECT_NE(c->sat(4).family, c->sat(0).family);
  EXPECT_NE(c->sat(5).family, c->sat(0).family);
  EXPECT_FALSE(c->family(c->sat(4).family).shifted);
}

TEST(Walker, GeneratesTheDeltaPattern) {
  bv::WalkerParams p;
  p.total = 24;
  p.planes = 3;
  p.phasing = 1;
  p.altitude_km = 1414;
  p.inclination_deg = 52;
  p.epoch_unix_s = t0();
  bv::Tle tl[24];
  ASSERT_EQ(bv::walker_delta(p, tl, 24), bv::WalkerError::kOk);
  EXPECT_DOUBLE_EQ(tl[8].raan_deg, 120.0);
  EXPECT_DOUBLE_EQ(tl[9].mean_anomaly_deg, 45.0 + 15.0);  // slot 1 of plane 1: 360/8 + F*360/T
  const double a = 6378.135 + 1414.0;                     // Kepler: n = sqrt(mu / a^3)
  EXPECT_NEAR(tl[0].mean_motion_rev_per_day, std::sqrt(398600.8 / (a * a * a)) * 86400.0 / (2 * bv::kPi), 1e-7);
  EXPECT_STREQ(tl[23].name, "WALKER-003-008");
  p.phasing = 3;
  EXPECT_EQ(bv::walker_delta(p, tl, 24), bv::WalkerError::kPhasing);
  p.phasing = 1;
  p.planes = 5;
  EXPECT_EQ(bv::walker_delta(p, tl, 24), bv::WalkerError::kPlanes);
  p.planes = 3;
  p.altitude_km = 100;
  EXPECT_EQ(bv::walker_delta(p, tl, 24), bv::WalkerError::kAltitude);
  p.altitude_km = 1414;
  EXPECT_EQ(bv::walker_delta(p, tl, 10), bv::WalkerError::kCapacity);
}

// Random orbits (LEO..HEO, any inclination, e up to 0.7) and random stations:
// fast must find exactly the scan's windows (fixed seeds; 24 h each).
class RandomOrbits : public ::testing::TestWithParam<unsigned> {};

TEST_P(RandomOrbits, FastEqualsScan) {
  unsigned s = GetParam() * 2654435761u + 12345u;
  auto rnd = [&s]() {
    s = s * 1664525u + 1013904223u;
    return static_cast<double>(s >> 8) / 16777216.0;
  };
  auto w = std::make_unique<World>();
  for (int k = 0; k < 4; ++k) {
    bv::Station st;
    char name[16];
    std::snprintf(name, sizeof name, "R%d", k);
    ASSERT_EQ(bv::make_station(name, -85.0 + 170.0 * rnd(), -180.0 + 360.0 * rnd(), 3000.0 * rnd(), 15.0 * rnd(), st),
              bv::StationError::kOk);
    w->st.push_back(st);
  }
  for (int k = 0; k < 8; ++k) {
    const double n = 1.0 + 15.0 * rnd();  // rev/day
    const double a = std::cbrt(398600.8 / std::pow(n * 2 * bv::kPi / 86400.0, 2));
    const double emax = std::max(0.0, std::min(0.7, 1.0 - (6378.0 + 250.0) / a));
    char name[16];
    std::snprintf(name, sizeof name, "RND%d", k);
    add(*w, make_tle(name, 94000u + static_cast<unsigned>(k), 180.0 * rnd(), 360.0 * rnd(), emax * rnd(), 360.0 * rnd(),
                     360.0 * rnd(), n));
  }
  compare(*w, 24.0, 1);
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomOrbits, ::testing::Values(1u, 2u, 3u, 4u));  // 1..40 pass too
