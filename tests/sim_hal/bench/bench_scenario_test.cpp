// Scenario files: every key read, every error named; debugfs listing parser;
// report writers.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "bench_debugfs.hpp"
#include "bench_report.hpp"
#include "bench_scenario.hpp"
#include "bench_schedule.hpp"
#include "bins/config/config_loader.hpp"
#include "bins/visibility/schedule.hpp"
#include "support/param_name.hpp"

namespace bins::bench {
namespace {

TEST(BenchScenario, FullFileIsRead) {
  Scenario sc;
  const auto r = load_scenario_string(R"(
[scenario]
name = "hil"
pad_s = 12.5
flight_s = 40.0
seed = 9
[liftoff]
method = "exec"
exec = "echo BINS-VM-POWERDOWN"
[flags]
sense = "debugfs"
chip = "gpiochip0"
lines = [[0, 0], [32, 4]]
consumer = "bins-fw"
[[fault]]
kind = "silence"
at_flight_s = 20.0
count = 10
[[fault]]
kind = "outlier"
at_flight_s = 25.0
magnitude_dps = 40.0
[limits]
latency_p99_ms = 15.0
band_dps = [0.1, 0.08]
)",
                                      "t.toml", sc);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(sc.name, "hil");
  EXPECT_EQ(sc.pad_s, 12.5);
  EXPECT_EQ(sc.seed, 9U);
  EXPECT_EQ(sc.liftoff, LiftoffMethod::kExec);
  EXPECT_EQ(sc.liftoff_exec, "echo BINS-VM-POWERDOWN");
  EXPECT_EQ(sc.flags, FlagSenseMethod::kDebugfs);
  ASSERT_EQ(sc.flag_lines.size(), 2U);
  EXPECT_EQ(sc.flag_lines[1].bit, 32U);
  EXPECT_EQ(sc.flag_lines[1].offset, 4U);
  ASSERT_EQ(sc.faults.size(), 2U);
  EXPECT_EQ(sc.faults[0].kind, FaultKind::kSilence);
  EXPECT_EQ(sc.faults[0].count, 10);
  EXPECT_EQ(sc.faults[1].magnitude_dps, 40.0);
  EXPECT_EQ(sc.limits.latency_p99_ms, 15.0);
  EXPECT_EQ(sc.limits.band_dps, (std::vector<double>{0.1, 0.08}));
}

struct Bad {
  const char* text;
  const char* expect;  // substring of the error
};

class BenchScenarioBad : public ::testing::TestWithParam<Bad> {};

TEST_P(BenchScenarioBad, IsRejectedNamingTheKey) {
  Scenario sc;
  sc.name = "untouched";
  const auto r = load_scenario_string(GetParam().text, "bad.toml", sc);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find(GetParam().expect), std::string::npos) << r.error;
  EXPECT_EQ(sc.name, "untouched");  // nothing half-applied
}

INSTANTIATE_TEST_SUITE_P(
    Errors, BenchScenarioBad,
    ::testing::Values(Bad{"[scenario]\npad_s = 0.1\n", "'scenario.pad_s': value 0.1 outside"},
                      Bad{"[scenario]\npadd_s = 3.0\n", "'scenario.padd_s': unknown key"},
                      Bad{"[bogus]\n", "'bogus': unknown key"},
                      Bad{"[liftoff]\nmethod = \"rocket\"\n", "'liftoff.method': 'rocket' is not"},
                      Bad{"[liftoff]\nmethod = \"exec\"\n", "'liftoff.exec': required"},
                      Bad{"[liftoff]\nmethod = \"gpio\"\n", "'liftoff.gpio_chip': required"},
                      Bad{"[flags]\nsense = \"debugfs\"\n", "'flags.lines': required"},
                      Bad{"[flags]\nsense = \"debugfs\"\nlines = [[40, 1]]\n", "'flags.lines[0]'"},
                      Bad{"[[fault]]\nkind = \"gremlin\"\n", "'fault[0].kind': 'gremlin'"},
                      Bad{"[[fault]]\nkind = \"nan\"\nat_flight_s = 99.0\n", "'fault[0].at_flight_s': after the end"},
                      Bad{"[[fault]]\nkind = \"nan\"\ncount = 0\n", "'fault[0].count'"},
                      Bad{"[limits]\nband_dps = [0.1, -1.0]\n", "'limits.band_dps[1]'"},
                      Bad{"[limits]\nlatency_p99_ms = \"fast\"\n", "'limits.latency_p99_ms': expected a number"},
                      Bad{"[scenario\n", "bad.toml:1"}),
    [](const ::testing::TestParamInfo<Bad>& i) { return bins::test::param_name(i.index, "", i.param.expect, 40); });

TEST(BenchScenario, MissingFileIsAnError) {
  Scenario sc;
  const auto r = load_scenario_file("/nonexistent/s.toml", sc);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cannot open"), std::string::npos);
}

TEST(BenchScenario, ShippedScenariosLoad) {
  for (const char* f : {"hil-vm.toml", "hil-vm-can.toml", "bench-can0.toml"}) {
    Scenario sc;
    const auto r = load_scenario_file(std::string(BINS_SCENARIO_DIR) + "/" + f, sc);
    EXPECT_TRUE(r.ok) << f << ": " << r.error;
  }
}

// As the 6.1 kernel prints it (gpiolib_dbg_show), two chips.
constexpr const char* kDebugfs =
    "gpiochip1: GPIOs 504-511, parent: platform/other, other:\n"
    " gpio-504 (                    |x                   ) out hi \n"
    "\n"
    "gpiochip0: GPIOs 512-519, parent: amba/9030000.pl061, 9030000.pl061:\n"
    " gpio-512 (                    |bins-fw             ) out hi \n"
    " gpio-515 (                    |bins-fw             ) in  lo IRQ \n"
    " gpio-516 (                    |bins-fw             ) out lo \n";

TEST(BenchDebugfs, ReadsLevelsAndConsumersOfTheRightChip) {
  std::vector<DebugfsLine> l;
  ASSERT_TRUE(parse_debugfs_gpio(kDebugfs, "gpiochip0", {0, 3, 4, 6}, l));
  ASSERT_EQ(l.size(), 4U);
  EXPECT_TRUE(l[0].found && l[0].output);
  EXPECT_EQ(l[0].level, 1);
  EXPECT_EQ(l[0].consumer, "bins-fw");
  EXPECT_FALSE(l[1].output);  // the lift-off input
  EXPECT_EQ(l[1].level, 0);
  EXPECT_EQ(l[2].level, 0);
  EXPECT_FALSE(l[3].found);  // line 6 not requested by anyone
}

TEST(BenchDebugfs, UnknownChipIsReported) {
  std::vector<DebugfsLine> l;
  EXPECT_FALSE(parse_debugfs_gpio(kDebugfs, "gpiochip7", {0}, l));
  EXPECT_FALSE(parse_debugfs_gpio("", "gpiochip0", {0}, l));
}

TEST(BenchReport, JsonCarriesEveryCheckWithFigureAndLimit) {
  Scenario sc;
  sc.name = "t\"q";
  Record rec;
  rec.abort_reason = "no firmware answering";
  Verdict v;
  v.checks.push_back({"a.b", "seen \"x\"", 1.5, 2.0, "ms", "<=", true});
  v.checks.push_back({"c.d", "nan figure", kNaN, 1.0, "", ">=", false});
  const std::string j = report_json({"t\"q", "can1", "fw.toml", "2026-12-14T00:00:00Z", 0.04}, sc, rec, {}, v);
  EXPECT_NE(j.find("\"schema\": \"bins-bench/1\""), std::string::npos);
  EXPECT_NE(j.find("\"scenario\": \"t\\\"q\""), std::string::npos);
  EXPECT_NE(j.find("{\"name\": \"a.b\", \"pass\": true, \"figure\": 1.5, \"relation\": \"<=\", \"limit\": 2"),
            std::string::npos);
  EXPECT_NE(j.find("\"figure\": null"), std::string::npos);
  EXPECT_NE(j.find("\"passed\": false, \"failed\": 1"), std::string::npos);
  EXPECT_NE(j.find("\"abort_reason\": \"no firmware answering\""), std::string::npos);
  const std::string m = report_markdown({"t", "can1", "fw.toml", "now", 0.04}, rec, {}, v);
  EXPECT_NE(m.find("FAIL"), std::string::npos);
  EXPECT_NE(m.find("| c.d | **FAIL** |"), std::string::npos);
}

TEST(BenchReport, WritesAllFilesOrSaysWhy) {
  Scenario sc;
  Record rec;
  Verdict v;
  std::string err;
  char tmpl[] = "/tmp/bins-bench-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  EXPECT_TRUE(write_report(dir, {"t", "can1", "", "", 0.04}, sc, rec, {}, v, err)) << err;
  for (const char* f : {"report.json", "report.md", "errors.svg", "period.svg", "ticks.csv"}) {
    std::ifstream in(dir + "/" + f);
    EXPECT_TRUE(in.good()) << f;
    std::remove((dir + "/" + f).c_str());
  }
  std::remove(dir.c_str());
  EXPECT_FALSE(write_report("/proc/no-such-dir", {"t", "can1", "", "", 0.04}, sc, rec, {}, v, err));
  EXPECT_NE(err.find("cannot write"), std::string::npos);
}

}  // namespace
}  // namespace bins::bench

namespace bins::bench {
namespace {

// The emulated flight computer's flight (toolchain/vm): its firmware config and
// the VM clock must give the run the four flag edges hil-vm.toml requires; the
// bench recomputes them exactly this way (scan method) inside the VM.
TEST(BenchSchedule, HilVmConfigHasFourFlagEdgesInTheRun) {
  bins::Params fw;
  const auto r = bins::load_config_file(BINS_VM_ETC_DIR "/bins-hil.toml", fw);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(fw.visibility.enabled);
  ASSERT_EQ(fw.visibility.tle_files.size(), 1U);
  fw.visibility.tle_files[0] = BINS_VM_ETC_DIR "/hil-constellation.tle";  // /etc/bins/vm in the image
  double t0 = 0;
  ASSERT_TRUE(bins::visibility::parse_iso8601("2026-12-15T01:28:16Z", t0));  // session-hil.sh's clock
  FlagSchedule s;
  std::string err;
  std::vector<std::string> warns;
  ASSERT_TRUE(compute_flag_schedule(fw.visibility, t0 - 60, t0 + 130, s, err, warns)) << err;
  EXPECT_TRUE(warns.empty());
  EXPECT_EQ(s.mask, 0xFu);
  const auto e = s.edges(t0 + 1, t0 + 66);  // the bench run: 20 s pad + 46 s flight, started ~1 s after
  ASSERT_EQ(e.size(), 4U);
  const double at[4] = {12.4, 19.7, 36.5, 47.5};  // as the config's comment states
  const bool rising[4] = {false, true, true, false};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(e[i].bit, i);
    EXPECT_EQ(e[i].rising, rising[i]);
    EXPECT_NEAR(e[i].utc_s - t0, at[i], 0.1);
  }
  // Outside the edges the word is what the intervals say: bit 0 on at the start.
  EXPECT_EQ(s.word_at(t0 + 5) & 0xFu, 0x9u);   // bits 0 and 3 in view
  EXPECT_EQ(s.word_at(t0 + 40) & 0xFu, 0xEu);  // bit 0 gone, 1 and 2 came, 3 still
}

TEST(BenchSchedule, UnreadableTleFileIsAnError) {
  bins::visibility::VisibilityParams p;
  p.enabled = true;
  p.tle_files = {"/nonexistent/x.tle"};
  p.stations = {{"S", 45, 10, 0, 10}};
  p.flags = {{"SAT", "S", 0}};
  FlagSchedule s;
  std::string err;
  std::vector<std::string> warns;
  EXPECT_FALSE(compute_flag_schedule(p, 1e9, 1e9 + 60, s, err, warns));
  EXPECT_NE(err.find("/nonexistent/x.tle"), std::string::npos);
}

}  // namespace
}  // namespace bins::bench
