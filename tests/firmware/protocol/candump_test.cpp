#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "bins/protocol/can_gyro_input.hpp"
#include "bins/protocol/candump_log.hpp"
#include "bins/protocol/codec.hpp"
#include "bins/sim/sim_clock.hpp"

namespace pr = bins::protocol;

TEST(CandumpLine, ParsesStandardFrame) {
  pr::CandumpRecord r;
  ASSERT_EQ(pr::parse_candump_line("(1700000000.123456) vcan0 100#0A0B0C0D0E0F1011", r), pr::CandumpLine::kFrame);
  EXPECT_EQ(r.t_ns, 1700000000123456000LL);
  EXPECT_STREQ(r.iface.data(), "vcan0");
  EXPECT_EQ(r.frame.id, 0x100u);
  EXPECT_FALSE(r.frame.extended);
  EXPECT_FALSE(r.frame.error);
  EXPECT_EQ(r.frame.dlc, 8);
  EXPECT_EQ(r.frame.data[0], 0x0A);
  EXPECT_EQ(r.frame.data[7], 0x11);
  EXPECT_EQ(r.frame.t_ns, r.t_ns);
}

TEST(CandumpLine, ParsesExtendedErrorEmptyAndDirectionSuffix) {
  pr::CandumpRecord r;
  ASSERT_EQ(pr::parse_candump_line("(1.000001) can0 1ABCDEF0#01", r), pr::CandumpLine::kFrame);
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x1ABCDEF0u);
  EXPECT_EQ(r.frame.dlc, 1);
  ASSERT_EQ(pr::parse_candump_line("(1.5) can0 20000040#0000000000000000", r), pr::CandumpLine::kFrame);
  EXPECT_TRUE(r.frame.error);
  EXPECT_FALSE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x40u);
  EXPECT_EQ(r.t_ns, 1'500'000'000);
  ASSERT_EQ(pr::parse_candump_line("(2.000000) vcan0 300#", r), pr::CandumpLine::kFrame);
  EXPECT_EQ(r.frame.dlc, 0);
  ASSERT_EQ(pr::parse_candump_line("(2.000000) vcan0 300#11 R", r), pr::CandumpLine::kFrame);
  EXPECT_EQ(r.frame.dlc, 1);
}

TEST(CandumpLine, RejectsMalformedLines) {
  pr::CandumpRecord r;
  for (const char* bad :
       {"garbage", "(1.0 vcan0 100#00", "(1.0) vcan0 1000#00", "(1.0) vcan0 800#00", "(1.0) vcan0 100#0",
        "(1.0) vcan0 100#000102030405060708", "(1.0) vcan0 100#0G", "(.5) vcan0 100#00", "(1.) vcan0 100#00",
        "(1.0)vcan0 100#00", "(1.0) vcan0", "(1.0) vcan0 100 00", "(1.0) aaaaaaaaaaaaaaaaaaaaaaaa 100#00"}) {
    EXPECT_EQ(pr::parse_candump_line(bad, r), pr::CandumpLine::kBad) << bad;
  }
  EXPECT_EQ(pr::parse_candump_line("   ", r), pr::CandumpLine::kBlank);
  EXPECT_EQ(pr::parse_candump_line("(1.0) vcan0 100#R", r), pr::CandumpLine::kUnsupported);
  EXPECT_EQ(pr::parse_candump_line("(1.0) vcan0 100##1000102", r), pr::CandumpLine::kUnsupported);
}

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}
std::string gyro_line(double t, int seq, double x) {
  pr::GyroPayload g;
  g.rate_dps = {x, 0.5, -0.5};
  g.seq = std::uint8_t(seq);
  std::uint8_t b[8];
  pr::encode_gyro(g, b, 8);
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.6f) vcan0 100#%02X%02X%02X%02X%02X%02X%02X%02X\n", t, b[0], b[1], b[2], b[3], b[4],
                b[5], b[6], b[7]);
  return buf;
}
}  // namespace

TEST(CandumpFile, LoadsAndReplaysThroughCanGyroInput) {
  std::string text = gyro_line(100.04, 1, 1.0) + "(100.050000) vcan0 210#0000000000000000\n" +
                     gyro_line(100.08, 2, 2.0) + "\n" + gyro_line(100.12, 3, 3.0);
  std::vector<pr::CandumpRecord> recs;
  const pr::CandumpLoad ld = pr::load_candump_file(write_tmp("ok.log", text), recs);
  ASSERT_TRUE(ld.ok) << ld.error;
  ASSERT_EQ(recs.size(), 4u);
  bins::sim::SimClock clock(0);
  pr::CandumpCanIface bus(clock, recs.data(), recs.size(), -100'000'000'000LL);
  pr::CanParams params;
  pr::CanGyroInput in(bus, params);
  bins::hal::GyroSample s;
  EXPECT_EQ(in.poll(s), bins::hal::Status::kEmpty);  // t = 0: nothing due yet
  clock.sleep_until(80'000'000);
  ASSERT_EQ(in.poll(s), bins::hal::Status::kOk);
  EXPECT_EQ(s.t_ns, 40'000'000);
  EXPECT_NEAR(s.rate_dps[0], 1.0, 0.005);
  ASSERT_EQ(in.poll(s), bins::hal::Status::kOk);
  EXPECT_EQ(s.seq, 2u);
  EXPECT_EQ(in.poll(s), bins::hal::Status::kEmpty);
  EXPECT_EQ(in.counters().unknown_id, 1u);  // the estimate frame in the log
  clock.sleep_until(200'000'000);
  ASSERT_EQ(in.poll(s), bins::hal::Status::kOk);
  EXPECT_TRUE(bus.done());
}

TEST(CandumpFile, ErrorsNameTheLine) {
  std::vector<pr::CandumpRecord> recs;
  pr::CandumpLoad ld = pr::load_candump_file(write_tmp("bad.log", gyro_line(1.0, 1, 0) + "oops\n"), recs);
  EXPECT_FALSE(ld.ok);
  EXPECT_NE(ld.error.find("bad.log:2:"), std::string::npos) << ld.error;
  ld = pr::load_candump_file(write_tmp("back.log", gyro_line(2.0, 1, 0) + gyro_line(1.0, 2, 0)), recs);
  EXPECT_FALSE(ld.ok);
  EXPECT_NE(ld.error.find("backwards"), std::string::npos) << ld.error;
  ld = pr::load_candump_file(::testing::TempDir() + "does-not-exist.log", recs);
  EXPECT_FALSE(ld.ok);
  EXPECT_NE(ld.error.find("cannot open"), std::string::npos);
}
