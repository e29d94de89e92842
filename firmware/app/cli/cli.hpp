#pragma once
// Command-line parsing for every program of the product: a narrow facade over
// CLI11, which stays the parser (help text, error messages, exit codes are
// CLI11's own).
//
// Why a facade: Debian 12's CLI11 (2.1) is header-only and has no compiled
// mode, so each program that includes it spends about 10 s of CPU per build
// tree compiling the same parser. Behind this header it is compiled once, in
// cli.cpp (bins_cli), and a program's main includes only the standard library.
//
// Start-up code only: it allocates and uses exceptions internally, so call it
// before a program's init (bins-fw parses before it builds its backends and
// arms the allocation checks). Not thread-safe; one App per program.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace bins::cli {

// One option of an App; a handle, valid as long as its App. Modifiers return
// the option so they chain as in CLI11.
class Option {
 public:
  Option& required();                                       // must be given
  Option& existing_file();                                  // names a readable file
  Option& one_of(const std::vector<std::string>& choices);  // CLI::IsMember
  Option& show_default();                                   // default in --help
  // Inclusive bounds, checked on the text before conversion (CLI::Range).
  template <class T>
  Option& range(T lo, T hi) {
    if constexpr (std::is_integral_v<T> && std::is_signed_v<T>)
      return range_signed(static_cast<long long>(lo), static_cast<long long>(hi));
    else if constexpr (std::is_integral_v<T>)
      return range_unsigned(static_cast<unsigned long long>(lo), static_cast<unsigned long long>(hi));
    else return range_real(static_cast<double>(lo), static_cast<double>(hi));
  }

 private:
  friend class App;
  explicit Option(CLI::Option* o) : opt_(o) {}
  Option& range_signed(long long lo, long long hi);
  Option& range_unsigned(unsigned long long lo, unsigned long long hi);
  Option& range_real(double lo, double hi);
  CLI::Option* opt_;  // owned by its App
};

class App {
 public:
  explicit App(const std::string& description);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;
  App(App&&) = delete;
  App& operator=(App&&) = delete;

  void footer(const std::string& text);
  // Subcommands required, as CLI11: exactly `n` (0: any number); at least
  // `min` and at most `max` (0: no limit).
  void require_subcommand(int n);
  void require_subcommand(std::size_t min, std::size_t max);
  App& add_subcommand(const std::string& name, const std::string& description);

  // `name` as CLI11: "--long", "-s,--long", or a positional name. The value
  // keeps its initial content unless the option is given.
  Option add_option(const std::string& name, std::string& value, const std::string& description);
  Option add_option(const std::string& name, std::vector<std::string>& values, const std::string& description);
  Option add_option(const std::string& name, double& value, const std::string& description);
  Option add_option(const std::string& name, int& value, const std::string& description);
  Option add_option(const std::string& name, long& value, const std::string& description);
  Option add_option(const std::string& name, long long& value, const std::string& description);
  Option add_option(const std::string& name, unsigned& value, const std::string& description);
  Option add_option(const std::string& name, unsigned long& value, const std::string& description);
  Option add_option(const std::string& name, unsigned long long& value, const std::string& description);
  // Called with the parsed value when the option is given.
  Option add_option_function(const std::string& name, std::function<void(std::uint64_t)> on_value,
                             const std::string& description);
  void add_flag(const std::string& name, bool& value, const std::string& description);

  // Parses argv. nullopt: go on. Otherwise help (status 0) or an error (on
  // stderr, CLI11's status) was printed, and main returns the status.
  std::optional<int> parse(int argc, const char* const* argv);

  bool parsed() const;                               // this (sub)command was given
  std::size_t count(const std::string& name) const;  // times option `name` was given

 private:
  explicit App(CLI::App* sub);
  std::unique_ptr<CLI::App> owned_;  // the top-level App; subcommands belong to it
  CLI::App* app_;
  std::vector<std::unique_ptr<App>> subs_;
};

}  // namespace bins::cli
