// bins_cli (firmware/app/cli/cli.hpp): the facade keeps CLI11's behaviour --
// values, checks, subcommands, help and error exit statuses.
#include "cli.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace {

// argv as main gets it (argv[0] the program).
std::optional<int> parse(bins::cli::App& app, std::initializer_list<const char*> args) {
  std::vector<const char*> argv{"prog"};
  argv.insert(argv.end(), args.begin(), args.end());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const auto rc = app.parse(static_cast<int>(argv.size()), argv.data());
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  return rc;
}

TEST(Cli, ValuesOfEachTypeAreParsed) {
  bins::cli::App app{"t"};
  std::string s = "keep";
  double d = 0;
  int i = 0;
  unsigned u = 0;
  std::uint64_t u64 = 0;
  std::vector<std::string> many;
  bool flag = false;
  app.add_option("--s", s, "");
  app.add_option("--d", d, "");
  app.add_option("--i", i, "");
  app.add_option("--u", u, "");
  app.add_option("--u64", u64, "");
  app.add_option("--many", many, "");
  app.add_flag("--flag", flag, "");
  EXPECT_EQ(parse(app, {"--d", "2.5", "--i", "-3", "--u", "7", "--u64", "18446744073709551615", "--many", "a", "--many",
                        "b", "--flag"}),
            std::nullopt);
  EXPECT_EQ(s, "keep");  // not given: its initial value stays
  EXPECT_DOUBLE_EQ(d, 2.5);
  EXPECT_EQ(i, -3);
  EXPECT_EQ(u, 7u);
  EXPECT_EQ(u64, UINT64_MAX);
  EXPECT_EQ(many, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(flag);
  EXPECT_EQ(app.count("--many"), 2u);
  EXPECT_EQ(app.count("--s"), 0u);
}

TEST(Cli, HelpExitsZeroAndErrorsExitNonZero) {
  bins::cli::App app{"t"};
  unsigned runs = 1;
  app.add_option("--runs", runs, "").range(1u, 10u);
  EXPECT_EQ(parse(app, {"--help"}), 0);
  bins::cli::App bad{"t"};
  bad.add_option("--runs", runs, "").range(1u, 10u);
  const auto rc = parse(bad, {"--runs", "11"});
  ASSERT_TRUE(rc.has_value());
  EXPECT_NE(*rc, 0);
}

TEST(Cli, EachCheckRejectsWhatItNames) {
  const std::string file = testing::TempDir() + "cli_test_existing.txt";
  std::ofstream(file) << "x";
  struct Case {
    const char* value;
    bool ok;
  };
  for (const Case c : {Case{"5", true}, Case{"0", false}, Case{"11", false}, Case{"x", false}}) {
    bins::cli::App app{"t"};
    int v = 0;
    app.add_option("--v", v, "").range(1, 10);
    EXPECT_EQ(parse(app, {"--v", c.value}).has_value(), !c.ok) << c.value;
  }
  for (const Case c : {Case{"0.5", true}, Case{"1.5", false}}) {
    bins::cli::App app{"t"};
    double v = 0;
    app.add_option("--v", v, "").range(0.0, 1.0);
    EXPECT_EQ(parse(app, {"--v", c.value}).has_value(), !c.ok) << c.value;
  }
  for (const Case c : {Case{"fast", true}, Case{"slow", false}}) {
    bins::cli::App app{"t"};
    std::string v;
    app.add_option("--method", v, "").one_of({"fast", "scan"});
    EXPECT_EQ(parse(app, {"--method", c.value}).has_value(), !c.ok) << c.value;
  }
  for (const Case c : {Case{file.c_str(), true}, Case{"/nonexistent/bins-cli", false}}) {
    bins::cli::App app{"t"};
    std::string v;
    app.add_option("--config", v, "").existing_file();
    EXPECT_EQ(parse(app, {"--config", c.value}).has_value(), !c.ok) << c.value;
  }
  bins::cli::App app{"t"};
  std::string v;
  app.add_option("--config", v, "").required();
  EXPECT_TRUE(parse(app, {}).has_value());
  std::remove(file.c_str());
}

TEST(Cli, SubcommandsAndOptionFunctions) {
  std::uint64_t seed = 0;
  int seen = 0;
  const auto run_with = [&](std::initializer_list<const char*> args, bool* run_parsed) {
    bins::cli::App app{"t"};
    app.require_subcommand(1);
    auto& run = app.add_subcommand("run", "");
    app.add_subcommand("jitter", "");
    run.add_option_function(
        "--seed",
        [&](std::uint64_t s) {
          seed = s;
          ++seen;
        },
        "");
    const auto rc = parse(app, args);
    *run_parsed = run.parsed();
    return rc;
  };
  bool parsed = false;
  EXPECT_TRUE(run_with({}, &parsed).has_value());  // a subcommand is required
  EXPECT_EQ(run_with({"jitter"}, &parsed), std::nullopt);
  EXPECT_FALSE(parsed);
  EXPECT_EQ(seen, 0);
  EXPECT_EQ(run_with({"run", "--seed", "42"}, &parsed), std::nullopt);
  EXPECT_TRUE(parsed);
  EXPECT_EQ(seen, 1);
  EXPECT_EQ(seed, 42u);
}

}  // namespace
