// Config loader: every error path names the key (and line), nothing is half-applied.
#include "bins/config/config_loader.hpp"

#include <gtest/gtest.h>

#include <toml++/toml.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bins/visibility/flag_source.hpp"

namespace bins {
namespace {

ConfigResult load(const std::string& text, Params& p) { return load_config_string(text, "t.toml", p); }

// Every bins-fw config the tree ships or installs (the flight computer's
// images, the sensor overlay) loads as it is: a key renamed in the loader
// must be renamed there too (bins-systemd.toml once kept a removed key and
// bins-fw never started under systemd).
TEST(Config, EveryShippedFirmwareConfigLoads) {
  for (const char* rel : {"firmware/config/default.toml", "firmware/config/sensor-paper2012.toml",
                          "toolchain/vm/etc/bins-hil.toml", "toolchain/vm/etc/bins-systemd.toml"}) {
    Params p;
    const std::string path = (std::filesystem::path(BINS_SOURCE_DIR) / rel).string();
    const ConfigResult r = load_config_file(path, p);
    EXPECT_TRUE(r.ok) << rel << ": " << r.error;
  }
}

// Keys the shipped file sets apart from the built-in defaults, on purpose.
const std::map<std::string, std::string> kShippedExample = {
    {"visibility.enabled", "the file ships a working example; built in: disabled"},
    {"visibility.tle_files", "the example's TLE file; built in: none"},
    {"visibility.station", "the example's ground stations; built in: none"},
    {"visibility.flag", "the example's flag bits; built in: none"},
};
// Keys the loader accepts that the file cannot show at their built-in default,
// because the default is their absence (documented in comments there).
const std::map<std::string, std::string> kAbsentByDefault = {
    {"gpio.liftoff_offset", "giving it enables the lift-off input; built in: none"},
    {"gpio.output", "output lines are the board's; built in: none"},
};

// Dotted paths of every key of `t` (tables and arrays of tables included,
// array items without their index), as the loader names them.
void file_keys(const toml::table& t, const std::string& prefix, std::set<std::string>& out) {
  for (auto&& [k, node] : t) {
    const std::string path = prefix + std::string(k.str());
    out.insert(path);
    if (const toml::table* sub = node.as_table()) file_keys(*sub, path + ".", out);
    if (const toml::array* a = node.as_array(); a != nullptr && a->is_array_of_tables())
      for (const toml::node& item : *a) file_keys(*item.as_table(), path + ".", out);
  }
}

// default.toml documents the built-in defaults: every key the loader looks up
// is in it, and loading it changes nothing but the listed example keys.
TEST(Config, ShippedDefaultFileHasEveryKeyAtItsBuiltInDefault) {
  std::ifstream in(BINS_DEFAULT_CONFIG);
  std::stringstream text;
  text << in.rdbuf();
  Params p;
  std::vector<std::string> looked_up;
  const ConfigResult r = load_config_string(text.str(), BINS_DEFAULT_CONFIG, p, &looked_up);
  ASSERT_TRUE(r.ok) << r.error;
  toml::parse_result parsed = toml::parse(text.str());
  ASSERT_TRUE(parsed);
  std::set<std::string> in_file;
  file_keys(parsed.table(), "", in_file);
  std::set<std::string> loader_keys;
  const std::regex index(R"(\[[0-9]+\])");
  for (const std::string& k : looked_up) loader_keys.insert(std::regex_replace(k, index, ""));
  for (const std::string& k : loader_keys)
    EXPECT_TRUE(in_file.count(k) == 1 || kAbsentByDefault.count(k) == 1) << k << ": accepted, not in default.toml";
  for (const auto& [k, why] : kAbsentByDefault)
    EXPECT_EQ(loader_keys.count(k), 1u) << k << ": no longer a key (" << why << ")";
  for (const auto& [k, why] : kShippedExample)
    EXPECT_EQ(in_file.count(k), 1u) << k << ": no longer in the file (" << why << ")";

  const Params d;
  p.visibility.enabled = d.visibility.enabled;  // the kShippedExample keys
  p.visibility.tle_files = d.visibility.tle_files;
  p.visibility.stations = d.visibility.stations;
  p.visibility.flags = d.visibility.flags;
  EXPECT_TRUE(p.filter.kind == d.filter.kind) << "[filter]";
  EXPECT_TRUE(p.filter.paper == d.filter.paper) << "[filter.paper]";
  EXPECT_TRUE(p.filter.flight == d.filter.flight) << "[filter.flight]";
  EXPECT_TRUE(p.calibration == d.calibration) << "[calibration]";
  EXPECT_TRUE(p.program == d.program) << "[program]";
  EXPECT_TRUE(p.executive == d.executive) << "[executive]";
  EXPECT_TRUE(p.sim.error_model == d.sim.error_model) << "[sim.error_model]";
  EXPECT_TRUE(p.sim.dynamics == d.sim.dynamics) << "[sim.dynamics]";
  EXPECT_TRUE(p.sim == d.sim) << "[sim]";
  EXPECT_TRUE(p.can == d.can) << "[can]";
  EXPECT_TRUE(p.runtime == d.runtime) << "[runtime]";
  EXPECT_TRUE(p.visibility == d.visibility) << "[visibility]";
  EXPECT_TRUE(p.gpio == d.gpio) << "[gpio]";
  EXPECT_TRUE(p == d) << "a Params block not listed above";
}

// The shipped file carries a working [visibility] example (the built-in
// default is disabled): its TLE file is found beside it and the flag source
// starts on it and publishes changing flags.
TEST(Config, ShippedVisibilityExampleStartsAndItsFlagsChange) {
  Params p;
  ASSERT_TRUE(load_config_file(BINS_DEFAULT_CONFIG, p).ok);
  EXPECT_FALSE(Params{}.visibility.enabled) << "built-in default: no visibility";
  const auto& v = p.visibility;
  ASSERT_TRUE(v.enabled);
  ASSERT_EQ(v.tle_files.size(), 1u);
  const std::string dir = std::string(BINS_DEFAULT_CONFIG).substr(0, std::string(BINS_DEFAULT_CONFIG).rfind('/') + 1);
  EXPECT_EQ(v.tle_files[0], dir + "example-constellation.tle") << "relative to the config file";
  EXPECT_EQ(v.stations.size(), 3u);
  EXPECT_EQ(v.flags.size(), 12u);
  EXPECT_DOUBLE_EQ(v.max_tle_age_h, Params{}.visibility.max_tle_age_h) << "keys as the built-in defaults";
  EXPECT_DOUBLE_EQ(v.horizon_h, Params{}.visibility.horizon_h);
  std::vector<std::string> texts;
  std::string err;
  ASSERT_TRUE(visibility::read_tle_files(v, texts, err)) << err;
  auto src = std::make_unique<visibility::VisibilityFlagSource>();
  const hal::UtcNs epoch = 1797465600LL * 1000000000LL;  // 2026-12-17T00:00:00Z, the example's epoch
  const auto rep = src->init(v, texts, epoch);
  ASSERT_TRUE(rep.ok) << rep.error;
  EXPECT_TRUE(rep.warnings.empty()) << rep.warnings[0];
  EXPECT_EQ(src->pair_count(), 12u);
  std::uint32_t prev = 0, seen = 0;
  int changes = 0;
  for (hal::UtcNs t = epoch; t < epoch + 86400LL * 1000000000LL; t += 10LL * 1000000000LL) {
    bool valid = false;
    const std::uint32_t f = src->flags(t, valid);
    ASSERT_TRUE(valid);
    changes += f != prev;
    prev = f;
    seen |= f;
  }
  EXPECT_EQ(seen, 0xFFFu) << "every example bit (0-11) is on at some time in 24 h";
  EXPECT_GT(changes, 100) << "flags a user sees change";
  EXPECT_EQ(src->health(), 0u) << "fresh at its epoch";
}

TEST(Config, EmptyFileGivesDefaults) {
  Params p;
  ASSERT_TRUE(load("", p).ok);
  EXPECT_EQ(p.program.num_stages, 3u);
}

TEST(Config, PaperKeysAsFixedByTheIssue) {
  Params p;
  ConfigResult r = load(R"(
[filter]
kind = "paper"
[filter.paper]
process_noise_dps2 = 1e-10
measurement_noise_dps2 = 0.05
initial_variance_dps2 = 0.001
initial_rate_dps = [0.1, 0.2, -0.59]
measurement_matrix = "calibrated"
restart_at_stage = true
)",
                        p);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(p.filter.kind, FilterKind::kPaper);
  EXPECT_EQ(p.filter.paper.measurement_matrix, MeasurementMatrix::kCalibrated);
  EXPECT_TRUE(p.filter.paper.restart_at_stage);
  EXPECT_DOUBLE_EQ(p.filter.paper.initial_rate_dps.z(), -0.59);
}

TEST(Config, UnknownKeyIsNamedWithItsLine) {
  Params p;
  ConfigResult r = load("[executive]\nperiod_s = 0.04\nperiod_ms = 40\n", p);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("executive.period_ms"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("unknown key"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("t.toml:3"), std::string::npos) << r.error;
}

TEST(Config, UnknownSectionIsRejected) {
  Params p;
  ConfigResult r = load("[filtre]\nkind = \"paper\"\n", p);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("'filtre'"), std::string::npos) << r.error;
}

TEST(Config, OutOfRangeNamesKeyValueAndRange) {
  Params p;
  ConfigResult r = load("[filter.paper]\nmeasurement_noise_dps2 = -1.0\n", p);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("filter.paper.measurement_noise_dps2"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("out of range"), std::string::npos) << r.error;
}

TEST(Config, RestartRecordKeys) {
  Params p;
  ASSERT_TRUE(load("[runtime]\nrestart_record_path = \"/run/x/r.rec\"\n[executive]\nrestart_max_age_s = 60.0\n", p).ok);
  EXPECT_STREQ(p.runtime.restart_record_path.data(), "/run/x/r.rec");
  EXPECT_EQ(p.executive.restart_max_age_s, 60.0);
  ASSERT_TRUE(load("[runtime]\nrestart_record_path = \"\"\n", p).ok);
  EXPECT_EQ(p.runtime.restart_record_path[0], '\0') << "empty: no record";
  for (const char* bad : {"\"relative.rec\"", "\"/run/dir/\""}) {
    const ConfigResult r = load(std::string("[runtime]\nrestart_record_path = ") + bad + "\n", p);
    EXPECT_FALSE(r.ok) << bad;
    EXPECT_NE(r.error.find("runtime.restart_record_path"), std::string::npos) << r.error;
  }
  const ConfigResult r = load("[runtime]\nrestart_record_path = \"/" + std::string(300, 'a') + "\"\n", p);
  EXPECT_FALSE(r.ok) << "longer than " << protocol::kRestartPathMax;
  const ConfigResult age = load("[executive]\nrestart_max_age_s = 0.5\n", p);
  EXPECT_FALSE(age.ok);
  EXPECT_NE(age.error.find("executive.restart_max_age_s"), std::string::npos) << age.error;
}

TEST(Config, ZeroWhereStrictlyPositiveIsRequired) {
  Params p;
  ConfigResult r = load("[filter.paper]\ninitial_variance_dps2 = 0\n", p);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("must be > 0"), std::string::npos) << r.error;
}

TEST(Config, WrongTypes) {
  const char* cases[] = {
      "[executive]\nperiod_s = \"fast\"\n",
      "[executive]\nmax_samples_per_tick = 2.5\n",
      "[executive]\nliftoff_from_command = 1\n",
      "[filter.paper]\ninitial_rate_dps = [0.0, 0.0]\n",
      "[filter]\nkind = \"kalman\"\n",
      "filter = 3\n",
      "[calibration]\nmatrix = [[1,0,0],[0,1,0]]\n",
  };
  for (const char* c : cases) {
    Params p;
    ConfigResult r = load(c, p);
    EXPECT_FALSE(r.ok) << c;
    EXPECT_NE(r.error.find("key '"), std::string::npos) << r.error;
  }
}

TEST(Config, SyntaxErrorHasLineAndColumn) {
  Params p;
  ConfigResult r = load("[executive]\nperiod_s = = 1\n", p);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("t.toml:2"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("syntax"), std::string::npos) << r.error;
}

TEST(Config, FailureLeavesOutputUntouched) {
  Params p;
  p.executive.period_s = 0.123;
  ConfigResult r = load("[executive]\nperiod_s = 0.05\nsilence_limit_samples = 0\n", p);
  ASSERT_FALSE(r.ok);
  EXPECT_DOUBLE_EQ(p.executive.period_s, 0.123);
}

TEST(Config, ProgramTable) {
  Params p;
  ConfigResult r = load(R"(
[program]
end_s = 50.0
[[program.stage]]
start_s = 0.0
rate_dps = [0.0, 0.0, -1.0]
[[program.stage]]
start_s = 20.0
rate_dps = [0.5, 0.0, 0.0]
)",
                        p);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(p.program.num_stages, 2u);
  EXPECT_DOUBLE_EQ(p.program.nominal_rate_dps(25.0).x(), 0.5);
  EXPECT_EQ(p.program.stage_at(-1.0), -1);
}

TEST(Config, ProgramErrors) {
  const char* cases[] = {
      "[program]\nend_s = 10.0\n",                                                        // no stages
      "[program]\nend_s = 10.0\n[[program.stage]]\nstart_s = 1.0\nrate_dps = [0,0,0]\n",  // not at 0
      "[program]\nend_s = 10.0\n[[program.stage]]\nstart_s = 0.0\n[[program.stage]]\nstart_s = 0.0\n",
      "[program]\n[[program.stage]]\nstart_s = 0.0\n",                     // no end
      "[program]\nend_s = 10.0\n[[program.stage]]\nrate_dps = [0,0,0]\n",  // no start
  };
  for (const char* c : cases) {
    Params p;
    ConfigResult r = load(c, p);
    EXPECT_FALSE(r.ok) << c;
    EXPECT_NE(r.error.find("program"), std::string::npos) << r.error;
  }
}

TEST(Config, SingularCalibrationRejected) {
  Params p;
  ConfigResult r = load("[calibration]\nmatrix = [[1,0,0],[0,0,0],[0,0,1]]\n", p);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("singular"), std::string::npos) << r.error;
}

TEST(Config, MissingFile) {
  Params p;
  ConfigResult r = load_config_file("/nonexistent/x.toml", p);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace bins
