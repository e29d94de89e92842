#pragma once
// Allan-deviation analysis of a static gyro log (bins-allan): the overlapping
// Allan variance per axis, a fit of the three data-sheet figures
//
//   sigma^2(tau) = N^2 / tau + B^2 + K^2 tau / 3
//
// (N angle random walk, deg/sqrt(s); B bias-instability floor, deg/s; K rate
// random walk, deg/s/sqrt(s)) and their uncertainty, and the model parameters
// they map to (sim_hal/README.md "Allan figures and model parameters").
//
// The fit is weighted least squares on the Allan variances, weights from each
// point's equivalent degrees of freedom (IEEE Std 952 / 1139: nu = n/m - 1,
// var(sigma^2) = 2 sigma^4 / nu) evaluated on the model, non-negative
// coefficients. Points at neighbouring tau are strongly correlated, so the
// WLS covariance understates the uncertainty; the stated uncertainty comes
// from a parametric bootstrap instead: R logs of the same length and period
// simulated with the fitted N, B, K through the sim's own error model
// (white noise + flicker sum + random walk, bias_model.hpp) and fitted the
// same way; sigma is their spread, the bias their mean offset.
// Tool-side code: allocates; not for the flight path.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bins/hal/gyro_input.hpp"

namespace bins::sim::allan {

struct Curve {
  double period_s = 0.0;
  std::vector<std::size_t> m;  // cluster sizes (tau = m T)
  std::vector<double> tau_s;
  std::vector<double> avar;  // overlapping Allan variance, (deg/s)^2
  std::vector<double> edf;   // n/m - 1
};

// Cluster sizes 1 .. n/4, `per_decade` per decade (distinct integers).
std::vector<std::size_t> cluster_sizes(std::size_t n, int per_decade = 5);
// Overlapping Allan variance of y[0..n) at period T for the given cluster sizes.
Curve overlapping(const double* y, std::size_t n, double period_s, const std::vector<std::size_t>& m);

struct Coefficients {
  double n2 = 0, b2 = 0, k2 = 0;  // N^2, B^2, K^2 (>= 0)
  double avar(double tau_s) const { return n2 / tau_s + b2 + k2 * tau_s / 3.0; }
};
// WLS fit on the curve (3 reweighting passes), coefficients >= 0 (best
// non-negative subset). wls_cov: their covariance under independent points.
Coefficients fit(const Curve& c, double* wls_cov3 = nullptr);

struct Figure {
  double value = 0.0;  // estimate, the fit's bias removed (raw - bias, >= 0)
  double sigma = 0.0;  // bootstrap standard deviation (0 without a bootstrap)
  double raw = 0.0;    // the fit's own value
  double bias = 0.0;   // bootstrap mean - raw
  bool consistent_with(double truth, double z) const { return std::abs(truth - value) <= z * sigma; }
};

struct AxisResult {
  Curve curve;
  Coefficients coeff;      // the fit (raw)
  Figure n, b, k;          // deg/sqrt(s), deg/s, deg/s/sqrt(s)
  double tau_floor_s = 0;  // tau of the model's minimum, sqrt(3) N / K, within the log's tau range
  double min_adev = 0;     // the model's minimum Allan deviation (estimates)
};

struct Options {
  int per_decade = 5;
  int bootstrap = 50;  // replicas (0: none, sigma = 0)
  std::uint64_t seed = 1;
  double tau_min_s = 1.0;  // flicker band of the bootstrap's simulated bias
  double tau_max_s = 1e4;
};

AxisResult analyse(const double* y, std::size_t n, double period_s, const Options& opt, std::uint32_t axis);

// Sample times, s from the first sample: the recorded times, or (from_sequence:
// a bus log, whose receive times jitter) (seq_k - seq_0) x the median interval,
// so lost frames show as gaps and repeated sequence numbers as non-increasing.
std::vector<double> sample_times(const std::vector<hal::GyroSample>& s, bool from_sequence);

// The in-log evidence about the sampling: median period, gaps (> 1.5 periods),
// and an output grid (LSB) if every sample sits on one (the smallest step
// between consecutive samples or an integer fraction of it, down to 1/16).
struct Sampling {
  double period_s = 0.0;
  std::size_t gaps = 0;
  double lsb = 0.0;  // 0: none found
};
// Fails (returns a message) on fewer than min_samples or non-increasing times.
std::string check_sampling(const std::vector<double>& t_s, const std::vector<double>* axes3, std::size_t min_samples,
                           Sampling& out);

}  // namespace bins::sim::allan
