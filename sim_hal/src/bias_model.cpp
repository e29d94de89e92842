#include "bins/sim/bias_model.hpp"

#include <cmath>

#include "bins/sim/sim_random.hpp"

namespace bins::sim {

double avar_white(double sigma_dps, double period_s, double tau_s) { return sigma_dps * sigma_dps * period_s / tau_s; }

double avar_gauss_markov(double sigma_dps, double tc_s, double tau_s) {
  const double a = tau_s / tc_s;
  double f = 0.0;  // (2a - 3 + 4e^-a - e^-2a) / a^2, by its series where it cancels
  if (a < 0.05) {
    // sum_{n>=3} (4 (-1)^n - (-2)^n) a^(n-2) / n!
    double fact = 2.0, pw = 1.0;
    for (int n = 3; n <= 10; ++n) {
      fact *= n;
      pw *= a;
      f += ((n % 2 == 0 ? 4.0 : -4.0) - std::pow(-2.0, n)) * pw / fact;
    }
  } else {
    f = (2.0 * a - 3.0 + 4.0 * std::exp(-a) - std::exp(-2.0 * a)) / (a * a);
  }
  return sigma_dps * sigma_dps * f;
}

double avar_random_walk(double k, double period_s, double tau_s) {
  return k * k * (tau_s / 3.0 + period_s * period_s / (6.0 * tau_s));
}

FlickerSum FlickerSum::make(double b_dps, double tau_min_s, double tau_max_s) {
  FlickerSum f;
  for (double tc = tau_min_s; tc <= tau_max_s * (1.0 + 1e-9) && f.n < kMaxTerms; tc *= 10.0) { f.tc_s[f.n++] = tc; }
  // Mean Allan variance of the unit-sigma sum over the flat band, 10 points per decade.
  f.term_sigma_dps = 1.0;
  double sum = 0.0;
  int m = 0;
  for (double tau = f.band_lo_s(); tau <= f.band_hi_s() * (1.0 + 1e-9); tau *= std::pow(10.0, 0.1)) {
    sum += f.avar(tau);
    ++m;
  }
  f.term_sigma_dps = b_dps / std::sqrt(sum / m);
  return f;
}

double FlickerSum::avar(double tau_s) const {
  double v = 0.0;
  for (std::size_t i = 0; i < n; ++i) v += avar_gauss_markov(term_sigma_dps, tc_s[i], tau_s);
  return v;
}

double FlickerSum::ripple() const {
  double b2 = 0.0;
  int m = 0;
  const double step = std::pow(10.0, 0.1);
  for (double tau = band_lo_s(); tau <= band_hi_s() * (1.0 + 1e-9); tau *= step, ++m) b2 += avar(tau);
  const double b = std::sqrt(b2 / m);
  double worst = 0.0;
  for (double tau = band_lo_s(); tau <= band_hi_s() * (1.0 + 1e-9); tau *= step) {
    worst = std::max(worst, std::abs(std::sqrt(avar(tau)) / b - 1.0));
  }
  return worst;
}

InRunBias::InRunBias(const SimErrorModelParams& e) : e_(e) {
  if (e.bias_instability_dps > 0.0) {
    flicker_ = FlickerSum::make(e.bias_instability_dps, e.bias_instability_tau_min_s, e.bias_instability_tau_max_s);
    for (std::size_t i = 0; i < flicker_.n; ++i) {
      gm_[num_gm_].sigma = flicker_.term_sigma_dps;
      gm_[num_gm_++].tc = flicker_.tc_s[i];
    }
  }
  if (e.bias_gm_sigma_dps > 0.0) {
    gm_[num_gm_].sigma = e.bias_gm_sigma_dps;
    gm_[num_gm_++].tc = e.bias_gm_tau_s;
  }
  enabled_ = num_gm_ > 0 || e.turn_on_bias_sigma_dps > 0.0 || e.bias_rw_dps_per_sqrt_s > 0.0;
}

void InRunBias::start(std::mt19937_64& rng) {
  for (int a = 0; a < 3; ++a) turn_on_[a] = e_.turn_on_bias_sigma_dps * rnd::gauss(rng);
  for (std::size_t i = 0; i < num_gm_; ++i) {
    for (int a = 0; a < 3; ++a) gm_[i].x[a] = gm_[i].sigma * rnd::gauss(rng);
  }
  rw_.setZero();
  dt_ = -1.0;
  total_ = turn_on_;
  for (std::size_t i = 0; i < num_gm_; ++i) total_ += gm_[i].x;
}

void InRunBias::discretise(double dt_s) {
  // x' = phi x + sigma sqrt(1 - phi^2) w, phi = e^(-dt/tc): exact for any dt.
  for (std::size_t i = 0; i < num_gm_; ++i) {
    gm_[i].phi = std::exp(-dt_s / gm_[i].tc);
    gm_[i].q = gm_[i].sigma * std::sqrt(-std::expm1(-2.0 * dt_s / gm_[i].tc));
  }
  rw_q_ = e_.bias_rw_dps_per_sqrt_s * std::sqrt(dt_s);
  dt_ = dt_s;
}

const Vec3& InRunBias::step(std::mt19937_64& rng, double dt_s) {
  if (!(dt_s > 0.0)) return total_;
  if (dt_s != dt_) discretise(dt_s);
  // Normals in pairs: one polar draw serves two axes or terms.
  double pending = 0.0;
  bool have = false;
  auto normal = [&]() {
    if (have) {
      have = false;
      return pending;
    }
    double a = 0.0;
    rnd::gauss_pair(rng, a, &pending);
    have = true;
    return a;
  };
  total_ = turn_on_;
  for (std::size_t i = 0; i < num_gm_; ++i) {
    Gm& g = gm_[i];
    for (int a = 0; a < 3; ++a) g.x[a] = g.phi * g.x[a] + g.q * normal();
    total_ += g.x;
  }
  if (rw_q_ > 0.0) {
    for (int a = 0; a < 3; ++a) rw_[a] += rw_q_ * normal();
  }
  total_ += rw_;
  return total_;
}

}  // namespace bins::sim
