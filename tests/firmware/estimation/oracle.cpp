#include "oracle.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "bins/sim/gyro_model.hpp"
#include "bins/sim/monte_carlo.hpp"

namespace bins::oracle {

const std::vector<double>& q_grid_dps2() {
  static const std::vector<double> g = {0.0,  1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 3e-6,
                                        1e-5, 3e-5,  1e-4, 3e-4, 1e-3, 3e-3, 1e-2};
  return g;
}
const std::vector<double>& step_sigma_grid_dps() {
  static const std::vector<double> g = {0.0, 0.01, 0.03, 0.1, 0.3, 1.0};
  return g;
}

namespace {

struct Combo {
  double q, s2;
};

std::vector<Combo> combos() {
  std::vector<Combo> c;
  for (double q : q_grid_dps2()) {
    for (double s : step_sigma_grid_dps()) c.push_back({q, s * s});
  }
  return c;
}

// The drift term's time, as the sensor model defines it (sim_hal gyro_model.cpp).
double drift_time(const Params& p, const sim::GyroTruthSample& s) {
  const DriftTimeOrigin o = p.sim.error_model.drift_time_origin;
  const bool in_flight = s.flight_time_s >= 0.0;
  double t = s.t_s;
  if (o == DriftTimeOrigin::kLiftoff && in_flight) t = s.flight_time_s;
  if (o == DriftTimeOrigin::kStageStart && in_flight) {
    const int st = p.program.stage_at(s.flight_time_s);
    if (st >= 0) t = s.flight_time_s - p.program.stages[static_cast<std::size_t>(st)].start_s;
  }
  return std::max(t, 0.04);
}

// One run through a set of family members: fn(k, member, error) per flight sample.
template <typename Fn>
void fly(const Params& p, std::uint64_t seed, std::uint32_t run, const std::vector<Combo>& members, Fn&& fn) {
  sim::GyroModel gm(p.sim, p.program);
  gm.start_run(seed, run);
  const double period = p.executive.period_s;
  const double total = p.sim.duration_s > 0.0 ? p.sim.duration_s : p.sim.pad_s + p.program.end_s;
  const auto n = static_cast<std::uint64_t>(std::llround(total / period));
  const Mat3 cal_inv = p.calibration.matrix.inverse();
  const bool drift = p.sim.error_model.random_drift_deg_per_sqrt_h > 0.0;
  // Pad: least squares of z - earth rate = b + d h(t) per axis.
  Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
  Eigen::Matrix<double, 2, 3> atz = Eigen::Matrix<double, 2, 3>::Zero();
  Vec3 b = Vec3::Zero(), d = Vec3::Zero();
  bool aligned = false;
  const std::size_t m = members.size();
  std::vector<Vec3> x(m, Vec3::Zero()), P(m, Vec3::Zero());
  Vec3 prev_nominal = Vec3::Zero();
  const double R = p.filter.flight.measurement_noise_dps2;
  for (std::uint64_t k = 0; k <= n; ++k) {
    const sim::GyroTruthSample s = gm.sample(static_cast<double>(k) * period);
    const Vec3 zc = cal_inv * (s.measured_dps - p.calibration.bias_dps);
    const double h = drift ? 1.0 / std::sqrt(drift_time(p, s)) : 0.0;
    if (s.flight_time_s < 0.0) {
      const Eigen::Vector2d a(1.0, h);
      ata += a * a.transpose();
      atz += a * (zc - s.nominal_dps).transpose();
      continue;
    }
    if (s.flight_time_s > p.program.end_s) break;
    if (!aligned) {
      aligned = true;
      if (drift) {
        const Eigen::Matrix<double, 2, 3> c = ata.ldlt().solve(atz);
        b = c.row(0).transpose();
        d = c.row(1).transpose();
      } else if (ata(0, 0) > 0.0) {
        b = atz.row(0).transpose() / ata(0, 0);
      }
      for (std::size_t j = 0; j < m; ++j) x[j] = s.nominal_dps;
      prev_nominal = s.nominal_dps;
    }
    const Vec3 dn = s.nominal_dps - prev_nominal;
    prev_nominal = s.nominal_dps;
    const Vec3 y = zc - b - d * h;
    for (std::size_t j = 0; j < m; ++j) {
      const Combo& c = members[j];
      for (int a = 0; a < 3; ++a) {
        double xa = x[j][a] + dn[a], pa = P[j][a] + c.q + (dn[a] != 0.0 ? c.s2 : 0.0);
        const double K = pa / (pa + R);
        xa += K * (y[a] - xa);
        pa *= 1.0 - K;
        x[j][a] = xa;
        P[j][a] = pa;
      }
      fn(j, Vec3(x[j] - s.truth_dps));
    }
  }
}

}  // namespace

Result run(const Params& p, std::uint64_t seed, std::uint32_t runs, unsigned jobs) {
  const std::vector<Combo> all = combos();
  const std::size_t m = all.size();
  // Pass 1: sum of squared errors per member and axis, per run (summed in run order).
  std::vector<std::vector<Vec3>> sse(runs, std::vector<Vec3>(m, Vec3::Zero()));
  std::vector<std::uint64_t> count(runs, 0);
  jobs = std::max(1u, std::min(jobs, runs));
  auto parallel = [&](auto&& body) {
    std::atomic<std::uint32_t> next{0};
    auto worker = [&](unsigned w) {
      for (std::uint32_t r; (r = next.fetch_add(1)) < runs;) body(w, r);
    };
    std::vector<std::thread> th;
    for (unsigned w = 1; w < jobs; ++w) th.emplace_back(worker, w);
    worker(0);
    for (auto& t : th) t.join();
  };
  parallel([&](unsigned, std::uint32_t r) {
    fly(p, seed, r, all, [&](std::size_t j, const Vec3& e) {
      sse[r][j] += e.cwiseProduct(e);
      if (j == 0) ++count[r];
    });
  });
  Result res;
  std::uint64_t n = 0;
  for (std::uint32_t r = 0; r < runs; ++r) n += count[r];
  std::size_t best = 0;
  std::vector<Vec3> tot(m, Vec3::Zero());
  for (std::size_t j = 0; j < m; ++j) {
    for (std::uint32_t r = 0; r < runs; ++r) tot[j] += sse[r][j];
    Member mb{all[j].q, std::sqrt(all[j].s2), n > 0 ? std::sqrt(tot[j].sum() / (3.0 * static_cast<double>(n))) : 0.0};
    res.grid.push_back(mb);
    if (mb.rms_dps < res.grid[best].rms_dps) best = j;
  }
  res.best = res.grid[best];
  for (int a = 0; a < 3; ++a)
    res.rms_axis_dps[static_cast<std::size_t>(a)] = std::sqrt(tot[best][a] / static_cast<double>(n));
  // Pass 2: the chosen member's error distribution.
  std::vector<sim::AbsErrorHistogram> hist(jobs);
  const std::vector<Combo> one = {all[best]};
  parallel([&](unsigned w, std::uint32_t r) {
    fly(p, seed, r, one, [&](std::size_t, const Vec3& e) {
      for (int a = 0; a < 3; ++a) hist[w].add(std::abs(e[a]));
    });
  });
  for (unsigned w = 1; w < jobs; ++w) hist[0].merge(hist[w]);
  res.p99_abs_error_dps = hist[0].percentile(0.99);
  res.max_abs_error_dps = hist[0].max;
  return res;
}

}  // namespace bins::oracle
