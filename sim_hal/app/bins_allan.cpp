// bins-allan: Allan deviation of a recorded static gyro log, a fit of the
// data-sheet figures N (angle random walk), B (bias instability), K (rate
// random walk) with their bootstrap uncertainty, a log-log plot, and the
// [sim.error_model] / [filter.flight] keys that reproduce the unit
// (sim_hal/README.md "Allan figures and model parameters"). Input: the CSV
// bins-replay reads (t_s,gx_dps,gy_dps,gz_dps) or a candump -l log, decoded
// by the same readers as bins-replay.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include "cli.hpp"

#include "bins/config/config_loader.hpp"
#include "bins/sim/allan.hpp"
#include "bins/sim/bias_model.hpp"
#include "replay_log.hpp"

namespace fs = std::filesystem;
using namespace bins;
using namespace bins::sim;

namespace {

constexpr std::size_t kMinSamples = 1000;

bool write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  return static_cast<bool>(f.flush());
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The flight filter carries the in-run bias as one Gauss-Markov process
// (bins/estimation/flight_filter.hpp). A flicker floor B wanders by about
// sqrt(2) B between any two intervals from seconds to hours; a Gauss-Markov of
// sigma 2.7 B and tau 100 s covers that over the 10-300 s the filter leans on
// (measured on the sim's adis16350 flicker model: NEES 3-4 in flight).
constexpr double kFilterGmPerB = 2.7;
constexpr double kFilterGmTauS = 100.0;

struct Summary {
  double n = 0, b = 0, k = 0, tau_floor = 0;  // worst axis (largest) of each
};

std::string keys(const Summary& s, double period_s, double lsb, const Vec3& mean) {
  const double white2 = std::max(s.n * s.n / period_s - (lsb > 0.0 ? lsb * lsb / 12.0 : 0.0), 0.0);
  std::ostringstream o;
  o << "# Keys from the largest N, B, K of the three axes, at the log's period T = " << period_s << " s.\n"
    << "[sim.error_model]                    # reproduces this unit in bins-sim / bins-gyro-sim\n"
    << "noise_sigma_dps = " << fmt("%.6g", std::sqrt(white2)) << "     # N / sqrt(T)"
    << (lsb > 0.0 ? " less the quantisation's LSB^2/12" : "") << "\n"
    << "bias_instability_dps = " << fmt("%.6g", s.b) << "  # B\n"
    << "bias_rw_dps_per_sqrt_s = " << fmt("%.6g", s.k) << "  # K\n"
    << "quantisation_lsb_dps = " << fmt("%.6g", lsb) << "  # output grid found in the log (0: none)\n"
    << "random_drift_deg_per_sqrt_h = 0.0   # the paper's domega/sqrt(t) is not a term of this model\n"
    << "bias_sigma_dps = 0.0                # the turn-on bias: one static log shows one value, not its spread:\n"
    << "turn_on_bias_sigma_dps = 0.0        # mean of this log " << fmt("%.5f", mean.x()) << ", "
    << fmt("%.5f", mean.y()) << ", " << fmt("%.5f", mean.z()) << " deg/s (Earth rate included)\n"
    << "[filter.flight]\n"
    << "measurement_noise_dps2 = " << fmt("%.6g", s.n * s.n / period_s) << "  # N^2 / T: white variance per sample\n"
    << "bias_gm_sigma_dps = " << fmt("%.6g", kFilterGmPerB * s.b)
    << "  # 2.7 B: the in-flight Gauss-Markov bias whose wander over 10-300 s covers a flicker floor B\n"
    << "bias_gm_tau_s = " << fmt("%.6g", kFilterGmTauS) << "  # (flight_filter.hpp; tuned on the sim's flicker model)\n"
    << "bias_rw_dps_per_sqrt_s = " << fmt("%.6g", s.k) << "  # K\n";
  if (std::abs(period_s - 0.04) > 1e-6) {
    o << "# note: the firmware samples at 0.04 s; per-sample keys there: measurement_noise_dps2 = N^2 / 0.04 = "
      << fmt("%.6g", s.n * s.n / 0.04) << "\n";
  }
  return o.str();
}

std::string table(const allan::AxisResult* r) {
  std::ostringstream o;
  o << "axis  N [deg/sqrt(s)]          B [deg/s]                K [deg/s/sqrt(s)]        floor tau [s]  min ADEV "
       "[deg/s]\n";
  auto cell = [](const allan::Figure& f) {
    char b[64];
    std::snprintf(b, sizeof b, "%-10.4g +- %-10.2g ", f.value, f.sigma);
    return std::string(b);
  };
  for (int a = 0; a < 3; ++a) {
    char b[64];
    std::snprintf(b, sizeof b, "%-13.4g  %.4g", r[a].tau_floor_s, r[a].min_adev);
    o << "xyz"[a] << "     " << cell(r[a].n) << cell(r[a].b) << cell(r[a].k) << b << "\n";
  }
  o << "(value: the fit less its bias, the bootstrap's mean offset -- on x: N " << fmt("%.2g", r[0].n.bias) << ", B "
    << fmt("%.2g", r[0].b.bias) << ", K " << fmt("%.2g", r[0].k.bias)
    << "; +- : 1-sigma, the bootstrap's spread; 95 % interval: +- 1.96 sigma)\n";
  return o.str();
}

std::string curve_csv(const allan::AxisResult* r) {
  std::ostringstream o;
  o << "tau_s,adev_x_dps,adev_y_dps,adev_z_dps,rel_err,fit_x_dps,fit_y_dps,fit_z_dps\n";
  const allan::Curve& c = r[0].curve;
  for (std::size_t j = 0; j < c.tau_s.size(); ++j) {
    o << fmt("%.9g", c.tau_s[j]);
    for (int a = 0; a < 3; ++a) o << "," << fmt("%.9g", std::sqrt(r[a].curve.avar[j]));
    o << "," << fmt("%.4g", 1.0 / std::sqrt(2.0 * c.edf[j]));
    for (int a = 0; a < 3; ++a) o << "," << fmt("%.9g", std::sqrt(r[a].coeff.avar(c.tau_s[j])));
    o << "\n";
  }
  return o.str();
}

std::string plot_script(const fs::path& dir, const std::string& title, const allan::AxisResult* r) {
  std::ostringstream g;
  const std::string csv = (dir / "allan.csv").string();
  g << "set terminal pngcairo size 1000,750 font ',10'\nset output '" << (dir / "allan.png").string() << "'\n"
    << "set datafile separator ','\nset logscale xy\nset grid xtics ytics mxtics mytics\nset key top right\n"
    << "set xlabel 'tau [s]'\nset ylabel 'Allan deviation [deg/s]'\nset format y '%.0e'\n"
    << "set title \"" << title << "\"\n";
  double lo = INFINITY, hi = 0.0;
  for (int a = 0; a < 3; ++a) {
    for (double v : r[a].curve.avar) {
      lo = std::min(lo, std::sqrt(v));
      hi = std::max(hi, std::sqrt(v));
    }
  }
  if (hi > 0.0) g << "set yrange [" << 0.3 * lo << ":" << 2.0 * hi << "]\n";
  const char* col[3] = {"#1f77b4", "#2ca02c", "#d62728"};
  g << "plot ";
  for (int a = 0; a < 3; ++a) {
    g << (a ? ", " : "") << "'" << csv << "' every ::1 using 1:" << 2 + a << ":($" << 2 + a << "*(1-$5)):($" << 2 + a
      << "*(1+$5)) with yerrorbars pt 7 ps 0.5 lc rgb '" << col[a] << "' title '"
      << "xyz"[a] << "', '' every ::1 using 1:" << 6 + a << " with lines lw 1.5 lc rgb '" << col[a] << "' title 'fit "
      << "xyz"[a] << "'";
  }
  // Asymptotes of the x fit: N / sqrt(tau), B, K sqrt(tau / 3).
  const double n = r[0].n.value, b = r[0].b.value, k = r[0].k.value;
  g << ", " << n << "/sqrt(x) dt 2 lc rgb 'gray' title 'N/sqrt(tau) (x)'"
    << ", " << b << " dt 3 lc rgb 'gray' title 'B (x)'"
    << ", " << k << "*sqrt(x/3) dt 4 lc rgb 'gray' title 'K sqrt(tau/3) (x)'\n";
  return g.str();
}

}  // namespace

int main(int argc, char** argv) {
  bins::cli::App app{"bins-allan: Allan deviation of a static gyro log, N/B/K fit, plot and config keys"};
  std::string input, format = "auto", config_path, out_dir = "out/allan";
  bool no_plot = false;
  allan::Options opt;
  app.add_option("input", input, "static log: CSV (t_s,gx_dps,gy_dps,gz_dps) or candump -l log")
      .required()
      .existing_file();
  app.add_option("--format", format, "input format").one_of({"auto", "csv", "candump"});
  app.add_option("--config", config_path, "firmware TOML config ([can] ids of a candump log)").existing_file();
  app.add_option("--out", out_dir, "output directory (allan.csv, allan.toml, allan.gp, allan.png)");
  app.add_option("--bootstrap", opt.bootstrap, "bootstrap replicas for the uncertainty (0: none)").range(0, 1000);
  app.add_option("--seed", opt.seed, "seed of the bootstrap");
  app.add_option("--per-decade", opt.per_decade, "tau points per decade").range(2, 20);
  app.add_flag("--no-plot", no_plot, "do not run gnuplot");
  if (const auto rc = app.parse(argc, argv)) return *rc;

  Params params;
  if (!config_path.empty()) {
    const ConfigResult r = load_config_file(config_path, params);
    if (!r.ok) {
      std::cerr << "bins-allan: " << r.error << "\n";
      return 2;
    }
  }
  std::ifstream in(input, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const ReplayInput rin = read_replay_input(ss.str(), format, params);
  if (!rin.ok) {
    std::cerr << "bins-allan: " << input << ": " << rin.error << "\n";
    return 2;
  }
  // A candump log's times are bus receive times, jittered by the receiver's
  // scheduling; the sensor samples on its own clock: use its sequence count.
  const std::vector<double> t = allan::sample_times(rin.samples, rin.candump);
  std::vector<double> axes[3];
  for (const hal::GyroSample& s : rin.samples) {
    for (int a = 0; a < 3; ++a) axes[a].push_back(s.rate_dps[static_cast<std::size_t>(a)]);
  }
  allan::Sampling smp;
  if (const std::string e = allan::check_sampling(t, axes, kMinSamples, smp); !e.empty()) {
    std::cerr << "bins-allan: " << input << ": " << e << "\n";
    return 2;
  }
  std::printf("bins-allan: %s: %zu samples, period %.6g s, %.1f s, %zu gap(s)%s\n", input.c_str(), t.size(),
              smp.period_s, t.back(), smp.gaps,
              smp.lsb > 0.0 ? (", output grid " + fmt("%.6g", smp.lsb) + " deg/s").c_str() : "");
  allan::AxisResult r[3];
  Summary s;
  Vec3 mean = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    r[a] = allan::analyse(axes[a].data(), axes[a].size(), smp.period_s, opt, static_cast<std::uint32_t>(a));
    s.n = std::max(s.n, r[a].n.value);
    s.b = std::max(s.b, r[a].b.value);
    s.k = std::max(s.k, r[a].k.value);
    s.tau_floor = std::max(s.tau_floor, r[a].tau_floor_s);
    for (double v : axes[a]) mean[a] += v / static_cast<double>(axes[a].size());
  }
  const std::string tab = table(r), key = keys(s, smp.period_s, smp.lsb, mean);
  std::cout << tab << "\n" << key;
  std::error_code ec;
  const fs::path dir(out_dir);
  fs::create_directories(dir, ec);
  if (ec || !write_file(dir / "allan.csv", curve_csv(r)) || !write_file(dir / "allan.toml", key)) {
    std::cerr << "bins-allan: cannot write to " << out_dir << "\n";
    return 1;
  }
  if (!no_plot) {
    const std::string title = "Allan deviation: " + fs::path(input).filename().string() + " (N " +
                              fmt("%.3g", r[0].n.value) + ", B " + fmt("%.3g", r[0].b.value) + ", K " +
                              fmt("%.3g", r[0].k.value) + " on x)";
    if (!write_file(dir / "allan.gp", plot_script(dir, title, r))) {
      std::cerr << "bins-allan: cannot write allan.gp\n";
      return 1;
    }
    const std::string cmd = "gnuplot '" + (dir / "allan.gp").string() + "' 2>'" + (dir / "gnuplot.log").string() + "'";
    if (std::system(cmd.c_str()) != 0) {
      std::cerr << "bins-allan: gnuplot failed (see " << (dir / "gnuplot.log").string() << "); is gnuplot installed?\n";
      return 1;
    }
  }
  std::cout << "report: " << (dir / "allan.toml").string() << (no_plot ? "" : ", " + (dir / "allan.png").string())
            << "\n";
  return 0;
}
