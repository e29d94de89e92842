// Inputs the fuzzers found (tests/fuzz), kept as unit cases in every build:
// each is rejected with a message, never a crash or UB.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bins/config/config_loader.hpp"
#include "bins/protocol/candump_log.hpp"

namespace {

bins::ConfigResult load(const std::string& text) {
  bins::Params p;
  return bins::load_config_string(text, "t.toml", p);
}

TEST(FuzzRegression, CandumpTimestampTooLargeForNanoseconds) {
  bins::protocol::CandumpRecord r;
  // 12-digit seconds: sec * 1e9 overflowed int64 (UBSan, fuzz_candump).
  EXPECT_EQ(bins::protocol::parse_candump_line("(170000000000.000000) vcan0 100#00", r),
            bins::protocol::CandumpLine::kBad);
  EXPECT_EQ(bins::protocol::parse_candump_line("(1700000000.000000) vcan0 100#00", r),
            bins::protocol::CandumpLine::kFrame);
}

TEST(FuzzRegression, ConfigTableHeaderNotStartingWithKey) {
  // toml++ 3.3 asserts in parse_key() (upstream #301).
  for (const char* t : {"[+filter]\n", "[[{a]]\n", "[ =]\n", "[[[1]]]\n"}) {
    const auto r = load(t);
    EXPECT_FALSE(r.ok) << t;
    EXPECT_NE(r.error.find("t.toml:1:"), std::string::npos) << r.error;
  }
}

TEST(FuzzRegression, ConfigControlCharacter) {
  const auto r = load(std::string("[executive]\nperiod_s = 0.04\n[\x01]\n"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("t.toml:3:2: TOML syntax error: control character"), std::string::npos) << r.error;
}

TEST(FuzzRegression, ConfigNonAscii) {
  // U+0259 as a key, U+FEDF in a value: TOML_UNREACHABLE in toml++ 3.3's
  // is_whitespace(); also rejected inside strings/comments (ASCII files).
  for (const char* t : {"[can]\ninte\xc9\x99race = 1\n", "x = 1\"so\xef\xbb\x9fn\"\n", "# caf\xc3\xa9\n"}) {
    const auto r = load(t);
    EXPECT_FALSE(r.ok) << t;
    EXPECT_NE(r.error.find("non-ASCII"), std::string::npos) << r.error;
  }
}

TEST(FuzzRegression, ConfigNestedArraysAreNotHeaders) {
  // A value's continuation line starting with '[' is not a table header.
  const auto r = load("[executive]\nperiod_s = 0.04\n");
  EXPECT_TRUE(r.ok) << r.error;
  const auto r2 = load("x = [\n[+1, 2],\n]\n");
  EXPECT_FALSE(r2.ok);  // unknown key 'x' (the loader's check), not a header error
  EXPECT_EQ(r2.error.find("table name"), std::string::npos) << r2.error;
}

}  // namespace
