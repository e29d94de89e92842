#include "bench_scenario.hpp"

#include <toml++/toml.h>
#include <fstream>
#include <set>
#include <sstream>

namespace bins::bench {

const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::kNone: return "none";
    case FaultKind::kSilence: return "silence";
    case FaultKind::kBadCrc: return "bad-crc";
    case FaultKind::kWrongDlc: return "wrong-dlc";
    case FaultKind::kNan: return "nan";
    case FaultKind::kOutlier: return "outlier";
    case FaultKind::kSeqGap: return "seq-gap";
    case FaultKind::kDuplicate: return "duplicate";
  }
  return "?";
}

bool fault_from_string(const std::string& s, FaultKind& out) {
  for (int i = 1; i <= static_cast<int>(FaultKind::kDuplicate); ++i) {
    if (s == to_string(static_cast<FaultKind>(i))) {
      out = static_cast<FaultKind>(i);
      return true;
    }
  }
  return false;
}

namespace {

struct Reader {
  std::string source;
  std::string error;

  bool fail(const std::string& key, const std::string& msg) {
    if (error.empty()) error = source + ": '" + key + "': " + msg;
    return false;
  }
  bool keys(const toml::table& t, const std::string& prefix, std::set<std::string> allowed) {
    for (const auto& [k, _] : t) {
      if (!allowed.count(std::string(k.str()))) return fail(prefix + std::string(k.str()), "unknown key");
    }
    return true;
  }
  bool num(const toml::table& t, const std::string& prefix, const char* key, double& v, double lo, double hi) {
    const auto* n = t.get(key);
    if (n == nullptr) return true;
    std::optional<double> d = n->value<double>();
    if (!d) return fail(prefix + key, "expected a number");
    if (!(*d >= lo && *d <= hi)) {
      std::ostringstream os;
      os << "value " << *d << " outside [" << lo << ", " << hi << "]";
      return fail(prefix + key, os.str());
    }
    v = *d;
    return true;
  }
  template <typename I>
  bool integer(const toml::table& t, const std::string& prefix, const char* key, I& v, long long lo, long long hi) {
    const auto* n = t.get(key);
    if (n == nullptr) return true;
    auto d = n->value<long long>();
    if (!d || !n->is_integer()) return fail(prefix + key, "expected an integer");
    if (*d < lo || *d > hi)
      return fail(prefix + key,
                  "value " + std::to_string(*d) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    v = static_cast<I>(*d);
    return true;
  }
  bool str(const toml::table& t, const std::string& prefix, const char* key, std::string& v) {
    const auto* n = t.get(key);
    if (n == nullptr) return true;
    auto s = n->value<std::string>();
    if (!s) return fail(prefix + key, "expected a string");
    v = *s;
    return true;
  }
  bool boolean(const toml::table& t, const std::string& prefix, const char* key, bool& v) {
    const auto* n = t.get(key);
    if (n == nullptr) return true;
    auto b = n->value<bool>();
    if (!b) return fail(prefix + key, "expected true or false");
    v = *b;
    return true;
  }
};

bool parse(Reader& r, const toml::table& root, Scenario& sc) {
  if (!r.keys(root, "", {"scenario", "liftoff", "flags", "fault", "limits"})) return false;
  if (const auto* t = root["scenario"].as_table()) {
    const std::string p = "scenario.";
    if (!r.keys(*t, p, {"name", "pad_s", "flight_s", "seed"}) || !r.str(*t, p, "name", sc.name) ||
        !r.num(*t, p, "pad_s", sc.pad_s, 1.0, 3600.0) || !r.num(*t, p, "flight_s", sc.flight_s, 1.0, 7200.0) ||
        !r.integer(*t, p, "seed", sc.seed, 0, (1LL << 62)))
      return false;
  }
  if (const auto* t = root["liftoff"].as_table()) {
    const std::string p = "liftoff.";
    std::string m = "can-command";
    if (!r.keys(*t, p, {"method", "exec", "gpio_chip", "gpio_line", "active_low", "pulse_s"}) ||
        !r.str(*t, p, "method", m) || !r.str(*t, p, "exec", sc.liftoff_exec) ||
        !r.str(*t, p, "gpio_chip", sc.liftoff_gpio_chip) ||
        !r.integer(*t, p, "gpio_line", sc.liftoff_gpio_line, 0, 1023) ||
        !r.boolean(*t, p, "active_low", sc.liftoff_gpio_active_low) ||
        !r.num(*t, p, "pulse_s", sc.liftoff_pulse_s, 0.001, 10.0))
      return false;
    if (m == "none") sc.liftoff = LiftoffMethod::kNone;
    else if (m == "exec") sc.liftoff = LiftoffMethod::kExec;
    else if (m == "can-command") sc.liftoff = LiftoffMethod::kCanCommand;
    else if (m == "gpio") sc.liftoff = LiftoffMethod::kGpio;
    else return r.fail(p + "method", "'" + m + "' is not none, exec, can-command or gpio");
    if (sc.liftoff == LiftoffMethod::kExec && sc.liftoff_exec.empty())
      return r.fail(p + "exec", "required for method exec");
    if (sc.liftoff == LiftoffMethod::kGpio && sc.liftoff_gpio_chip.empty())
      return r.fail(p + "gpio_chip", "required for method gpio");
  }
  if (const auto* t = root["flags"].as_table()) {
    const std::string p = "flags.";
    std::string m = "none";
    if (!r.keys(*t, p, {"sense", "chip", "lines", "consumer"}) || !r.str(*t, p, "sense", m) ||
        !r.str(*t, p, "chip", sc.flags_chip) || !r.str(*t, p, "consumer", sc.expect_consumer))
      return false;
    if (m == "none") sc.flags = FlagSenseMethod::kNone;
    else if (m == "debugfs") sc.flags = FlagSenseMethod::kDebugfs;
    else if (m == "gpiod") sc.flags = FlagSenseMethod::kGpiod;
    else return r.fail(p + "sense", "'" + m + "' is not none, debugfs or gpiod");
    if (const auto* arr = t->get_as<toml::array>("lines")) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const auto* pair = arr->get_as<toml::array>(i);
        const std::string k = p + "lines[" + std::to_string(i) + "]";
        if (pair == nullptr || pair->size() != 2) return r.fail(k, "expected [output_bit, line_offset]");
        auto b = pair->get(0)->value<long long>();
        auto o = pair->get(1)->value<long long>();
        if (!b || !o || *b < 0 || *b > 34 || *o < 0 || *o > 1023)
          return r.fail(k, "output bit 0..34 (0-31 flags, 32 heartbeat, 33 navigate, 34 healthy), offset 0..1023");
        sc.flag_lines.push_back({static_cast<std::uint32_t>(*b), static_cast<std::uint32_t>(*o)});
      }
    }
    if (sc.flags != FlagSenseMethod::kNone && sc.flag_lines.empty())
      return r.fail(p + "lines", "required when sensing");
  }
  if (const auto* arr = root["fault"].as_array()) {
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const auto* t = arr->get_as<toml::table>(i);
      const std::string p = "fault[" + std::to_string(i) + "].";
      if (t == nullptr) return r.fail(p, "expected a table ([[fault]])");
      FaultSpec f;
      std::string kind;
      if (!r.keys(*t, p, {"kind", "at_flight_s", "count", "magnitude_dps"}) || !r.str(*t, p, "kind", kind) ||
          !r.num(*t, p, "at_flight_s", f.at_flight_s, 0.0, 7200.0) || !r.integer(*t, p, "count", f.count, 1, 10000) ||
          !r.num(*t, p, "magnitude_dps", f.magnitude_dps, 0.1, 300.0))
        return false;
      if (!fault_from_string(kind, f.kind))
        return r.fail(p + "kind",
                      "'" + kind + "' is not silence, bad-crc, wrong-dlc, nan, outlier, seq-gap or duplicate");
      if (f.at_flight_s >= sc.flight_s) return r.fail(p + "at_flight_s", "after the end of the flight phase");
      sc.faults.push_back(f);
    }
  }
  if (const auto* t = root["limits"].as_table()) {
    const std::string p = "limits.";
    Limits& l = sc.limits;
    if (!r.keys(
            *t, p,
            {"period_tolerance_ms", "period_p99_ms", "extra_missed_ticks", "latency_p99_ms", "latency_max_ms",
             "band_dps", "settle_s", "sigma_coverage_min", "liftoff_max_s", "startup_timeout_s", "error_frame_abort_s",
             "flag_mismatch_max", "schedule_tolerance_ms", "flag_edge_delay_ms", "min_schedule_edges"}) ||
        !r.num(*t, p, "period_tolerance_ms", l.period_tolerance_ms, 0.001, 100) ||
        !r.num(*t, p, "period_p99_ms", l.period_p99_ms, 0, 1000) ||
        !r.num(*t, p, "extra_missed_ticks", l.extra_missed_ticks, 0, 100000) ||
        !r.num(*t, p, "latency_p99_ms", l.latency_p99_ms, 0.01, 1000) ||
        !r.num(*t, p, "latency_max_ms", l.latency_max_ms, 0.01, 10000) ||
        !r.num(*t, p, "settle_s", l.settle_s, 0, 100) ||
        !r.num(*t, p, "sigma_coverage_min", l.sigma_coverage_min, 0, 1) ||
        !r.num(*t, p, "liftoff_max_s", l.liftoff_max_s, 0.001, 60) ||
        !r.num(*t, p, "startup_timeout_s", l.startup_timeout_s, 0.1, 600) ||
        !r.num(*t, p, "error_frame_abort_s", l.error_frame_abort_s, 0.1, 600) ||
        !r.integer(*t, p, "flag_mismatch_max", l.flag_mismatch_max, 0, 100000) ||
        !r.num(*t, p, "schedule_tolerance_ms", l.schedule_tolerance_ms, 0, 10000) ||
        !r.num(*t, p, "flag_edge_delay_ms", l.flag_edge_delay_ms, 1, 10000) ||
        !r.integer(*t, p, "min_schedule_edges", l.min_schedule_edges, 0, 100000))
      return false;
    if (const auto* b = t->get_as<toml::array>("band_dps")) {
      l.band_dps.clear();
      for (std::size_t i = 0; i < b->size(); ++i) {
        auto d = b->get(i)->value<double>();
        if (!d || !(*d > 0 && *d < 100))
          return r.fail(p + "band_dps[" + std::to_string(i) + "]", "expected 0 < band < 100 deg/s");
        l.band_dps.push_back(*d);
      }
      if (l.band_dps.empty()) return r.fail(p + "band_dps", "at least one band");
    }
  }
  return true;
}

}  // namespace

ScenarioResult load_scenario_string(const std::string& text, const std::string& source, Scenario& out) {
  ScenarioResult res;
  toml::parse_result pr = toml::parse(text, source);
  if (!pr) {
    std::ostringstream os;
    os << source << ":" << pr.error().source().begin.line << ":" << pr.error().source().begin.column << ": "
       << pr.error().description();
    res.error = os.str();
    return res;
  }
  Reader r{source, {}};
  Scenario sc;
  if (!parse(r, pr.table(), sc)) {
    res.error = r.error;
    return res;
  }
  out = std::move(sc);
  res.ok = true;
  return res;
}

ScenarioResult load_scenario_file(const std::string& path, Scenario& out) {
  std::ifstream f(path);
  if (!f) return {false, path + ": cannot open"};
  std::stringstream ss;
  ss << f.rdbuf();
  return load_scenario_string(ss.str(), path, out);
}

}  // namespace bins::bench
