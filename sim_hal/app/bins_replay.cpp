// bins-replay: runs a recording through the firmware's executive and filter
// in virtual time and writes one row per published estimate.
//  - candump -l log of bins-fw with its replay records (BinsStart/BinsTick):
//    the exact replay (sim_hal/include/bins/sim/replay_candump.hpp): every
//    logged tick re-run from the log alone, its frames compared with the
//    logged ones byte for byte; a report line on stderr; exit 3 if any differ.
//  - CSV of samples (t_s,gx_dps,gy_dps,gz_dps), or a candump log without
//    records: the samples on a fixed tick grid from the first sample
//    (bins-sim's gyro.csv replays bins-sim's estimates bit for bit).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include "cli.hpp"

#include "bins/config/config_loader.hpp"
#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/sim/replay_candump.hpp"
#include "bins/sim/replay_csv.hpp"
#include "bins/sim/sim_clock.hpp"
#include "bins/sim/sim_gyro_input.hpp"
#include "replay_log.hpp"

using namespace bins;

namespace {
const char* const kHeader = "t_s,wx_dps,wy_dps,wz_dps,sx_dps,sy_dps,sz_dps,mode\n";

void append_row(std::string& out, const hal::EstimateMessage& m) {
  char b[400];
  std::snprintf(b, sizeof b, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%u\n", static_cast<double>(m.t_ns) / 1e9,
                m.rate_dps[0], m.rate_dps[1], m.rate_dps[2], m.sigma_dps[0], m.sigma_dps[1], m.sigma_dps[2],
                static_cast<unsigned>(m.mode));
  out += b;
}

class RowWriter final : public hal::EstimateOutput {
 public:
  explicit RowWriter(std::string& out) : out_(out) {}
  hal::Status publish(const hal::EstimateMessage& m) override {
    append_row(out_, m);
    ++c_.published;
    return hal::Status::kOk;
  }
  const hal::EstimateOutputCounters& counters() const override { return c_; }

 private:
  std::string& out_;
  hal::EstimateOutputCounters c_{};
};

// Writes `text` to `path` (- = stdout) through a temporary file.
int write_out(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    if (!f.flush()) {
      std::cerr << "bins-replay: cannot write " << tmp << "\n";
      return 1;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::cerr << "bins-replay: cannot write " << path << ": " << ec.message() << "\n";
    return 1;
  }
  return 0;
}

std::string candump_text(const std::vector<protocol::CandumpRecord>& frames) {
  std::string s;
  char b[96];
  for (const protocol::CandumpRecord& r : frames) {
    int n = std::snprintf(b, sizeof b, "(%lld.%06lld) %s %03X#", static_cast<long long>(r.t_ns / 1'000'000'000),
                          static_cast<long long>(r.t_ns % 1'000'000'000 / 1000), r.iface.data(), r.frame.id);
    for (std::uint8_t i = 0; i < r.frame.dlc; ++i)
      n += std::snprintf(b + n, sizeof b - static_cast<std::size_t>(n), "%02X", r.frame.data[i]);
    s.append(b, static_cast<std::size_t>(n));
    s += '\n';
  }
  return s;
}

// The exact replay of a candump log with records. Exit 0 exact, 3 differs.
int replay_exact(const std::vector<protocol::CandumpRecord>& recs, const Params& params, double liftoff_s,
                 const std::string& out_path, const std::string& frames_path) {
  sim::ExactReplayOptions opt;
  opt.liftoff_unix_s = liftoff_s;
  const sim::ExactReplayReport r = sim::replay_candump_exact(recs, params, opt);
  if (!r.ok) {
    std::cerr << "bins-replay: " << r.error << "\n";
    return 2;
  }
  for (const std::string& n : r.notes) std::cerr << "bins-replay: note: " << n << "\n";
  std::fprintf(stderr, "bins-replay: exact replay of %llu ticks (%zu frames read by bins-fw), filter %s: %s\n",
               static_cast<unsigned long long>(r.live_ticks), r.rx_frames, to_string(params.filter.kind),
               sim::summary_line(r).c_str());
  for (std::uint64_t t : r.mismatch_ticks)
    std::fprintf(stderr, "bins-replay: tick %llu differs\n", static_cast<unsigned long long>(t));
  std::string out = kHeader;
  out.reserve(r.estimates.size() * 180 + 64);
  for (const hal::EstimateMessage& m : r.estimates) append_row(out, m);
  if (write_out(out_path, out) != 0) return 1;
  if (!frames_path.empty() && write_out(frames_path, candump_text(r.frames)) != 0) return 1;
  return r.exact() ? 0 : 3;
}

// Samples on a fixed tick grid from the first sample (CSV, or a log without records).
int replay_grid(const std::vector<hal::GyroSample>& samples, const Params& params, double liftoff_s,
                const std::string& out_path) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(params.executive.period_s * 1e9));
  const hal::MonoNs start = samples.front().t_ns - period_ns;
  ExecutiveParams ep = params.executive;
  ep.liftoff_time_s = -1.0;
  if (!std::isnan(liftoff_s)) {
    const double rel = liftoff_s - static_cast<double>(start) / 1e9;
    if (!(rel >= 0.0)) {
      std::cerr << "bins-replay: --liftoff-s " << liftoff_s << " is before the input starts\n";
      return 2;
    }
    ep.liftoff_time_s = rel;
  }
  sim::SimClock clock(start, 0);
  sim::ReplayGyroInput gyro(clock, samples.data(), samples.size());
  FilterBank bank(params);
  std::string out = kHeader;
  out.reserve(samples.size() * 180 + 64);
  RowWriter writer(out);
  ExecutiveWiring w;
  w.clock = &clock;
  w.gyro = &gyro;
  w.sample_wait = &gyro;
  w.output = &writer;
  w.filter = &bank.get(params.filter.kind);
  Executive ex(ep, w);
  if (ex.start_at(start) != ExecStatus::kOk) {
    std::cerr << "bins-replay: executive failed to start (bad parameters)\n";
    return 2;
  }
  // Run until every sample has been consumed; a gap longer than the whole
  // input would be a bug, so the loop is bounded by the time span.
  const std::int64_t span = samples.back().t_ns - start;
  const std::int64_t max_ticks = span / period_ns + 2;
  for (std::int64_t k = 0; k < max_ticks && !gyro.done(); ++k) ex.tick();
  const ExecutiveCounters& c = ex.counters();
  std::fprintf(stderr, "bins-replay: %zu samples, %llu ticks, %llu accepted, %llu rejected, filter %s\n",
               samples.size(), static_cast<unsigned long long>(c.ticks),
               static_cast<unsigned long long>(c.samples_accepted), static_cast<unsigned long long>(c.rejected_total()),
               to_string(params.filter.kind));
  return write_out(out_path, out);
}
}  // namespace

int main(int argc, char** argv) {
  bins::cli::App app{"bins-replay: run a recording through the firmware's executive and filter"};
  std::string input, out_path = "-", config_path, filter, format = "auto", frames_path;
  double liftoff_s = NAN;
  app.add_option("input", input, "recorded samples: CSV (t_s,gx_dps,gy_dps,gz_dps) or a candump -l log of bins-fw")
      .required()
      .existing_file();
  app.add_option("--format", format, "input format").one_of({"auto", "csv", "candump"});
  app.add_option("--out", out_path, "output CSV (t_s,wx_dps,wy_dps,wz_dps,sx_dps,sy_dps,sz_dps,mode); - = stdout");
  app.add_option("--frames-out", frames_path, "exact replay: the replay's own frames as a candump -l log");
  app.add_option("--config", config_path, "firmware TOML config (the flight's: filter, executive, [can] ids)")
      .existing_file();
  app.add_option("--filter", filter, "override filter.kind").one_of({"paper", "flight"});
  app.add_option(
      "--liftoff-s", liftoff_s,
      "override: lift-off at this input time, s (candump logs: Unix time; logged lift-off commands ignored)");
  if (const auto rc = app.parse(argc, argv)) return *rc;

  Params params;
  if (!config_path.empty()) {
    ConfigResult r = load_config_file(config_path, params);
    if (!r.ok) {
      std::cerr << "bins-replay: " << r.error << "\n";
      return 2;
    }
  }
  if (filter == "paper") params.filter.kind = FilterKind::kPaper;
  if (filter == "flight") params.filter.kind = FilterKind::kFlight;

  std::ifstream in(input, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const bool looks_candump = !text.empty() && text[0] == '(';
  if (format == "candump" || (format == "auto" && looks_candump)) {
    std::vector<protocol::CandumpRecord> recs;
    const protocol::CandumpLoad ld = protocol::parse_candump_text(text.data(), text.size(), input, recs);
    if (!ld.ok) {
      std::cerr << "bins-replay: " << ld.error << "\n";
      return 2;
    }
    if (sim::has_replay_records(recs, params.can)) return replay_exact(recs, params, liftoff_s, out_path, frames_path);
    std::cerr << "bins-replay: note: no BinsStart/BinsTick records in the log: samples on a fixed tick grid "
                 "(not the live ticks, not exact)\n";
  }
  sim::ReplayInput rin = sim::read_replay_input(text, format, params);
  if (!rin.ok) {
    std::cerr << "bins-replay: " << input << ": " << rin.error << "\n";
    return 2;
  }
  return replay_grid(rin.samples, params, liftoff_s, out_path);
}
