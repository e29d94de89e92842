#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "bins/visibility/tle.hpp"
#include "support/param_name.hpp"

namespace bv = bins::visibility;

namespace {
const char* kIssName = "ISS (ZARYA)";
const char* kIss1 = "1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927";
const char* kIss2 = "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.72125391563537";

bv::TleParseError parse(const std::string& l1, const std::string& l2, bv::Tle& t, const char* name = nullptr) {
  return bv::parse_tle_lines(name, name ? std::strlen(name) : 0, l1.data(), l1.size(), l2.data(), l2.size(), t);
}
// Replaces columns [col, col+len) (1-based) and fixes the checksum.
std::string patch(std::string l, int col, const std::string& s, bool fix_sum = true) {
  l.replace(static_cast<std::size_t>(col - 1), s.size(), s);
  if (fix_sum) l[68] = static_cast<char>('0' + bv::tle_checksum(l.data(), l.size()));
  return l;
}
}  // namespace

TEST(Tle, ParsesTwoLineAndThreeLineForms) {
  bv::Tle t;
  ASSERT_EQ(parse(kIss1, kIss2, t).code, bv::TleError::kOk);
  EXPECT_STREQ(t.name, "25544");
  EXPECT_FALSE(t.has_name);
  EXPECT_EQ(t.satnum, 25544u);
  EXPECT_EQ(t.epoch_year, 2008);
  EXPECT_DOUBLE_EQ(t.epoch_day, 264.51782528);
  EXPECT_DOUBLE_EQ(t.ndot_rev_per_day2, -0.00002182);
  EXPECT_NEAR(t.bstar_per_er, -0.11606e-4, 1e-15);
  EXPECT_DOUBLE_EQ(t.inclination_deg, 51.6416);
  EXPECT_DOUBLE_EQ(t.raan_deg, 247.4627);
  EXPECT_NEAR(t.eccentricity, 0.0006703, 1e-12);
  EXPECT_DOUBLE_EQ(t.mean_motion_rev_per_day, 15.72125391);
  EXPECT_EQ(t.rev_number, 56353u);
  EXPECT_STREQ(t.intl_designator, "98067A");

  const std::string buf =
      std::string(kIssName) + "  \r\n" + kIss1 + "\r\n" + kIss2 + "\r\n\n# c\n" + kIss1 + "\n" + kIss2;
  bv::Tle out[4];
  std::size_t n = 0;
  const auto e = bv::parse_tle_buffer(buf.data(), buf.size(), out, 4, n);
  ASSERT_EQ(e.code, bv::TleError::kOk);
  ASSERT_EQ(n, 2u);
  EXPECT_STREQ(out[0].name, "ISS (ZARYA)");
  EXPECT_TRUE(out[0].has_name);
  EXPECT_STREQ(out[1].name, "25544");
}

TEST(Tle, ZeroPrefixedNameLine) {
  const std::string buf = std::string("0 VANGUARD 1\n") + kIss1 + "\n" + kIss2 + "\n";
  bv::Tle out[1];
  std::size_t n = 0;
  ASSERT_EQ(bv::parse_tle_buffer(buf.data(), buf.size(), out, 1, n).code, bv::TleError::kOk);
  EXPECT_STREQ(out[0].name, "VANGUARD 1");
}

TEST(Tle, ChecksumErrorNamesTheLine) {
  bv::Tle t;
  t.satnum = 777;
  std::string l2 = kIss2;
  l2[68] = '0';
  const auto e = parse(kIss1, l2, t);
  EXPECT_EQ(e.code, bv::TleError::kChecksum);
  EXPECT_EQ(e.line, 2);
  EXPECT_STREQ(e.field, "checksum");
  EXPECT_EQ(t.satnum, 777u) << "output must be untouched on failure";
}

struct FieldCase {
  int line;
  int col;
  const char* text;
  bv::TleError code;
  const char* field;
};

class TleFieldErrors : public ::testing::TestWithParam<FieldCase> {};

TEST_P(TleFieldErrors, RejectedWithLineAndField) {
  const FieldCase c = GetParam();
  std::string l1 = kIss1, l2 = kIss2;
  if (c.line == 1) l1 = patch(l1, c.col, c.text);
  else l2 = patch(l2, c.col, c.text);
  bv::Tle t;
  const auto e = parse(l1, l2, t);
  EXPECT_EQ(e.code, c.code) << bv::to_string(e.code);
  EXPECT_EQ(e.line, c.line);
  EXPECT_STREQ(e.field, c.field);
}

INSTANTIATE_TEST_SUITE_P(
    Fields, TleFieldErrors,
    ::testing::Values(FieldCase{1, 3, "2554x", bv::TleError::kFieldFormat, "catalogue number"},
                      FieldCase{1, 8, "X", bv::TleError::kFieldRange, "classification"},
                      FieldCase{1, 19, " 8", bv::TleError::kFieldFormat, "epoch year"},
                      FieldCase{1, 21, "000.51782528", bv::TleError::kFieldRange, "epoch day"},
                      FieldCase{1, 21, "367.51782528", bv::TleError::kFieldRange, "epoch day"},
                      FieldCase{1, 21, "26a.51782528", bv::TleError::kFieldFormat, "epoch day"},
                      FieldCase{1, 34, "-.0000x182", bv::TleError::kFieldFormat, "mean motion derivative"},
                      FieldCase{1, 45, " 0000a-0", bv::TleError::kFieldFormat, "mean motion second derivative"},
                      FieldCase{1, 54, "-11606*4", bv::TleError::kFieldFormat, "bstar"},
                      FieldCase{1, 63, "x", bv::TleError::kFieldFormat, "ephemeris type"},
                      FieldCase{1, 65, " 2x2", bv::TleError::kFieldFormat, "element set number"},
                      FieldCase{1, 33, "x", bv::TleError::kFieldFormat, "field separator"},
                      FieldCase{2, 3, "25545", bv::TleError::kSatnumMismatch, "catalogue number"},
                      FieldCase{2, 9, "180.0001", bv::TleError::kFieldRange, "inclination"},
                      FieldCase{2, 9, " 51.6a16", bv::TleError::kFieldFormat, "inclination"},
                      FieldCase{2, 18, "360.1000", bv::TleError::kFieldRange, "right ascension of ascending node"},
                      FieldCase{2, 27, "00067x3", bv::TleError::kFieldFormat, "eccentricity"},
                      FieldCase{2, 35, "-30.5360", bv::TleError::kFieldRange, "argument of perigee"},
                      FieldCase{2, 44, "365.0288", bv::TleError::kFieldRange, "mean anomaly"},
                      FieldCase{2, 53, " 0.00000000", bv::TleError::kFieldRange, "mean motion"},
                      FieldCase{2, 53, "25.72125391", bv::TleError::kFieldRange, "mean motion"},
                      FieldCase{2, 53, "15.7212539x", bv::TleError::kFieldFormat, "mean motion"},
                      FieldCase{2, 64, "5635x", bv::TleError::kFieldFormat, "revolution number"},
                      FieldCase{2, 1, "3", bv::TleError::kLineNumber, "line number"}),
    [](const ::testing::TestParamInfo<FieldCase>& i) {
      return bins::test::param_name(
          i.index, "line" + std::to_string(i.param.line) + "_col" + std::to_string(i.param.col) + "_", i.param.field);
    });

TEST(Tle, StructuralErrors) {
  bv::Tle t;
  EXPECT_EQ(parse(std::string(kIss1).substr(0, 60), kIss2, t).code, bv::TleError::kLineLength);
  EXPECT_EQ(parse(std::string(kIss1) + "xx", kIss2, t).code, bv::TleError::kLineLength);
  std::string bad = kIss1;
  bad[20] = '\x01';
  EXPECT_EQ(parse(bad, kIss2, t).code, bv::TleError::kBadChar);
  const std::string longname(40, 'N');
  EXPECT_EQ(parse(kIss1, kIss2, t, longname.c_str()).code, bv::TleError::kNameTooLong);

  // Buffer: name line then end of data; line 1 then end of data.
  bv::Tle out[2];
  std::size_t n = 0;
  std::string b1 = "SAT\n";
  auto e = bv::parse_tle_buffer(b1.data(), b1.size(), out, 2, n);
  EXPECT_EQ(e.code, bv::TleError::kMissingLine);
  EXPECT_EQ(e.line, 1);
  std::string b2 = std::string(kIss1) + "\n";
  e = bv::parse_tle_buffer(b2.data(), b2.size(), out, 2, n);
  EXPECT_EQ(e.code, bv::TleError::kMissingLine);
  EXPECT_EQ(e.line, 2);
  // Capacity.
  std::string b3 = std::string(kIss1) + "\n" + kIss2 + "\n" + kIss1 + "\n" + kIss2 + "\n";
  e = bv::parse_tle_buffer(b3.data(), b3.size(), out, 1, n);
  EXPECT_EQ(e.code, bv::TleError::kFieldRange);
  EXPECT_STREQ(e.field, "count");
  EXPECT_EQ(n, 1u);
  // Error reports the text line number of the bad line.
  std::string b4 = std::string("A\n") + kIss1 + "\n" + patch(kIss2, 9, "190.0000") + "\n";
  e = bv::parse_tle_buffer(b4.data(), b4.size(), out, 2, n);
  EXPECT_EQ(e.code, bv::TleError::kFieldRange);
  EXPECT_EQ(e.text_line, 3u);
  EXPECT_EQ(n, 0u);
}

TEST(Tle, FormatRoundTrips) {
  bv::Tle t;
  ASSERT_EQ(parse(kIss1, kIss2, t).code, bv::TleError::kOk);
  char a[70], b[70];
  ASSERT_TRUE(bv::format_tle(t, a, b));
  bv::Tle u;
  ASSERT_EQ(parse(a, b, u).code, bv::TleError::kOk) << a << "\n" << b;
  EXPECT_EQ(u.satnum, t.satnum);
  EXPECT_DOUBLE_EQ(u.epoch_day, t.epoch_day);
  EXPECT_DOUBLE_EQ(u.inclination_deg, t.inclination_deg);
  EXPECT_NEAR(u.bstar_per_er, t.bstar_per_er, 1e-15);
  EXPECT_NEAR(u.ndot_rev_per_day2, t.ndot_rev_per_day2, 1e-12);
  EXPECT_NEAR(u.eccentricity, t.eccentricity, 1e-12);
  EXPECT_DOUBLE_EQ(u.mean_motion_rev_per_day, t.mean_motion_rev_per_day);
}

TEST(Tle, EpochToUnix) {
  bv::Tle t;
  t.epoch_year = 2000;
  t.epoch_day = 1.5;
  EXPECT_DOUBLE_EQ(bv::tle_epoch_unix_s(t), 946728000.0);  // 2000-01-01T12:00:00Z
  t.epoch_year = 1970;
  t.epoch_day = 1.0;
  EXPECT_DOUBLE_EQ(bv::tle_epoch_unix_s(t), 0.0);
}

// Mutation smoke test of the byte-buffer entry point (the future fuzz target):
// any mutation is either rejected with a named field or parses to in-range values.
TEST(Tle, RandomMutationsNeverHalfParse) {
  const std::string good = std::string(kIssName) + "\n" + kIss1 + "\n" + kIss2 + "\n";
  unsigned s = 7;
  int rejected = 0;
  for (int it = 0; it < 20000; ++it) {
    std::string b = good;
    const int nmut = 1 + static_cast<int>((s >> 3) % 3);
    for (int k = 0; k < nmut; ++k) {
      s = s * 1664525u + 1013904223u;
      const std::size_t pos = (s >> 8) % b.size();
      s = s * 1664525u + 1013904223u;
      b[pos] = static_cast<char>((s >> 16) & 0xff);
    }
    bv::Tle out[2];
    std::size_t n = 0;
    const auto e = bv::parse_tle_buffer(b.data(), b.size(), out, 2, n);
    if (e.code != bv::TleError::kOk) {
      ++rejected;
      EXPECT_NE(std::string(e.field), "");
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_GE(out[i].eccentricity, 0.0);
      EXPECT_LT(out[i].eccentricity, 1.0);
      EXPECT_GE(out[i].inclination_deg, 0.0);
      EXPECT_LE(out[i].inclination_deg, 180.0);
      EXPECT_GT(out[i].mean_motion_rev_per_day, 0.0);
      EXPECT_GE(out[i].epoch_day, 1.0);
    }
  }
  EXPECT_GT(rejected, 15000) << "checksums catch almost every digit change";
}
