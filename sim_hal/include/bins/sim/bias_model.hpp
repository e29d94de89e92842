#pragma once
// In-run gyro bias beyond the paper (sim_hal/README.md "Gyro error model"):
// a turn-on constant, a first-order Gauss-Markov (GM) term, a flicker-like sum
// of GM terms whose Allan-deviation floor is B, and a random walk K, per axis
// and independent. Also the theoretical Allan variance of each term, which
// calibrates the flicker sum and is what bins-allan fits.
// Units: deg/s, s. Fixed size; no heap.
#include <array>
#include <cstddef>
#include <random>

#include "bins/core/types.hpp"
#include "bins/estimation/filter_params.hpp"

namespace bins::sim {

// Allan variance, (deg/s)^2, at cluster time tau_s of:
// white noise of 1-sigma `sigma` per sample of period `period_s` (N^2 / tau, N = sigma sqrt(T));
double avar_white(double sigma_dps, double period_s, double tau_s);
// a stationary first-order GM of 1-sigma `sigma`, correlation time `tc_s`
// (continuous time: sigma^2 (2a - 3 + 4e^-a - e^-2a) / a^2, a = tau / tc);
double avar_gauss_markov(double sigma_dps, double tc_s, double tau_s);
// a random walk of K deg/s/sqrt(s) sampled at period_s (exact for the
// sampled walk: K^2 tau / 3 + K^2 T^2 / (6 tau)).
double avar_random_walk(double k, double period_s, double tau_s);

// GM Allan-deviation peak: sigma_A <= kGmPeakFactor * sigma, reached at
// tau = kGmPeakTau * tc. A single GM with sigma = B / kGmPeakFactor and
// tc = tau_B / kGmPeakTau has the floor B at tau_B.
inline constexpr double kGmPeakFactor = 0.6174;
inline constexpr double kGmPeakTau = 1.8923;

// Sum of equal-variance GM terms with tc = tau_min x 10^k (k = 0, 1, ...,
// tc <= tau_max): a 1/f-like spectrum between 1/(2 pi tau_max) and
// 1/(2 pi tau_min), so its Allan deviation is flat between about 3 tau_min and
// tau_max / 3. term_sigma is chosen so that flat part's RMS level is B.
struct FlickerSum {
  static constexpr std::size_t kMaxTerms = 8;
  std::array<double, kMaxTerms> tc_s{};
  std::size_t n = 0;
  double term_sigma_dps = 0.0;

  // Requires b >= 0, 0 < tau_min, tau_max >= 100 tau_min, <= 8 decades.
  static FlickerSum make(double b_dps, double tau_min_s, double tau_max_s);
  double avar(double tau_s) const;
  // Largest |sigma_A(tau) / B - 1| over the flat band (tolerance of the B mapping).
  double ripple() const;
  double band_lo_s() const { return 3.0 * tc_s[0]; }
  double band_hi_s() const { return tc_s[n - 1] / 3.0; }
};

// The in-run terms of SimErrorModelParams for three axes. start() draws the
// turn-on bias and the GM states from their stationary distributions; step()
// advances every process by dt (exact discretisation) and returns the total.
class InRunBias {
 public:
  explicit InRunBias(const SimErrorModelParams& e);
  bool enabled() const { return enabled_; }
  void start(std::mt19937_64& rng);
  // dt_s <= 0: no propagation (the first sample after start()).
  const Vec3& step(std::mt19937_64& rng, double dt_s);
  const Vec3& total_dps() const { return total_; }
  const Vec3& turn_on_dps() const { return turn_on_; }
  const FlickerSum& flicker() const { return flicker_; }

 private:
  struct Gm {
    double sigma = 0.0, tc = 1.0, phi = 0.0, q = 0.0;  // phi, q cached for dt_
    Vec3 x = Vec3::Zero();
  };
  void discretise(double dt_s);
  SimErrorModelParams e_;
  bool enabled_ = false;
  FlickerSum flicker_{};
  std::array<Gm, FlickerSum::kMaxTerms + 1> gm_{};  // flicker terms, then the single GM
  std::size_t num_gm_ = 0;
  double dt_ = -1.0;  // dt the cached coefficients are for
  double rw_q_ = 0.0;
  Vec3 rw_ = Vec3::Zero();
  Vec3 turn_on_ = Vec3::Zero();
  Vec3 total_ = Vec3::Zero();
};

}  // namespace bins::sim
