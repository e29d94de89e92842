#include "bins/estimation/flight_filter.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace bins {

namespace {
using Mat6 = Eigen::Matrix<double, 6, 6>;
constexpr std::uint32_t kPdCheckEvery = 250;  // 10 s at 25 Hz

double clampd(double v, double lim) { return std::min(lim, std::max(-lim, v)); }

// Joseph form with consider terms, valid for any gain k:
//   P+ = A P A^T - (A w) k^T - k (A w)^T + (c + R) k k^T,  A = I - k h^T, w = Pxc wv
//   Pxc+ = A Pxc - k (h^T Pxc + (Pcc wv)^T)
// A P A^T is formed as M (I - h k^T), M = P - k (P h)^T, exploiting the rank-1 A.
// States >= NK have zero gain (consider states in flight): their rows of
// P, Pxc and x are unchanged, so only rows/columns < NK are formed. NK is a
// template parameter so each case compiles to straight-line code (the same
// arithmetic, element by element, as a loop bounded at run time).
template <int NK, class AxisT>
void joseph_update(AxisT& a, const Vec3& k, const Vec3& h, const Vec3& w, const Vec3& wv, double ckr, double nu) {
  double ph[3], mh[3], aw[3], row[3], m[3][3];
  const double hw = h[0] * w[0] + h[1] * w[1] + h[2] * w[2];
  for (int j = 0; j < 3; ++j) {
    ph[j] = a.p(j, 0) * h[0] + a.p(j, 1) * h[1] + a.p(j, 2) * h[2];
    aw[j] = w[j] - k[j] * hw;
    row[j] = a.pxc(0, j) * h[0] + a.pxc(1, j) * h[1] + a.pxc(2, j) * h[2] + a.pcc[j] * wv[j];
  }
  for (int j = 0; j < NK; ++j) {
    for (int q = 0; q < 3; ++q) m[j][q] = a.p(j, q) - k[j] * ph[q];
    mh[j] = m[j][0] * h[0] + m[j][1] * h[1] + m[j][2] * h[2];
  }
  for (int j = NK; j < 3; ++j) {
    for (int q = 0; q < 3; ++q) m[j][q] = a.p(j, q);
    mh[j] = ph[j];
  }
  for (int j = 0; j < 3; ++j) {
    for (int q = j; q < 3; ++q) {
      if (j >= NK && q >= NK) continue;
      const double v = m[j][q] - mh[j] * k[q] - aw[j] * k[q] - k[j] * aw[q] + ckr * k[j] * k[q];
      a.p(j, q) = v;
      a.p(q, j) = v;  // symmetric by construction
    }
  }
  for (int j = 0; j < NK; ++j) {
    for (int q = 0; q < 3; ++q) a.pxc(j, q) -= k[j] * row[q];
    a.x[j] += k[j] * nu;
  }
}
}  // namespace

FlightFilter::FlightFilter(FilterKind kind)
    : kind_(kind == FilterKind::kFlightAgnostic ? FilterKind::kFlightAgnostic : FilterKind::kFlight) {
  reset();
}

FilterConfigStatus FlightFilter::configure(const FlightFilterParams& p, const FlightProgram& program,
                                           const GyroCalibration& cal) {
  using est_detail::finite_in;
  if (!finite_in(p.measurement_noise_dps2, 1e-12, 100.0) || !finite_in(p.bias_sigma_dps, 1e-9, 10.0) ||
      !finite_in(p.drift_sigma_deg_per_sqrt_s, 0.0, 10.0) || !finite_in(p.drift_time_floor_s, 1e-6, 1e3) ||
      !finite_in(p.bias_process_noise_dps2, 0.0, 1.0) || !finite_in(p.rate_process_noise_dps2, 0.0, 1.0) ||
      !finite_in(p.stage_step_sigma_dps, 0.0, 100.0) || !finite_in(p.stage_step_fraction, 0.0, 10.0) || !finite_in(p.liftoff_rate_sigma_dps, 0.0, 100.0) ||
      !finite_in(p.scale_factor_sigma, 0.0, 0.5) || !finite_in(p.misalignment_sigma_rad, 0.0, 0.5)) {
    return FilterConfigStatus::kBadNoise;
  }
  if (!finite_in(p.gate_chi2, 1.0, 1e6) || !finite_in(p.step_threshold, 1.0, 1e6) ||
      !finite_in(p.glr_clip_sigma, 1.0, 100.0) || !finite_in(p.max_abs_rate_dps, 1.0, 1e5) ||
      !finite_in(p.max_variance_dps2, 1e-6, 1e6) || !finite_in(p.align_bias_sigma_dps, 0.0, 10.0)) {
    return FilterConfigStatus::kBadThreshold;
  }
  if (!est_detail::finite_vec(p.earth_rate_dps, 1.0)) return FilterConfigStatus::kBadRate;
  if (!est_detail::program_ok(program)) return FilterConfigStatus::kBadProgram;
  Mat3 inv;
  if (!est_detail::calibration_inverse(cal.matrix, cal.bias_dps, inv)) return FilterConfigStatus::kBadCalibration;
  params_ = p;
  program_ = program;
  cal_inv_ = inv;
  cal_bias_ = cal.bias_dps;
  reset();
  return FilterConfigStatus::kOk;
}

void FlightFilter::reset() {
  const double sf2 = params_.scale_factor_sigma * params_.scale_factor_sigma;
  const double ma2 = params_.misalignment_sigma_rad * params_.misalignment_sigma_rad;
  for (int i = 0; i < 3; ++i) {
    Axis& a = ax_[static_cast<std::size_t>(i)];
    a.x = Vec3(params_.earth_rate_dps[i], 0.0, 0.0);
    a.p.setZero();
    a.p(kStateBias, kStateBias) = params_.bias_sigma_dps * params_.bias_sigma_dps;
    a.p(kStateDrift, kStateDrift) = params_.drift_sigma_deg_per_sqrt_s * params_.drift_sigma_deg_per_sqrt_s;
    a.pxc.setZero();
    a.pcc = Vec3::Constant(ma2);
    a.pcc[i] = sf2;
    glr_clear(a);
  }
  stages_.reset();
  applied_nominal_ = params_.earth_rate_dps;
  in_flight_ = false;
  aligned_ = false;
  reopened_ = false;
  last_d2_ = 0.0;
  gated_run_ = 0;
  pd_check_countdown_ = kPdCheckEvery;
  detection_ = StepDetection{};
}

void FlightFilter::on_liftoff(double /*t_s*/) {
  // Events are taken from each sample's in_flight/flight_time_s, so a lift-off
  // seen here and in the next sample is applied once.
}

Vec3 FlightFilter::rate_dps() const {
  return Vec3(ax_[0].x[kStateRate], ax_[1].x[kStateRate], ax_[2].x[kStateRate]);
}

Mat3 FlightFilter::rate_covariance_dps2() const {
  Mat3 c = Mat3::Zero();
  for (int i = 0; i < 3; ++i) c(i, i) = ax_[static_cast<std::size_t>(i)].p(kStateRate, kStateRate);
  return c;
}

void FlightFilter::apply_event(int stage) {
  in_flight_ = true;
  aligned_ = true;  // the filter navigates in flight whatever the pad gave; sigma says how well
  const auto si = static_cast<std::size_t>(stage);
  if (kind_ == FilterKind::kFlight) {
    const Vec3 d = program_.stages[si].rate_dps - applied_nominal_;
    applied_nominal_ = program_.stages[si].rate_dps;
    double vmax = 0.0;
    for (int i = 0; i < 3; ++i) {
      Axis& a = ax_[static_cast<std::size_t>(i)];
      const double sg = params_.stage_step_sigma_dps + params_.stage_step_fraction * std::abs(d[i]);
      a.x[kStateRate] += d[i];
      a.p(kStateRate, kStateRate) += sg * sg;
      vmax = std::max(vmax, sg);
    }
    if (vmax > 0.0) {
      reopened_ = true;
      ++counters_.reopenings;
    }
  } else if (stage == 0) {
    const double v = params_.liftoff_rate_sigma_dps * params_.liftoff_rate_sigma_dps;
    for (Axis& a : ax_) {
      a.p(kStateRate, kStateRate) += v;
      glr_clear(a);
    }
    reopened_ = true;
    ++counters_.reopenings;
  }
}

void FlightFilter::glr_clear(Axis& a) {
  a.sum.fill(0.0);
  a.head = 0;
  a.count = 0;
}

void FlightFilter::glr_push(Axis& a, double nn, double nu, double inc) {
  for (int w = 0; w < kGlrWindows; ++w) {
    const int len = kGlrWindowLen[static_cast<std::size_t>(w)];
    a.sum[static_cast<std::size_t>(w)] += nn;
    if (a.count >= len) {
      const int old = (a.head - len + kGlrBuffer) % kGlrBuffer;
      a.sum[static_cast<std::size_t>(w)] -= a.nn[static_cast<std::size_t>(old)];
    }
  }
  const auto h = static_cast<std::size_t>(a.head);
  a.nn[h] = nn;
  a.nu[h] = nu;
  a.inc[h] = inc;
  a.head = (a.head + 1) % kGlrBuffer;
  if (a.count < kGlrBuffer) ++a.count;
}

bool FlightFilter::detect_step(Axis& a, int axis, double t_s, double hd) {
  double best = 0.0;
  for (int w = 0; w < kGlrWindows; ++w) {
    const int len = kGlrWindowLen[static_cast<std::size_t>(w)];
    if (a.count < len) break;
    const double s = a.sum[static_cast<std::size_t>(w)];
    best = std::max(best, s * s / len);
  }
  if (!(best > params_.step_threshold)) return false;

  // ML change point over the whole buffer (newest back to oldest).
  double s = 0.0, best_stat = -1.0;
  int n_best = 1;
  for (int n = 1; n <= a.count; ++n) {
    s += a.nn[static_cast<std::size_t>((a.head - n + kGlrBuffer) % kGlrBuffer)];
    const double st = s * s / n;
    if (st > best_stat) {
      best_stat = st;
      n_best = n;
    }
  }
  // Step seen against the state frozen at the change point: the innovations
  // plus the rate the filter itself absorbed since then.
  double total = 0.0, cum_inc = 0.0, max_nn = 0.0;
  for (int j = n_best; j >= 1; --j) {
    const auto idx = static_cast<std::size_t>((a.head - j + kGlrBuffer) % kGlrBuffer);
    total += a.nu[idx] + cum_inc;
    cum_inc += a.inc[idx];
    max_nn = std::max(max_nn, std::abs(a.nn[idx]));
  }
  const double n = n_best;
  const double step = total / n;
  const bool clipped = max_nn >= params_.glr_clip_sigma;

  a.x[kStateRate] += step - cum_inc;
  // New rate error = -(bias error + drift error * h) + consider . rate + mean noise.
  const Vec3 g(0.0, 1.0, hd);
  const Vec3 wv = rate_dps();
  const Vec3 pg = a.p * g;
  const Vec3 pxw = a.pxc * wv;
  double var = g.dot(pg) - 2.0 * g.dot(pxw) + (a.pcc.array() * wv.array().square()).sum() +
               params_.measurement_noise_dps2 / n;
  if (clipped) var = std::max(var, step * step);
  a.p(kStateRate, kStateRate) = var;
  for (int j = kStateBias; j <= kStateDrift; ++j) {
    const double c = -pg[j] + pxw[j];
    a.p(kStateRate, j) = c;
    a.p(j, kStateRate) = c;
  }
  const Eigen::Matrix<double, 1, 3> gpxc = g.transpose() * a.pxc;
  for (int j = 0; j < 3; ++j) a.pxc(kStateRate, j) = -gpxc[j] + a.pcc[j] * wv[j];

  glr_clear(a);
  ++detection_.count;
  detection_.detected_t_s = t_s;
  detection_.change_t_s = t_s - (n - 1.0) * 0.04;
  detection_.axis = axis;
  detection_.step_dps = step;
  ++counters_.steps_detected;
  ++counters_.reopenings;
  reopened_ = true;
  return true;
}

void FlightFilter::bound(Axis& a) {
  // Every write to P keeps it exactly symmetric (update, re-open); only the
  // diagonal needs bounding here.
  bool repaired = false;
  for (int j = 0; j < kFlightStates; ++j) {
    double& d = a.p(j, j);
    if (d < 0.0) {
      d = 0.0;
      repaired = true;
    } else if (d > params_.max_variance_dps2) {
      d = params_.max_variance_dps2;
      repaired = true;
    }
  }
  if (repaired) ++counters_.covariance_repairs;
}

void FlightFilter::check_pd(Axis& a) {
  Mat6 j = Mat6::Zero();
  j.topLeftCorner<3, 3>() = a.p;
  j.topRightCorner<3, 3>() = a.pxc;
  j.bottomLeftCorner<3, 3>() = a.pxc.transpose();
  j.bottomRightCorner<3, 3>().diagonal() = a.pcc;
  // Jitter keeps a semi-definite but valid matrix (zero rate variance on the
  // pad) from failing the test.
  j.diagonal().array() += 1e-15;
  const Eigen::LDLT<Mat6> ldlt(j);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive()) return;
  // Drop the correlations: diagonal P is always valid and conservative.
  const Vec3 d = a.p.diagonal();
  a.p = d.asDiagonal();
  a.pxc.setZero();
  ++counters_.covariance_repairs;
}

double FlightFilter::drift_regressor(const FilterInput& in) const {
  double t = in.t_s;
  if (in.in_flight && params_.drift_time_origin != DriftTimeOrigin::kPowerOn) {
    t = in.flight_time_s;
    const int st = stages_.stage();
    if (params_.drift_time_origin == DriftTimeOrigin::kStageStart && kind_ == FilterKind::kFlight && st >= 0) {
      t -= program_.stages[static_cast<std::size_t>(st)].start_s;
    }
  }
  return 1.0 / std::sqrt(std::max(t, params_.drift_time_floor_s));
}

StepResult FlightFilter::step(const FilterInput& in) {
  ++counters_.steps;
  reopened_ = false;
  if (!std::isfinite(in.t_s) || (in.in_flight && !std::isfinite(in.flight_time_s))) {
    ++counters_.rejected_invalid;
    return StepResult::kRejectedInvalid;
  }
  if (stages_.advance(program_, in.in_flight, in.flight_time_s)) apply_event(stages_.stage());

  for (Axis& a : ax_) {
    if (in_flight_) a.p(kStateRate, kStateRate) += params_.rate_process_noise_dps2;
    a.p(kStateBias, kStateBias) += params_.bias_process_noise_dps2;
  }
  if (--pd_check_countdown_ == 0) {
    pd_check_countdown_ = kPdCheckEvery;
    for (Axis& a : ax_) check_pd(a);
  }
  if (!in.has_measurement || !est_detail::finite_vec(in.z_dps, params_.max_abs_rate_dps)) {
    for (Axis& a : ax_) bound(a);
    if (!in.has_measurement) return StepResult::kPredictOnly;
    ++counters_.rejected_invalid;
    return StepResult::kRejectedInvalid;
  }

  const Vec3 z = cal_inv_ * (in.z_dps - cal_bias_);
  const double hd = drift_regressor(in);
  const Vec3 h(1.0, 1.0, hd);
  const Vec3 wv = rate_dps();  // consider sensitivity: prior rate estimate
  const double r = params_.measurement_noise_dps2;
  std::array<double, 3> nu{}, s{}, cc{};
  std::array<Vec3, 3> u{}, pxw{};
  double d2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    Axis& a = ax_[ii];
    // Scalar loops: 3-vectors do not vectorise well and this is the hot path.
    double hph = 0.0, hpw = 0.0, hx = 0.0, c = 0.0;
    for (int j = 0; j < 3; ++j) {
      double phj = 0.0, pwj = 0.0;
      for (int m = 0; m < 3; ++m) {
        phj += a.p(j, m) * h[m];
        pwj += a.pxc(j, m) * wv[m];
      }
      pxw[ii][j] = pwj;
      u[ii][j] = phj + pwj;
      hph += h[j] * phj;
      hpw += h[j] * pwj;
      hx += h[j] * a.x[j];
      c += a.pcc[j] * wv[j] * wv[j];
    }
    cc[ii] = c;
    s[ii] = hph + 2.0 * hpw + c + r;
    if (!(s[ii] > 0.0)) s[ii] = r;  // cannot happen for a PSD P; r > 0 keeps the update defined
    nu[ii] = z[i] - hx;
    d2 += nu[ii] * nu[ii] / s[ii];
  }
  last_d2_ = d2;
  const bool gated = d2 > params_.gate_chi2;
  const bool glr = kind_ == FilterKind::kFlightAgnostic && in_flight_;
  std::array<bool, 3> skip{};
  if (glr) {
    // Gated samples carry no information into the GLR (an outlier burst must
    // not look like a step); a step too large to pass the gate shows up as a
    // run of gated samples instead (below).
    for (int i = 0; i < 3; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const double sd = std::sqrt(s[ii]);
      if (gated) {
        glr_push(ax_[ii], 0.0, 0.0, 0.0);
      } else {
        glr_push(ax_[ii], clampd(nu[ii] / sd, params_.glr_clip_sigma), clampd(nu[ii], params_.glr_clip_sigma * sd), 0.0);
        skip[ii] = detect_step(ax_[ii], i, in.t_s, hd);
      }
    }
  }
  if (gated) {
    ++counters_.rejected_gate;
    ++gated_run_;
    if (glr && gated_run_ >= kGatedRunForStep) {
      // Persistent rejection in flight: a step beyond the gate. Re-open the
      // rate of every axis whose own innovation is gate-sized.
      for (int i = 0; i < 3; ++i) {
        const auto ii = static_cast<std::size_t>(i);
        if (nu[ii] * nu[ii] / s[ii] > params_.gate_chi2 / 3.0) {
          ax_[ii].p(kStateRate, kStateRate) += nu[ii] * nu[ii];
          glr_clear(ax_[ii]);
          ++detection_.count;
          detection_.detected_t_s = in.t_s;
          detection_.change_t_s = in.t_s - (gated_run_ - 1) * 0.04;
          detection_.axis = i;
          detection_.step_dps = nu[ii];
          ++counters_.steps_detected;
          ++counters_.reopenings;
          reopened_ = true;
        }
      }
      gated_run_ = 0;
    }
    for (Axis& a : ax_) bound(a);
    return StepResult::kRejectedGate;
  }
  gated_run_ = 0;
  // In flight bias and drift are consider states (zero gain) unless configured otherwise.
  const bool rate_only = in_flight_ && !params_.update_bias_in_flight;
  for (int i = 0; i < 3; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    Axis& a = ax_[ii];
    if (skip[ii]) continue;
    Vec3 k = u[ii] / s[ii];
    if (rate_only) k[kStateBias] = k[kStateDrift] = 0.0;
    const Vec3& w = pxw[ii];
    const double ckr = cc[ii] + r;
    // States past the gained ones keep their rows: see joseph_update.
    if (rate_only) joseph_update<1>(a, k, h, w, wv, ckr, nu[ii]);
    else joseph_update<kFlightStates>(a, k, h, w, wv, ckr, nu[ii]);
    if (glr) a.inc[static_cast<std::size_t>((a.head - 1 + kGlrBuffer) % kGlrBuffer)] = k[kStateRate] * nu[ii];
    bound(a);
  }
  if (!aligned_) {
    bool ok = true;
    for (const Axis& a : ax_) ok = ok && a.p(kStateBias, kStateBias) <= params_.align_bias_sigma_dps * params_.align_bias_sigma_dps;
    aligned_ = ok;
  }
  ++counters_.accepted;
  return StepResult::kAccepted;
}

}  // namespace bins
