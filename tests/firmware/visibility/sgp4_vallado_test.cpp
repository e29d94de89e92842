// Vallado's SGP4 verification set (SGP4-VER.TLE + tcppver.out, shipped by
// Debian's python3-sgp4): every case at every listed time, and the error cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bins/visibility/sgp4.hpp"
#include "bins/visibility/tle.hpp"

namespace bv = bins::visibility;

namespace {

struct RefLine {
  double t, r[3], v[3];
};
struct RefCase {
  std::vector<RefLine> lines;
};

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  if (!f) return out;
  std::string s;
  while (std::getline(f, s)) {
    if (!s.empty() && s.back() == '\r') s.pop_back();
    out.push_back(s);
  }
  return out;
}

// Case order matters (20413 appears twice), so cases are kept in file order.
std::vector<std::pair<long, RefCase>> read_reference(const std::string& path) {
  std::vector<std::pair<long, RefCase>> cases;
  for (const auto& s : read_lines(path)) {
    if (s.find("xx") != std::string::npos) {
      cases.emplace_back(std::stol(s), RefCase{});
      continue;
    }
    if (cases.empty()) continue;
    RefLine l{};
    std::istringstream is(s);
    if (is >> l.t >> l.r[0] >> l.r[1] >> l.r[2] >> l.v[0] >> l.v[1] >> l.v[2]) {
      cases.back().second.lines.push_back(l);
    }
  }
  return cases;
}

}  // namespace

TEST(Sgp4Vallado, MatchesEveryCaseOfTheVerificationSet) {
  const std::string dir = BINS_SGP4_DATA_DIR;
  const auto tle_lines = read_lines(dir + "/SGP4-VER.TLE");
  const auto ref = read_reference(dir + "/tcppver.out");
  ASSERT_FALSE(tle_lines.empty()) << "missing " << dir << "/SGP4-VER.TLE (install python3-sgp4: toolchain/setup.sh)";
  ASSERT_FALSE(ref.empty()) << "missing " << dir << "/tcppver.out (install python3-sgp4: toolchain/setup.sh)";

  // Error codes of the error cases, in file order (Vallado's test report, also
  // asserted by python-sgp4's own test-suite for the C++ library).
  const std::vector<std::pair<long, int>> expected_errors = {{22312, 1}, {28350, 1}, {28872, 6}, {29141, 6},
                                                             {33333, 4}, {33334, 3}, {20413, 6}};
  std::vector<std::pair<long, int>> errors;

  double max_dr = 0.0, max_dv = 0.0;
  std::size_t compared = 0, case_index = 0;
  bv::TleParseOptions opt;
  opt.allow_trailing_text = true;  // start/stop/step after column 69
  opt.verify_checksum = false;     // three synthetic error cases carry bad checksums
  for (std::size_t i = 0; i + 1 < tle_lines.size(); ++i) {
    const std::string& l1 = tle_lines[i];
    if (l1.size() < 2 || l1[0] != '1') continue;
    const std::string& l2 = tle_lines[++i];
    bv::Tle tle;
    const auto pe = bv::parse_tle_lines(nullptr, 0, l1.data(), l1.size(), l2.data(), l2.size(), tle, opt);
    ASSERT_EQ(pe.code, bv::TleError::kOk) << l1 << " field " << pe.field;
    ASSERT_LT(case_index, ref.size());
    const auto& [ref_satnum, rc] = ref[case_index++];
    ASSERT_EQ(static_cast<long>(tle.satnum), ref_satnum);
    double tstart = 0, tend = 0, tstep = 0;
    ASSERT_EQ(std::sscanf(l2.c_str() + 69, "%lf %lf %lf", &tstart, &tend, &tstep), 3) << l2;

    bv::Sgp4 sat;
    const bv::Sgp4Error ie = sat.init(tle);
    // Times in the reference's order: 0, then start..stop by step, then stop.
    std::vector<double> times{0.0};
    double t = tstart;
    while (t <= tend) {
      if (!(t == tstart && tstart == 0.0)) times.push_back(t);
      t += tstep;
    }
    if (t - tend < tstep - 1e-6) times.push_back(tend);

    if (ie != bv::Sgp4Error::kNone) {
      // The reference prints the previous case's state for an epoch failure.
      errors.emplace_back(ref_satnum, static_cast<int>(ie));
      EXPECT_EQ(rc.lines.size(), 1u) << ref_satnum;
      continue;
    }
    std::size_t k = 0;
    for (double tt : times) {
      bv::Vec3d r, v;
      const bv::Sgp4Error e = sat.propagate(tt, r, v);
      if (e != bv::Sgp4Error::kNone) {
        errors.emplace_back(ref_satnum, static_cast<int>(e));
        break;
      }
      ASSERT_LT(k, rc.lines.size()) << ref_satnum << ": reference ends before t=" << tt;
      const RefLine& rl = rc.lines[k++];
      ASSERT_NEAR(rl.t, tt, 1e-6) << ref_satnum;
      const double rr[3] = {r.x, r.y, r.z}, vv[3] = {v.x, v.y, v.z};
      for (int j = 0; j < 3; ++j) {
        const double dr = std::fabs(rr[j] - rl.r[j]);
        const double dv = std::fabs(vv[j] - rl.v[j]);
        max_dr = std::max(max_dr, dr);
        max_dv = std::max(max_dv, dv);
        EXPECT_LE(dr, 1e-6) << ref_satnum << " t=" << tt << " r[" << j << "]";
        EXPECT_LE(dv, 1e-9) << ref_satnum << " t=" << tt << " v[" << j << "]";
      }
      ++compared;
    }
    EXPECT_EQ(k, rc.lines.size()) << ref_satnum << ": reference lists more times than propagated";
  }
  EXPECT_EQ(case_index, ref.size());
  EXPECT_EQ(errors, expected_errors);
  EXPECT_GT(compared, 600u);
  std::printf("[ vallado ] %zu states compared over %zu cases: max |dr| = %.3e km, max |dv| = %.3e km/s\n", compared,
              case_index, max_dr, max_dv);
  RecordProperty("max_dr_km", std::to_string(max_dr));
  RecordProperty("max_dv_km_s", std::to_string(max_dv));
}
