// The one translation unit that compiles CLI11 (cli.hpp says why).
#include "cli.hpp"

#include <CLI/CLI.hpp>

#include <utility>

namespace bins::cli {

Option& Option::required() {
  opt_->required();
  return *this;
}
Option& Option::existing_file() {
  opt_->check(CLI::ExistingFile);
  return *this;
}
Option& Option::one_of(const std::vector<std::string>& choices) {
  opt_->check(CLI::IsMember(choices));
  return *this;
}
Option& Option::show_default() {
  opt_->capture_default_str();
  return *this;
}
Option& Option::range_signed(long long lo, long long hi) {
  opt_->check(CLI::Range(lo, hi));
  return *this;
}
Option& Option::range_unsigned(unsigned long long lo, unsigned long long hi) {
  opt_->check(CLI::Range(lo, hi));
  return *this;
}
Option& Option::range_real(double lo, double hi) {
  opt_->check(CLI::Range(lo, hi));
  return *this;
}

App::App(const std::string& description) : owned_(std::make_unique<CLI::App>(description)), app_(owned_.get()) {}
App::App(CLI::App* sub) : app_(sub) {}
App::~App() = default;

void App::footer(const std::string& text) { app_->footer(text); }
void App::require_subcommand(int n) { app_->require_subcommand(n); }
void App::require_subcommand(std::size_t min, std::size_t max) { app_->require_subcommand(min, max); }
App& App::add_subcommand(const std::string& name, const std::string& description) {
  subs_.push_back(std::unique_ptr<App>(new App(app_->add_subcommand(name, description))));
  return *subs_.back();
}

Option App::add_option(const std::string& name, std::string& value, const std::string& description) {
  return Option(app_->add_option(name, value, description));
}
Option App::add_option(const std::string& name, std::vector<std::string>& values, const std::string& description) {
  return Option(app_->add_option(name, values, description));
}
Option App::add_option(const std::string& name, double& value, const std::string& description) {
  return Option(app_->add_option(name, value, description));
}
Option App::add_option(const std::string& name, int& value, const std::string& description) {
  return Option(app_->add_option(name, value, description));
}
Option App::add_option(const std::string& name, long& value, const std::string& description) {
  return Option(app_->add_option(name, value, description));
}
Option App::add_option(const std::string& name, long long& value, const std::string& description) {
  return Option(app_->add_option(name, value, description));
}
Option App::add_option(const std::string& name, unsigned& value, const std::string& description) {
  return Option(app_->add_option(name, value, description));
}
Option App::add_option(const std::string& name, unsigned long& value, const std::string& description) {
  return Option(app_->add_option(name, value, description));
}
Option App::add_option(const std::string& name, unsigned long long& value, const std::string& description) {
  return Option(app_->add_option(name, value, description));
}
Option App::add_option_function(const std::string& name, std::function<void(std::uint64_t)> on_value,
                                const std::string& description) {
  return Option(app_->add_option_function<std::uint64_t>(name, std::move(on_value), description));
}
void App::add_flag(const std::string& name, bool& value, const std::string& description) {
  app_->add_flag(name, value, description);
}

std::optional<int> App::parse(int argc, const char* const* argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app_->exit(e); }
  return std::nullopt;
}

bool App::parsed() const { return app_->parsed(); }
std::size_t App::count(const std::string& name) const { return app_->count(name); }

}  // namespace bins::cli
