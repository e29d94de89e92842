// bins-truth-stats: what each [sim.dynamics] model and the adis16350 gyro
// preset produce, over many runs -- the figures of sim_hal/README.md.
// Per model: the true rate's RMS per axis over the flight and its deviation
// from the [program] the firmware knows (RMS, p99, max), then the observed
// range of each profile's characteristic (drawn parameters and what the truth
// shows); for the gyro preset, how far its in-run bias wanders.
//   bins-truth-stats [--runs N] [--seed S] [--model NAME]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include "cli.hpp"

#include "bins/sim/gyro_model.hpp"

using namespace bins;
using namespace bins::sim;

namespace {

constexpr double kT = 0.04;

struct MinMax {
  double lo = INFINITY, hi = -INFINITY;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  std::string str(const char* f = "%.3g") const {
    char b[80];
    char fmt[40];
    std::snprintf(fmt, sizeof fmt, "%s .. %s", f, f);
    std::snprintf(b, sizeof b, fmt, lo, hi);
    return b;
  }
};

double pct(std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// One run's truth and deviation at t = k T over the programme.
struct Flight {
  std::vector<Vec3> truth, dev;
};

Flight fly(GyroModel& m, const SimParams& s, const FlightProgram& p) {
  Flight f;
  for (int k = 1; k * kT <= s.pad_s + p.end_s + 1e-9; ++k) {
    const GyroTruthSample g = m.sample(k * kT);
    if (g.flight_time_s < 0.0) continue;
    f.truth.push_back(g.truth_dps);
    f.dev.push_back(g.truth_dps - g.nominal_dps);
  }
  return f;
}

void profile_lines(const VehicleDynamics& v, const Flight& f, std::vector<MinMax>& mm) {
  const auto t_of = [](std::size_t k) { return static_cast<double>(k) * kT; };  // flight time of sample k
  mm.resize(8);
  switch (v.model()) {
    case DynamicsModel::kDispersed:
      for (std::size_t i = 1; i < v.timeline().num_stages; ++i) {
        mm[0].add(v.timeline().stage_start_s[i] - FlightProgram::paper2012().stages[i].start_s);
        mm[1].add(v.programme().ramp_s(i));
      }
      for (std::size_t i = 0; i < v.timeline().num_stages; ++i) {
        const double mid = 0.5 * (v.timeline().stage_start_s[i] + v.timeline().stage_end_s(i));
        const Vec3 off = v.programme().rate_dps(mid) - FlightProgram::paper2012().stages[i].rate_dps;
        mm[2].add(off.z());
        mm[3].add(off.x());
      }
      break;
    case DynamicsModel::kGravityTurn:
    case DynamicsModel::kCombined: {
      const ProgrammePart::GravityTurn& g = v.programme().gravity_turn();
      mm[0].add(g.vertical_s);
      mm[1].add(g.kick_rate_dps);
      double s = 0, n = 0, s1 = 0, n1 = 0;
      for (std::size_t k = 0; k < f.truth.size(); ++k) {
        const double t = t_of(k), q = v.programme().rate_dps(t).z();
        if (t >= 60 && t <= 100) {
          s += q;
          ++n;
        }
        if (t < v.timeline().stage_start_s[1]) {
          s1 += q;
          ++n1;
        }
      }
      mm[2].add(s / n);
      mm[3].add(s1 / n1);
      mm[4].add(v.programme().rate_dps(v.timeline().stage_start_s[1] + 6.0).z());
      mm[5].add(v.programme().rate_dps(v.timeline().stage_start_s[2] - 1.0).z());
      mm[6].add(v.programme().rate_dps(v.timeline().stage_start_s[2] + 6.0).z());
      mm[7].add(g.end_gamma_deg);
      break;
    }
    case DynamicsModel::kOscillation:
      for (const ModesPart::Mode& m : v.modes().modes()) {
        mm[static_cast<std::size_t>(m.kind)].add(m.rms_dps);
        mm[3 + static_cast<std::size_t>(m.kind)].add(v.modes().frequency_hz(m, 0.0));
        if (m.kind == ModesPart::kSlosh) mm[6].add(v.modes().frequency_hz(m, v.timeline().stage_end_s(0) - 1e-3));
      }
      break;
    case DynamicsModel::kSeparation:
      for (std::size_t i = 0; i < v.events().num_tipoffs(); ++i) {
        const EventsPart::TipOff& e = v.events().tipoff(i);
        const bool fairing = i + 1 == v.events().num_tipoffs();
        for (int a = 0; a < 3; ++a) {
          mm[fairing ? 2 : a == 0 ? 0 : 1].add(std::abs(e.amp_dps[a]));
          mm[3].add(3.0 * e.tau_s[a]);
          if (e.f_hz[a] > 0.0) mm[4].add(e.f_hz[a]);
        }
      }
      mm[5].add(v.timeline().fairing_s);
      break;
    case DynamicsModel::kGust:
    case DynamicsModel::kRollProgramme: {
      const int axis_lo = v.model() == DynamicsModel::kGust ? 1 : 0,
                axis_hi = v.model() == DynamicsModel::kGust ? 2 : 0;
      for (int a = axis_lo; a <= axis_hi; ++a) {
        double first = -1, last = -1, peak = 0;
        for (std::size_t k = 0; k < f.dev.size(); ++k) {
          if (std::abs(f.dev[k][a]) > 1e-3) {  // well above the paper's truth walk (~3e-5 RMS)
            if (first < 0) first = t_of(k);
            last = t_of(k);
            peak = std::max(peak, std::abs(f.dev[k][a]));
          }
        }
        mm[0].add(first);
        mm[1].add(last);
        mm[2].add(last - first);
        mm[3].add(peak);
      }
      break;
    }
    default: break;
  }
}

void print_profile(DynamicsModel m, const std::vector<MinMax>& mm) {
  auto line = [](const char* what, const MinMax& x, const char* f = "%.3g") {
    if (x.lo <= x.hi) std::printf("    %-58s %s\n", what, x.str(f).c_str());
  };
  switch (m) {
    case DynamicsModel::kDispersed:
      line("staging time - nominal [s] (+-3)", mm[0]);
      line("staging ramp [s] (1-5)", mm[1]);
      line("stage offset from nominal, pitch z [deg/s]", mm[2]);
      line("stage offset from nominal, roll x (N(0, 0.05)) [deg/s]", mm[3]);
      break;
    case DynamicsModel::kGravityTurn:
    case DynamicsModel::kCombined:
      line("vertical rise [s] (8-20)", mm[0]);
      line("kick rate [deg/s] (0.5-1.5)", mm[1]);
      line("mean pitch rate 60-100 s [deg/s] (Falcon 9 ~-0.6)", mm[2]);
      line("stage-1 mean pitch rate [deg/s] (program -0.59)", mm[3]);
      line("stage 2 start / 6 s in [deg/s] (-0.05...-0.25)", mm[4]);
      line("stage 2 end [deg/s]", mm[5]);
      line("stage 3, 6 s in [deg/s] (program +0.1)", mm[6]);
      line("flight-path angle at first staging [deg]", mm[7]);
      break;
    case DynamicsModel::kOscillation:
      line("control limit cycle RMS [deg/s] (0.02-0.2)", mm[0]);
      line("slosh RMS [deg/s] (0.01-0.1)", mm[1]);
      line("bending RMS [deg/s] (0.005-0.05)", mm[2]);
      line("control frequency [Hz] (0.1-0.4)", mm[3]);
      line("slosh frequency at lift-off [Hz]", mm[4]);
      line("slosh frequency at the end of stage 1 [Hz] (<= 1.2)", mm[6]);
      line("bending frequency [Hz] (1.5-8)", mm[5]);
      break;
    case DynamicsModel::kSeparation:
      line("tip-off roll x at staging [deg/s] (0.5-3)", mm[0]);
      line("tip-off pitch/yaw at staging [deg/s] (0.2-2)", mm[1]);
      line("fairing kick [deg/s] (0.05-0.3)", mm[2]);
      line("recapture (to 5 %) [s] (1-5)", mm[3]);
      line("oscillating recapture frequency [Hz] (0.2-0.5)", mm[4]);
      line("fairing jettison [s from lift-off]", mm[5]);
      break;
    case DynamicsModel::kGust:
    case DynamicsModel::kRollProgramme:
      line(m == DynamicsModel::kGust ? "gust starts [s] (>= 50)" : "roll starts [s] (8-20)", mm[0]);
      line(m == DynamicsModel::kGust ? "gust ends [s] (<= 90)" : "roll ends [s]", mm[1]);
      line(m == DynamicsModel::kGust ? "gust length [s] (2-10)" : "roll length [s] (5-20)", mm[2]);
      line(m == DynamicsModel::kGust ? "gust peak [deg/s] (0.1-0.5)" : "roll rate [deg/s] (1-5)", mm[3]);
      break;
    default: break;
  }
}

void model_stats(DynamicsModel model, std::uint32_t runs, std::uint64_t seed) {
  SimParams s;
  s.dynamics.model = model;
  const FlightProgram p = FlightProgram::paper2012();
  GyroModel m(s, p);
  double sum_t2[3] = {0, 0, 0}, sum_d2[3] = {0, 0, 0}, mx[3] = {0, 0, 0};
  std::vector<double> absdev[3];
  std::vector<MinMax> mm;
  std::size_t n = 0;
  for (std::uint32_t r = 0; r < runs; ++r) {
    m.start_run(seed, r);
    const Flight f = fly(m, s, p);
    for (std::size_t k = 0; k < f.truth.size(); ++k, ++n) {
      for (int a = 0; a < 3; ++a) {
        sum_t2[a] += f.truth[k][a] * f.truth[k][a];
        sum_d2[a] += f.dev[k][a] * f.dev[k][a];
        mx[a] = std::max(mx[a], std::abs(f.dev[k][a]));
        if (k % 5 == 0) absdev[a].push_back(std::abs(f.dev[k][a]));  // p99 from every 5th sample
      }
    }
    profile_lines(m.dynamics(), f, mm);
  }
  std::printf("%-15s", to_string(model));
  for (int a = 0; a < 3; ++a) {
    std::printf("  %c: %.4f / %.4f / %.4f / %.4f", "xyz"[a], std::sqrt(sum_t2[a] / static_cast<double>(n)),
                std::sqrt(sum_d2[a] / static_cast<double>(n)), pct(absdev[a], 0.99), mx[a]);
  }
  std::printf("\n");
  print_profile(model, mm);
}

// How far the preset's in-run bias (turn-on constant excluded) wanders as a
// bench sees it: the change between consecutive 100-s means (sqrt(2) x the
// Allan deviation at 100 s), and between the first and last 10-s means of a
// flight.
void gyro_stats(std::uint32_t runs, std::uint64_t seed) {
  SimParams s;
  s.error_model = SimErrorModelParams::adis16350();
  GyroModel m(s, FlightProgram::paper2012());
  std::vector<double> d100, dflight, turn_on;
  auto mean = [](const std::vector<double>& v, std::size_t from, std::size_t len) {
    double a = 0;
    for (std::size_t k = from; k < from + len; ++k) a += v[k];
    return a / static_cast<double>(len);
  };
  for (std::uint32_t r = 0; r < runs; ++r) {
    m.start_run(seed, r);
    std::vector<double> b;
    for (int k = 1; k * kT <= s.pad_s + 1029.0 + 1e-9; ++k) {
      m.sample(k * kT);
      b.push_back((m.in_run_bias().total_dps() - m.in_run_bias().turn_on_dps()).x());
    }
    const auto w = static_cast<std::size_t>(100.0 / kT), w10 = static_cast<std::size_t>(10.0 / kT);
    for (std::size_t k = 0; k + 2 * w <= b.size(); k += w) d100.push_back(mean(b, k + w, w) - mean(b, k, w));
    dflight.push_back(mean(b, b.size() - w10, w10) - mean(b, static_cast<std::size_t>(60.0 / kT), w10));
    turn_on.push_back(m.in_run_bias().turn_on_dps().x());
  }
  auto rms = [](const std::vector<double>& v) {
    double s2 = 0;
    for (double x : v) s2 += x * x;
    return std::sqrt(s2 / static_cast<double>(v.size()));
  };
  std::vector<double> a100;
  for (double x : d100) a100.push_back(std::abs(x));
  std::printf(
      "gyro preset adis16350 (%u runs, x axis): change between consecutive 100-s means of the in-run bias: "
      "RMS %.4f deg/s, p95 |.| %.4f; lift-off to end of flight (10-s means): RMS %.4f; turn-on bias RMS %.3f\n",
      runs, rms(d100), pct(a100, 0.95), rms(dflight), rms(turn_on));
}

}  // namespace

int main(int argc, char** argv) {
  bins::cli::App app{"bins-truth-stats: statistics of the sim's vehicle-motion models and gyro preset"};
  std::uint32_t runs = 100;
  std::uint64_t seed = 1;
  std::string only;
  app.add_option("--runs", runs, "runs per model").range(1u, 100000u);
  app.add_option("--seed", seed, "seed");
  app.add_option("--model", only, "one model only");
  if (const auto rc = app.parse(argc, argv)) return *rc;
  std::printf("bins-truth-stats: %u runs per model, seed %llu, flight 0-1029 s at 25 Hz (paper program)\n", runs,
              static_cast<unsigned long long>(seed));
  std::printf(
      "per axis: truth RMS / RMS of (truth - program) / p99 |truth - program| / max, deg/s; "
      "then observed ranges (min .. max over runs), the issue's range in brackets\n");
  for (std::size_t i = 0; i < kDynamicsModelNames.size(); ++i) {
    if (!only.empty() && only != kDynamicsModelNames[i]) continue;
    model_stats(static_cast<DynamicsModel>(i), runs, seed);
  }
  if (only.empty() || only == "adis16350") gyro_stats(runs, seed);
  return 0;
}
