// bins-replay's CSV reader: every malformed input is a named error, no partial output.
#include "bins/sim/replay_csv.hpp"

#include <gtest/gtest.h>

#include <string>

namespace bins::sim {
namespace {

CsvReadResult rd(const std::string& s) { return read_gyro_csv(s.data(), s.size()); }

TEST(ReplayCsv, ReadsSamplesInAnyColumnOrder) {
  CsvReadResult r = rd("gz_dps,t_s,gx_dps,gy_dps,extra\n-0.59,0.04,0.1,0.2,x\n-0.6,0.08,0.1,0.2,y\n");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.samples.size(), 2u);
  EXPECT_EQ(r.samples[0].t_ns, 40'000'000);
  EXPECT_DOUBLE_EQ(r.samples[1].rate_dps[2], -0.6);
  EXPECT_EQ(r.samples[1].seq, 1u);
}

TEST(ReplayCsv, FullPrecisionRoundTrip) {
  const double v = 0.1234567890123456789;
  char b[128];
  std::snprintf(b, sizeof b, "t_s,gx_dps,gy_dps,gz_dps\n%.17g,%.17g,0,0\n", 1089.0, v);
  CsvReadResult r = rd(b);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.samples[0].rate_dps[0], v);
  EXPECT_EQ(r.samples[0].t_ns, 1'089'000'000'000);
}

TEST(ReplayCsv, Errors) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"", "empty"},
      {"t_s,gx_dps,gy_dps\n0.04,0,0\n", "missing column 'gz_dps'"},
      {"t_s,gx_dps,gy_dps,gz_dps\n", "no data rows"},
      {"t_s,gx_dps,gy_dps,gz_dps\n0.04,abc,0,0\n", "line 2: column 'gx_dps'"},
      {"t_s,gx_dps,gy_dps,gz_dps\n0.04,1.0x,0,0\n", "not a number"},
      {"t_s,gx_dps,gy_dps,gz_dps\n0.04,nan,0,0\n", "non-finite"},
      {"t_s,gx_dps,gy_dps,gz_dps\n0.04,inf,0,0\n", "non-finite"},
      {"t_s,gx_dps,gy_dps,gz_dps\n0.08,0,0,0\n0.04,0,0,0\n", "line 3: t_s"},
      {"t_s,gx_dps,gy_dps,gz_dps\n0.04,0,0,0\n0.04,0,0,0\n", "not after"},
      {"t_s,gx_dps,gy_dps,gz_dps\n0.04,0,0\n", "expected 4 fields"},
      {"t_s,t_s,gx_dps,gy_dps,gz_dps\n", "duplicate column"},
      {"t_s,gx_dps,gy_dps,gz_dps\n0.04,,0,0\n", "not a number"},
  };
  for (const Case& c : cases) {
    CsvReadResult r = rd(c.text);
    EXPECT_FALSE(r.ok) << c.text;
    EXPECT_TRUE(r.samples.empty());
    EXPECT_NE(r.error.find(c.expect), std::string::npos) << "got: " << r.error << " for: " << c.text;
  }
}

TEST(ReplayCsv, CrLfAndBlankLines) {
  CsvReadResult r = rd("t_s,gx_dps,gy_dps,gz_dps\r\n\r\n0.04,1,2,3\r\n");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.samples.size(), 1u);
}

}  // namespace
}  // namespace bins::sim
