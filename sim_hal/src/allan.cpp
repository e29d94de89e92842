#include "bins/sim/allan.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "bins/sim/bias_model.hpp"
#include "bins/sim/sim_random.hpp"

namespace bins::sim::allan {

std::vector<std::size_t> cluster_sizes(std::size_t n, int per_decade) {
  std::vector<std::size_t> m;
  for (int j = 0;; ++j) {
    const auto k = static_cast<std::size_t>(std::llround(std::pow(10.0, static_cast<double>(j) / per_decade)));
    if (k > n / 4) break;
    if (m.empty() || k > m.back()) m.push_back(k);
  }
  return m;
}

Curve overlapping(const double* y, std::size_t n, double period_s, const std::vector<std::size_t>& m) {
  Curve c;
  c.period_s = period_s;
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += y[i] / static_cast<double>(n);
  // theta_k = T sum_{i<k} (y_i - mean), compensated summation.
  std::vector<double> theta(n + 1, 0.0);
  double s = 0.0, comp = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = (y[i] - mean) * period_s - comp;
    const double t = s + v;
    comp = (t - s) - v;
    s = t;
    theta[i + 1] = s;
  }
  for (std::size_t mi : m) {
    if (2 * mi > n) break;
    const double tau = static_cast<double>(mi) * period_s;
    double sum = 0.0;
    const std::size_t terms = n - 2 * mi + 1;
    for (std::size_t k = 0; k < terms; ++k) {
      const double d = theta[k + 2 * mi] - 2.0 * theta[k + mi] + theta[k];
      sum += d * d;
    }
    c.m.push_back(mi);
    c.tau_s.push_back(tau);
    c.avar.push_back(sum / (2.0 * tau * tau * static_cast<double>(terms)));
    c.edf.push_back(std::max(1.0, static_cast<double>(n) / static_cast<double>(mi) - 1.0));
  }
  return c;
}

namespace {

// Weighted LS of avar on the columns in `mask` (bit i: 1/tau, 1, tau/3);
// false if a coefficient comes out negative. Columns are scaled to unit norm.
bool solve_subset(const Curve& c, const std::vector<double>& sd, unsigned mask, Coefficients& out, double& chi2,
                  Eigen::Matrix3d* cov) {
  std::vector<int> cols;
  for (int i = 0; i < 3; ++i)
    if ((mask >> i) & 1u) cols.push_back(i);
  const auto rows = static_cast<Eigen::Index>(c.tau_s.size());
  const auto k = static_cast<Eigen::Index>(cols.size());
  Eigen::MatrixXd a(rows, k);
  Eigen::VectorXd b(rows);
  for (Eigen::Index j = 0; j < rows; ++j) {
    const double tau = c.tau_s[static_cast<std::size_t>(j)], w = 1.0 / sd[static_cast<std::size_t>(j)];
    const double basis[3] = {1.0 / tau, 1.0, tau / 3.0};
    for (Eigen::Index q = 0; q < k; ++q) a(j, q) = w * basis[cols[static_cast<std::size_t>(q)]];
    b(j) = w * c.avar[static_cast<std::size_t>(j)];
  }
  const Eigen::VectorXd scale = a.colwise().norm().transpose();
  for (Eigen::Index q = 0; q < k; ++q) a.col(q) /= scale(q);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < k) return false;
  const Eigen::VectorXd x = qr.solve(b).cwiseQuotient(scale);
  double* dst[3] = {&out.n2, &out.b2, &out.k2};
  out = Coefficients{};
  for (Eigen::Index q = 0; q < k; ++q) {
    if (x(q) < 0.0) return false;
    *dst[cols[static_cast<std::size_t>(q)]] = x(q);
  }
  chi2 = 0.0;
  for (Eigen::Index j = 0; j < rows; ++j) {
    const double r = (c.avar[static_cast<std::size_t>(j)] - out.avar(c.tau_s[static_cast<std::size_t>(j)])) /
                     sd[static_cast<std::size_t>(j)];
    chi2 += r * r;
  }
  if (cov != nullptr) {
    const Eigen::MatrixXd ata_inv = (a.transpose() * a).inverse();
    cov->setZero();
    for (Eigen::Index p = 0; p < k; ++p) {
      for (Eigen::Index q = 0; q < k; ++q) {
        (*cov)(cols[static_cast<std::size_t>(p)], cols[static_cast<std::size_t>(q)]) =
            ata_inv(p, q) / (scale(p) * scale(q));
      }
    }
  }
  return true;
}

}  // namespace

Coefficients fit(const Curve& c, double* wls_cov3) {
  Coefficients best;
  const double top = c.avar.empty() ? 0.0 : *std::max_element(c.avar.begin(), c.avar.end());
  if (c.tau_s.size() < 3 || !(top > 0.0)) return best;
  const double floor = top * 1e-15;  // a point at exactly 0 must not get an infinite weight
  std::vector<double> sd(c.tau_s.size());
  for (std::size_t j = 0; j < sd.size(); ++j) sd[j] = std::max(c.avar[j], floor) * std::sqrt(2.0 / c.edf[j]);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int pass = 0; pass < 4; ++pass) {
    double best_chi2 = INFINITY;
    Coefficients found;
    for (unsigned mask = 7; mask >= 1; --mask) {  // every non-empty subset; the best feasible one
      Coefficients x;
      double chi2 = 0.0;
      Eigen::Matrix3d cv;
      if (solve_subset(c, sd, mask, x, chi2, &cv) && chi2 < best_chi2) {
        best_chi2 = chi2;
        found = x;
        cov = cv;
      }
    }
    best = found;
    // Reweight on the model (the measured points' own scatter would bias the fit low).
    for (std::size_t j = 0; j < sd.size(); ++j) {
      const double a = std::max(best.avar(c.tau_s[j]), floor);
      sd[j] = a * std::sqrt(2.0 / c.edf[j]);
    }
  }
  if (wls_cov3 != nullptr) {
    for (int i = 0; i < 3; ++i) wls_cov3[i] = cov(i, i);
  }
  return best;
}

namespace {

struct Nbk {
  double n, b, k;
};

Nbk figures(const Coefficients& c) { return {std::sqrt(c.n2), std::sqrt(c.b2), std::sqrt(c.k2)}; }

// Three independent logs (the three axes of one simulated sensor) of n
// samples at period T: white noise N / sqrt(T), the flicker sum with floor B
// and the random walk K -- the sim's own error model.
std::array<std::vector<double>, 3> simulate(const Nbk& f, std::size_t n, double period_s, const Options& opt,
                                            std::uint32_t stream) {
  SimErrorModelParams e;
  e.bias_instability_dps = f.b;
  e.bias_instability_tau_min_s = opt.tau_min_s;
  e.bias_instability_tau_max_s = opt.tau_max_s;
  e.bias_rw_dps_per_sqrt_s = f.k;
  InRunBias bias(e);
  std::mt19937_64 rng;
  rnd::seed_stream(rng, opt.seed, stream, 0x414c4c4eu);  // "ALLN"
  bias.start(rng);
  const double sigma = f.n / std::sqrt(period_s);
  std::array<std::vector<double>, 3> y;
  for (auto& v : y) v.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 b = bias.enabled() ? Vec3(bias.step(rng, i == 0 ? 0.0 : period_s)) : Vec3(Vec3::Zero());
    double w0 = 0.0, w1 = 0.0;
    rnd::gauss_pair(rng, w0, &w1);
    y[0][i] = sigma * w0 + b.x();
    y[1][i] = sigma * w1 + b.y();
    y[2][i] = sigma * rnd::gauss(rng) + b.z();
  }
  return y;
}

Figure spread(double raw, const std::vector<double>& reps) {
  Figure f;
  f.value = f.raw = raw;
  if (reps.size() < 2) return f;
  double mean = 0.0, var = 0.0;
  for (double r : reps) mean += r / static_cast<double>(reps.size());
  for (double r : reps) var += (r - mean) * (r - mean) / static_cast<double>(reps.size() - 1);
  f.sigma = std::sqrt(var);
  f.bias = mean - raw;
  f.value = std::max(raw - f.bias, 0.0);
  return f;
}

}  // namespace

AxisResult analyse(const double* y, std::size_t n, double period_s, const Options& opt, std::uint32_t axis) {
  AxisResult r;
  const std::vector<std::size_t> m = cluster_sizes(n, opt.per_decade);
  r.curve = overlapping(y, n, period_s, m);
  r.coeff = fit(r.curve);
  const Nbk f = figures(r.coeff);
  std::vector<double> rn, rb, rk;
  for (int i = 0; static_cast<int>(rn.size()) < opt.bootstrap; ++i) {
    const auto logs = simulate(f, n, period_s, opt, axis * 100000u + static_cast<std::uint32_t>(i));
    for (const std::vector<double>& s : logs) {
      if (static_cast<int>(rn.size()) >= opt.bootstrap) break;
      const Nbk g = figures(fit(overlapping(s.data(), n, period_s, m)));
      rn.push_back(g.n);
      rb.push_back(g.b);
      rk.push_back(g.k);
    }
  }
  r.n = spread(f.n, rn);
  r.b = spread(f.b, rb);
  r.k = spread(f.k, rk);
  const double lo = r.curve.tau_s.empty() ? period_s : r.curve.tau_s.front();
  const double hi = r.curve.tau_s.empty() ? period_s : r.curve.tau_s.back();
  r.tau_floor_s = r.k.value > 0.0 ? std::clamp(std::sqrt(3.0) * r.n.value / r.k.value, lo, hi) : hi;
  const Coefficients c{r.n.value * r.n.value, r.b.value * r.b.value, r.k.value * r.k.value};
  r.min_adev = std::sqrt(c.avar(r.tau_floor_s));
  return r;
}

std::vector<double> sample_times(const std::vector<hal::GyroSample>& s, bool from_sequence) {
  std::vector<double> t;
  for (const hal::GyroSample& g : s) t.push_back(static_cast<double>(g.t_ns - s.front().t_ns) * 1e-9);
  if (!from_sequence || t.size() < 2) return t;
  std::vector<double> dt;
  for (std::size_t i = 1; i < t.size(); ++i) dt.push_back(t[i] - t[i - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double period = dt[dt.size() / 2];
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::uint32_t k = s[i].seq - s.front().seq;  // modulo 2^32: the counter wraps
    t[i] = static_cast<double>(static_cast<std::int32_t>(k)) * period;
  }
  return t;
}

std::string check_sampling(const std::vector<double>& t_s, const std::vector<double>* axes3, std::size_t min_samples,
                           Sampling& out) {
  const std::size_t n = t_s.size();
  if (n < min_samples) {
    return "too short: " + std::to_string(n) + " samples, at least " + std::to_string(min_samples) +
           " needed (a static log of an hour or more is recommended)";
  }
  std::vector<double> dt(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    dt[i - 1] = t_s[i] - t_s[i - 1];
    if (!(dt[i - 1] > 0.0)) return "sample " + std::to_string(i) + ": time does not increase";
  }
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(axes3[a][i])) return "sample " + std::to_string(i) + ": non-finite rate on axis " + "xyz"[a];
    }
    if (std::all_of(axes3[a].begin(), axes3[a].end(), [&](double v) { return v == axes3[a][0]; })) {
      return std::string("axis ") + "xyz"[a] + " is constant: no noise to analyse (a dead or saturated sensor?)";
    }
  }
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  out.period_s = sorted[sorted.size() / 2];
  out.gaps = 0;
  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (dt[i] < 0.5 * out.period_s) {
      return "sample " + std::to_string(i + 1) + " follows the previous one after " + std::to_string(dt[i]) +
             " s, under half the period " + std::to_string(out.period_s) + " s: not uniformly sampled";
    }
    if (dt[i] > 1.5 * out.period_s) ++out.gaps;
  }
  if (out.gaps * 100 > n) {
    return std::to_string(out.gaps) + " gaps (> 1 % of the samples): the Allan deviation needs uniform sampling";
  }
  // Output grid: every sample a multiple of the smallest step seen between consecutive samples.
  out.lsb = 0.0;
  double lsb = INFINITY;
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 1; i < n; ++i) {
      const double d = std::abs(axes3[a][i] - axes3[a][i - 1]);
      if (d > 1e-12 && d < lsb) lsb = d;
    }
  }
  if (!std::isfinite(lsb)) return "";
  // The smallest step seen may be a multiple of the grid (a sensor LSB
  // re-quantised by a transport): try its integer fractions.
  for (int k = 1; k <= 16; ++k) {
    const double g = lsb / k;
    bool on = true;
    for (int a = 0; a < 3 && on; ++a) {
      for (std::size_t i = 0; i < n && on; ++i) {
        const double q = axes3[a][i] / g;
        on = std::abs(q - std::round(q)) <= 1e-6;
      }
    }
    if (on) {
      out.lsb = g;
      return "";
    }
  }
  return "";
}

}  // namespace bins::sim::allan
