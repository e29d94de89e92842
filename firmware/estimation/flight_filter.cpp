#include "bins/estimation/flight_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

// The lane helpers below take and return 32-byte vectors by value; they have
// internal linkage (no ABI boundary), so GCC's note that this ABI differs
// with AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace bins {

namespace {
constexpr int M = kFlightModels;
constexpr double kMinProbability = 1e-12;  // keeps every model reachable (mixing divides by it)
constexpr int kCheckEvery = 25;            // full covariance check period, samples (1 s)
constexpr double kMuSumTolerance = 1e-6;   // |sum of the model probabilities - 1| beyond it: repaired
// The executive owns the sensor's range (executive.max_abs_rate_dps); this
// only keeps absurd inputs out of the arithmetic (no overflow in nu^2).
constexpr double kMaxInputDps = 1e6;
using V = est_detail::Lanes;
using VI = std::int64_t __attribute__((vector_size(16)));

double sq(double v) { return v * v; }
V splat(double v) { return V{v, v}; }
// Lane-wise min and sqrt: the hardware's instructions where there are (SSE2,
// NEON), a plain pair otherwise.
#if defined(__SSE2__)
V vmin(V a, V b) { return _mm_min_pd(a, b); }
V vsqrt(V a) { return _mm_sqrt_pd(a); }
#elif defined(__aarch64__)
V vmin(V a, V b) { return (V)vminq_f64((float64x2_t)a, (float64x2_t)b); }
V vsqrt(V a) { return (V)vsqrtq_f64((float64x2_t)a); }
#else
V vmin(V a, V b) { return a < b ? a : b; }
V vsqrt(V a) { return V{std::sqrt(a[0]), std::sqrt(a[1])}; }
#endif
// The halves of a 3-vector: (x, y) and (z, z) (the spare lane mirrors z, so
// it never holds a value that could trap).
V lanes(const Vec3& v, int h) { return h == 0 ? V{v[0], v[1]} : V{v[2], v[2]}; }
// The start of every sum: -0.0 is the exact identity of + (x + -0.0 == x for
// every x; +0.0 is not, as +0.0 + -0.0 = +0.0), so the compiler drops the
// first addition. Each sum is the one started at +0.0, but for the sign of a
// sum of -0.0 terms only (callgrind: -38 instructions a tick).
constexpr V kSum0 = {-0.0, -0.0};

// Lane constants of the likelihood (update) and of exp_nonpositive, read
// through an opaque pointer: with the values in sight GCC stores each as one
// double and broadcasts it at every use (two instructions), here they are
// vector memory operands. Same values, same arithmetic.
enum LaneConst : int {
  kOne = 0,
  kMinusHalf,
  kLikCap,
  kBig,
  kMinProb,
  kShift,
  kLog2e,
  kPoly  // kPoly + i: the coefficient of f^i in 2^f, i = 0..7
};
alignas(16) const V kLaneConsts[kPoly + 8] = {{1.0, 1.0},
                                              {-0.5, -0.5},
                                              {1400.0, 1400.0},
                                              {1e300, 1e300},
                                              {kMinProbability, kMinProbability},
                                              {6755399441055744.0, 6755399441055744.0},  // 1.5 * 2^52
                                              {1.4426950408889634, 1.4426950408889634},  // log2(e)
                                              {1.0, 1.0},
                                              {0.6931471805599453, 0.6931471805599453},
                                              {0.2402265069591007, 0.2402265069591007},
                                              {0.05550410866482158, 0.05550410866482158},
                                              {0.009618129107628477, 0.009618129107628477},
                                              {0.0013333558146428443, 0.0013333558146428443},
                                              {1.5403530393381606e-4, 1.5403530393381606e-4},
                                              {1.525273380405984e-5, 1.525273380405984e-5}};
const V* lane_consts() {
  const V* k = kLaneConsts;
  asm("" : "+r"(k));  // the compiler no longer knows the values behind k
  return k;
}

// e^x for x in [-700, 0], to ~3e-8 relative (model likelihood ratios; no
// libm call on the hot path): 2^(x log2 e) = 2^n 2^f with n = round(y) by the
// 1.5 * 2^52 rounding trick (n then sits in the low mantissa bits), f in
// [-0.5, 0.5] by its Taylor polynomial, 2^n from the exponent bits. Pure
// vector arithmetic.
V exp_nonpositive(V x, const V* k) {
  const V y = x * k[kLog2e];
  const V t = y + k[kShift];
  const V n = t - k[kShift];
  const V f = y - n;
  const V* c = k + kPoly;
  const V p = c[0] + f * (c[1] + f * (c[2] + f * (c[3] + f * (c[4] + f * (c[5] + f * (c[6] + f * c[7]))))));
  VI bits;
  std::memcpy(&bits, &t, sizeof bits);
  constexpr std::int64_t kShiftBits = 0x4338000000000000;  // bits of kShift
  bits = (bits - kShiftBits + 1023) << 52;
  V two_n;
  std::memcpy(&two_n, &bits, sizeof two_n);
  return p * two_n;
}

using Consts = FlightConsts;

// mix_predict, innovate and update work on one half (two axes) per call and
// are kept out of line: inlined for both halves into step_models, GCC
// interleaved the halves and spilled ~300 vectors a step to the stack
// (callgrind: 1,789 -> 1,678 instructions a step for the same arithmetic).
// IMM mixing, O(M): the transition stays with s_j, else spreads evenly
// (o_i = (1 - s_i)/(M - 1)), so sum_i pi_ij y_i = (s_j - o_j) y_j + sum_i o_i y_i.
// Moments about the previous mixture mean (small differences, no cancellation
// in P + d d^T). Then each model's prediction: rate random walk q_j, bias
// Gauss-Markov about bias_ref.
template <bool D>
[[gnu::noinline]] void mix_predict(FlightModels& __restrict a, const Consts& __restrict c, bool flight,
                                   FlightInnovation& __restrict v) {
  if (!flight) {
    // On the pad the vehicle is still: w known, no rate noise, no mixing.
    for (int j = 0; j < M; ++j) {
      v.cbar[j] = a.mu[j];
      a.pbb[j] += c.padq;
    }
    return;
  }
  V rw = kSum0, rb = kSum0, rd = kSum0;
  for (int i = 0; i < M; ++i) {
    rw += a.mu[i] * a.xw[i];
    rb += a.mu[i] * a.xb[i];
    if constexpr (D) rd += a.mu[i] * a.xd[i];
  }
  // The second moments about the previous mean, each model's own (d, s..)
  // and their off-diagonal sums (u..). The own ones are recomputed where
  // used (same operations, same values): kept from the first loop they
  // outnumber the registers and go through the stack.
  V u1 = kSum0, uw = kSum0, ub = kSum0, uww = kSum0, uwb = kSum0, ubb = kSum0;
  V ud = kSum0, uwd = kSum0, ubd = kSum0, udd = kSum0;
  for (int i = 0; i < M; ++i) {
    const V dw = a.xw[i] - rw, db = a.xb[i] - rb;
    const V o = c.off[i] * a.mu[i];
    u1 += o;
    uw += o * dw;
    ub += o * db;
    uww += o * (a.pww[i] + dw * dw);
    uwb += o * (a.pwb[i] + dw * db);
    ubb += o * (a.pbb[i] + db * db);
    if constexpr (D) {
      const V dd = a.xd[i] - rd;
      ud += o * dd;
      uwd += o * (a.pwd[i] + dw * dd);
      ubd += o * (a.pbd[i] + db * dd);
      udd += o * (a.pdd[i] + dd * dd);
    }
  }
  const V f = c.phi;
  const V one = lane_consts()[kOne];
  for (int j = 0; j < M; ++j) {
    const V dw = a.xw[j] - rw, db = a.xb[j] - rb;
    const V k = c.keep[j] * a.mu[j];
    const V cb = k + u1;
    v.cbar[j] = cb;
    const V ic = one / cb;
    const V xw = (k * dw + uw) * ic, xb = (k * db + ub) * ic;
    const V sww = a.pww[j] + dw * dw, swb = a.pwb[j] + dw * db, sbb = a.pbb[j] + db * db;
    a.pww[j] = (k * sww + uww) * ic - xw * xw + c.q[j];
    a.pwb[j] = f * ((k * swb + uwb) * ic - xw * xb);
    a.pbb[j] = c.phi2 * ((k * sbb + ubb) * ic - xb * xb) + c.gq;
    a.xw[j] = rw + xw;
    a.xb[j] = a.bias_ref + f * (rb + xb - a.bias_ref);
    if constexpr (D) {
      const V dd = a.xd[j] - rd;
      const V xd = (k * dd + ud) * ic;
      const V swd = a.pwd[j] + dw * dd, sbd = a.pbd[j] + db * dd, sdd = a.pdd[j] + dd * dd;
      a.pwd[j] = (k * swd + uwd) * ic - xw * xd;
      a.pbd[j] = f * ((k * sbd + ubd) * ic - xb * xd);
      a.pdd[j] = (k * sdd + udd) * ic - xd * xd;
      a.xd[j] = rd + xd;
    }
  }
}

// Each model's innovation and its variance, and the mixture's.
template <bool D>
[[gnu::noinline]] void innovate(const FlightModels& __restrict a, const Consts& __restrict c, V z, double hd,
                                FlightInnovation& __restrict v) {
  V nu_mix = kSum0, s_mix = kSum0;
  for (int j = 0; j < M; ++j) {
    V phw = a.pww[j] + a.pwb[j], phb = a.pwb[j] + a.pbb[j], hx = a.xw[j] + a.xb[j];
    V s = phw + phb + c.r;
    if constexpr (D) {
      const V phd = a.pwd[j] + a.pbd[j] + a.pdd[j] * hd;
      phw += a.pwd[j] * hd;
      phb += a.pbd[j] * hd;
      s = phw + phb + hd * phd + c.r;
      hx += hd * a.xd[j];
    }
    v.s[j] = s;  // >= R for a PSD P (check() repairs one that is not)
    v.nu[j] = z - hx;
    nu_mix += v.cbar[j] * v.nu[j];
    s_mix += v.cbar[j] * (s + v.nu[j] * v.nu[j]);
  }
  v.nu_mix = nu_mix;
  v.s_mix = s_mix - nu_mix * nu_mix;  // >= min_j S_j (Jensen): no clamp needed
}

// Kalman update of each model, the model likelihoods and probabilities.
template <bool D>
[[gnu::noinline]] void update(FlightModels& __restrict a, double hd, const FlightInnovation& __restrict v) {
  const V* kc = lane_consts();
  V r[M], rmin = kc[kBig];
  for (int j = 0; j < M; ++j) {
    r[j] = v.nu[j] * v.nu[j] / v.s[j];
    rmin = vmin(rmin, r[j]);
  }
  V lik[M], total = kSum0;
  for (int j = 0; j < M; ++j) {
    V phw = a.pww[j] + a.pwb[j], phb = a.pwb[j] + a.pbb[j], phd{};
    if constexpr (D) {
      phd = a.pwd[j] + a.pbd[j] + a.pdd[j] * hd;
      phw += a.pwd[j] * hd;
      phb += a.pbd[j] * hd;
    }
    const V is = kc[kOne] / v.s[j];
    const V g = v.nu[j] * is;
    a.xw[j] += phw * g;
    a.xb[j] += phb * g;
    a.pww[j] -= phw * phw * is;
    a.pwb[j] -= phw * phb * is;
    a.pbb[j] -= phb * phb * is;
    if constexpr (D) {
      a.xd[j] += phd * g;
      a.pwd[j] -= phw * phd * is;
      a.pbd[j] -= phb * phd * is;
      a.pdd[j] -= phd * phd * is;
    }
    // Likelihood relative to the best model (its exponent is 0): no underflow to 0/0.
    lik[j] = v.cbar[j] * exp_nonpositive(kc[kMinusHalf] * vmin(r[j] - rmin, kc[kLikCap]), kc) * vsqrt(is);
    total += lik[j];
  }
  const V it = kc[kOne] / total;
  for (int j = 0; j < M; ++j) a.mu[j] = lik[j] * it + kc[kMinProb];
}
}  // namespace

FlightFilter::FlightFilter() {
  set_consts();
  reset();
}

void FlightFilter::set_consts() {
  consider_sf2_ = sq(params_.scale_factor_sigma);
  consider_ma2_ = sq(params_.misalignment_sigma_rad);
  consts_.r = splat(params_.measurement_noise_dps2);
  consts_.phi = splat(gm_phi_);
  consts_.phi2 = splat(gm_phi_ * gm_phi_);
  consts_.gq = splat(gm_q_);
  consts_.padq = splat(pad_bias_q_);
  for (int i = 0; i < M; ++i) {
    consts_.q[i] = splat(q_[i]);
    consts_.keep[i] = splat(stay_[i] - off_[i]);
    consts_.off[i] = splat(off_[i]);
  }
}

FilterConfigStatus FlightFilter::configure(const FlightFilterParams& p, const FlightProgram& program,
                                           const GyroCalibration& cal) {
  if (!in_ranges(p, kFlightFilterNumbers)) return FilterConfigStatus::kBadNoise;
  if (p.persistent_gate_samples != std::floor(p.persistent_gate_samples)) return FilterConfigStatus::kBadThreshold;
  if (!est_detail::finite_vec(p.earth_rate_dps, 1.0)) return FilterConfigStatus::kBadRate;
  if (!est_detail::program_ok(program)) return FilterConfigStatus::kBadProgram;
  Mat3 inv;
  if (!est_detail::calibration_inverse(cal.matrix, cal.bias_dps, inv)) return FilterConfigStatus::kBadCalibration;
  params_ = p;
  program_ = program;
  cal_inv_ = inv;
  cal_bias_ = cal.bias_dps;
  constexpr double kT = 0.04;  // sample period the noise figures are per
  q_ = {p.quiet_rate_noise_dps2, p.turn_rate_noise_dps2, p.kick_rate_noise_dps2};
  stay_ = {p.quiet_stay_probability, p.turn_stay_probability, p.kick_stay_probability};
  for (int i = 0; i < M; ++i) off_[i] = (1.0 - stay_[i]) / (M - 1);
  gm_phi_ = std::exp(-kT / p.bias_gm_tau_s);
  gm_q_ = sq(p.bias_gm_sigma_dps) * (1.0 - gm_phi_ * gm_phi_) + sq(p.bias_rw_dps_per_sqrt_s) * kT;
  pad_bias_q_ = sq(p.bias_rw_dps_per_sqrt_s) * kT;
  drift_ = p.drift_sigma_deg_per_sqrt_s > 0.0;
  unmodelled_var_ = splat(sq(p.manoeuvre_unmodelled_sigma_dps));
  set_consts();
  reset();
  return FilterConfigStatus::kOk;
}

void FlightFilter::reset() {
  set_consts();  // a resume with lift-off unknown changes the bias model's constants
  for (int h = 0; h < 2; ++h) {
    FlightModels& m = m_[h];
    m = FlightModels{};
    for (int j = 0; j < M; ++j) {
      m.xw[j] = lanes(params_.earth_rate_dps, h);
      m.pbb[j] = splat(sq(params_.turn_on_bias_sigma_dps));
      m.pdd[j] = splat(sq(params_.drift_sigma_deg_per_sqrt_s));
      m.mu[j] = splat(j == kModelQuiet ? 1.0 : kMinProbability);
    }
  }
  for (int i = 0; i < 3; ++i) {
    ax_[i] = Axis{};
    ax_[i].w = params_.earth_rate_dps[i];
    ax_[i].w_ref = ax_[i].w_good = ax_[i].w;
  }
  stages_.reset();
  applied_nominal_ = params_.earth_rate_dps;
  in_flight_ = false;
  aligned_ = false;
  reopened_ = false;
  manoeuvre_ = false;
  last_d2_ = 0.0;
  gated_run_ = 0;
  gated_sign_.fill(0);
  gated_nu_.fill(0.0);
  check_countdown_ = kCheckEvery;
}

void FlightFilter::on_liftoff(double /*t_s*/) {
  // Events come from each sample's in_flight/flight_time_s, so a lift-off
  // seen here and in the next sample is applied once.
}

bool FlightFilter::liftoff_alignment(AlignmentState& out) const {
  if (!in_flight_) return false;
  out = liftoff_align_;
  return true;
}

// Every model of every axis from `a` (the bias-drift covariance x
// bias_decay: the wander's decay since lift-off), the rate w with variance
// max_variance_dps2 (unknown: the first sample sets it), the models equally
// likely: a restart can come in any phase of the flight, and the quiet
// model alone, certain from its first samples, was overconfident while the
// vehicle manoeuvred (restart_test: NEES of the first 5 s 13 on the
// combined profile, 3.9 with the models equally likely).
void FlightFilter::resume_models(const AlignmentState& a, double bias_decay, const Vec3& w) {
  for (int h = 0; h < 2; ++h) {
    FlightModels& m = m_[h];
    for (int j = 0; j < M; ++j) {
      m.xw[j] = lanes(w, h);
      m.xb[j] = lanes(a.bias_dps, h);
      m.xd[j] = lanes(a.drift, h);
      m.pww[j] = splat(params_.max_variance_dps2);
      m.pbb[j] = lanes(a.bias_var_dps2, h);
      m.pdd[j] = lanes(a.drift_var, h);
      m.pbd[j] = lanes(a.bias_drift_cov, h) * splat(bias_decay);
      m.pwb[j] = m.pwd[j] = V{};
      m.mu[j] = splat(1.0 / M);
    }
    m.bias_ref = lanes(a.bias_dps, h);
  }
  in_flight_ = true;
  combine();
}

void FlightFilter::resume_in_flight(const FlightResume& r) {
  reset();
  AlignmentState a;
  // Without an alignment: the nominal bias with its turn-on and in-run doubt.
  a.bias_var_dps2 = Vec3::Constant(sq(params_.turn_on_bias_sigma_dps) + sq(params_.bias_gm_sigma_dps));
  a.drift_var = Vec3::Constant(sq(params_.drift_sigma_deg_per_sqrt_s));
  if (!r.liftoff_known) {
    // No programme; the bias a random constant (phi = 1; the random walk
    // still grows it), not a wander about a lift-off estimate.
    resume_models(a, 1.0, params_.earth_rate_dps);
    consts_.phi = consts_.phi2 = splat(1.0);
    consts_.gq = splat(pad_bias_q_);
    stages_.finish(program_);
    aligned_ = false;
    return;
  }
  // The programme from its stage now on (later events as usual).
  const int st = std::max(stages_.enter(program_, r.flight_time_s), 0);
  applied_nominal_ = program_.stages[static_cast<std::size_t>(st)].rate_dps;
  double decay = 1.0;
  if (r.has_alignment) {
    // The wander added since lift-off: n predictions of phi^2 P + q sum to
    // phi^2n P + q (1 - phi^2n) / (1 - phi^2); the bias mean stays bias_ref.
    constexpr double kT = 0.04;
    decay = std::pow(gm_phi_, std::max(r.flight_time_s, 0.0) / kT);
    const double grown = gm_q_ * (1.0 - decay * decay) / std::max(1.0 - gm_phi_ * gm_phi_, 1e-300);
    a = r.align;
    a.bias_var_dps2 = decay * decay * a.bias_var_dps2 + Vec3::Constant(grown);
  }
  resume_models(a, decay, applied_nominal_);
  aligned_ = r.has_alignment;
}

Vec3 FlightFilter::rate_dps() const { return Vec3(ax_[0].w, ax_[1].w, ax_[2].w); }

Mat3 FlightFilter::rate_covariance_dps2() const {
  Mat3 c = Mat3::Zero();
  for (int i = 0; i < 3; ++i) c(i, i) = ax_[i].pw;
  return c;
}

Vec3 FlightFilter::axis_state(int axis) const {
  Vec3 x = Vec3::Zero();
  const FlightModels& m = m_[half(axis)];
  const int l = lane(axis);
  for (int j = 0; j < M; ++j) x += m.mu[j][l] * Vec3(m.xw[j][l], m.xb[j][l], m.xd[j][l]);
  return x;
}

void FlightFilter::apply_event(int stage) {
  if (stage == 0) {
    // Lift-off: every model starts from the aligned pad state (the quiet
    // model's); the bias's in-flight wander is about its value now.
    for (FlightModels& m : m_) {
      for (auto* e : {&m.xw, &m.xb, &m.xd, &m.pww, &m.pwb, &m.pwd, &m.pbb, &m.pbd, &m.pdd}) {
        for (int j = 1; j < M; ++j) (*e)[j] = (*e)[kModelQuiet];
      }
      m.bias_ref = m.xb[kModelQuiet];
      for (int j = 0; j < M; ++j) m.mu[j] = splat(j == kModelQuiet ? 1.0 : kMinProbability);
    }
    in_flight_ = true;
    aligned_ = true;  // the filter navigates in flight whatever the pad gave; sigma says how well
    for (int i = 0; i < 3; ++i) {
      const FlightModels& m = m_[half(i)];
      const int l = lane(i);
      liftoff_align_.bias_dps[i] = m.xb[kModelQuiet][l];
      liftoff_align_.drift[i] = m.xd[kModelQuiet][l];
      liftoff_align_.bias_var_dps2[i] = m.pbb[kModelQuiet][l];
      liftoff_align_.drift_var[i] = m.pdd[kModelQuiet][l];
      liftoff_align_.bias_drift_cov[i] = m.pbd[kModelQuiet][l];
    }
  }
  const Vec3& nominal = program_.stages[static_cast<std::size_t>(stage)].rate_dps;
  const Vec3 d = nominal - applied_nominal_;
  applied_nominal_ = nominal;
  Vec3 var;
  for (int i = 0; i < 3; ++i) var[i] = sq(params_.stage_step_sigma_dps + params_.stage_step_fraction * std::abs(d[i]));
  // The quiet model takes the step exactly (the vehicle follows the
  // programme); the manoeuvre models carry its doubt. The doubt alone would
  // not survive the next mixing while they are unlikely, so a share of the
  // quiet probability moves to the turn model and the data decide.
  const V moved_share = splat(params_.stage_step_turn_probability);
  for (int h = 0; h < 2; ++h) {
    FlightModels& m = m_[h];
    for (int j = 0; j < M; ++j) {
      m.xw[j] += lanes(d, h);
      if (j != kModelQuiet) m.pww[j] += lanes(var, h);
    }
    const V moved = m.mu[kModelQuiet] * moved_share;
    m.mu[kModelQuiet] -= moved;
    m.mu[kModelTurn] += moved;
  }
  if (var.maxCoeff() > 0.0) {
    reopened_ = true;
    ++counters_.reopenings;
  }
}

void FlightFilter::add_consider() {
  // Calibration residuals: sf * dw_i + misalignment x the other axes' dw, as
  // bias variance, added as the rates move away from their aligned values.
  const double d0 = sq(ax_[0].w - ax_[0].w_ref), d1 = sq(ax_[1].w - ax_[1].w_ref), d2 = sq(ax_[2].w - ax_[2].w_ref);
  const double all = d0 + d1 + d2;
  const double dw2[3] = {d0, d1, d2};
  Vec3 add = Vec3::Zero();
  bool grew = false;
  for (int i = 0; i < 3; ++i) {
    const double cv = consider_sf2_ * dw2[i] + consider_ma2_ * (all - dw2[i]);
    if (cv <= ax_[i].consider_var) continue;
    add[i] = cv - ax_[i].consider_var;
    ax_[i].consider_var = cv;
    grew = true;
  }
  if (!grew) return;
  for (int h = 0; h < 2; ++h) {
    for (int j = 0; j < M; ++j) m_[h].pbb[j] += lanes(add, h);
  }
}

bool FlightFilter::persistent_motion(const std::array<FlightInnovation, 2>& v) {
  // A run of gated samples whose large innovations keep their signs is real
  // motion (a step beyond the gate); random-signed outliers break the run.
  const double big = params_.gate_chi2 / 3.0;
  bool same = true;
  std::array<int, 3> sign{};
  for (int i = 0; i < 3; ++i) {
    // NOLINTNEXTLINE(cppcoreguidelines-init-variables): set from a lane (a clang-tidy 14 miss)
    const double nu = v[half(i)].nu_mix[lane(i)];
    if (sq(nu) / v[half(i)].s_mix[lane(i)] <= big) continue;
    sign[i] = nu > 0.0 ? 1 : -1;
    same = same && (gated_sign_[i] == 0 || gated_sign_[i] == sign[i]);
  }
  gated_run_ = (gated_run_ > 0 && same) ? gated_run_ + 1 : 1;
  gated_sign_ = sign;
  return gated_run_ >= static_cast<int>(params_.persistent_gate_samples);
}

bool FlightFilter::agrees_with_run(int axis, double nu) const {
  // A step gives the same innovation sample after sample (the gated filter
  // does not move); an outlier landing at the end of a real run differs from
  // the run by more than the noise can explain.
  return std::abs(nu - gated_nu_[axis]) <= 4.0 * std::sqrt(2.0 * params_.measurement_noise_dps2);
}

void FlightFilter::combine() {
  for (int h = 0; h < 2; ++h) {
    const FlightModels& m = m_[h];
    V w = kSum0, sum = kSum0;
    for (int j = 0; j < M; ++j) {
      w += m.mu[j] * m.xw[j];
      sum += m.mu[j];
    }
    const V is = 1.0 / sum;
    w *= is;
    V pw = kSum0;
    for (int j = 0; j < M; ++j) {
      const V e = m.xw[j] - w;
      pw += m.mu[j] * (m.pww[j] + e * e);
    }
    // Unmodelled fast motion while manoeuvring: mu is normalised below.
    if (in_flight_) pw += (m.mu[kModelTurn] + m.mu[kModelKick]) * unmodelled_var_;
    pw = vmin(pw * is, splat(params_.max_variance_dps2));
    for (int l = 0; l < (h == 0 ? 2 : 1); ++l) {
      ax_[2 * h + l].w = w[l];
      ax_[2 * h + l].pw = pw[l];
    }
  }
}

bool FlightFilter::models_sound() const {
  for (const Axis& x : ax_) {
    if (!std::isfinite(x.consider_var) || !std::isfinite(x.w_ref)) return false;
  }
  // x - x == 0 exactly when x is finite (inf and NaN give NaN); the sum is
  // check()'s, in its order.
  const V zero{};
  VI bad{};
  for (const FlightModels& a : m_) {
    V mu_sum = kSum0;
    for (int j = 0; j < M; ++j) {
      const V sum = a.xw[j] + a.xb[j] + a.xd[j] + a.pww[j] + a.pwb[j] + a.pbb[j] + a.pwd[j] + a.pbd[j] + a.pdd[j];
      // NOLINTNEXTLINE(misc-redundant-expression): x - x is the finiteness test above
      bad |= ~(sum - sum == zero) | (a.pww[j] < zero) | (a.pbb[j] < zero) | (a.pdd[j] < zero);
      // NOLINTNEXTLINE(misc-redundant-expression): the same test on the weight
      bad |= ~(a.mu[j] - a.mu[j] == zero) | (a.mu[j] < zero);
      mu_sum += a.mu[j];
    }
    const V e = mu_sum - splat(1.0);
    bad |= ~((e < splat(kMuSumTolerance)) & (e > splat(-kMuSumTolerance)));
  }
  return (bad[0] | bad[1]) == 0;
}

void FlightFilter::check() {
  // Variances bounded above by max; a negative variance or a non-finite value
  // (NaN/inf propagate into the sum) is a numerical fault, counted: a faulty
  // quiet model restarts from its prior about the last good published rate
  // (rate unknown: the bound; bias about its lift-off value), any other model
  // from the quiet one. Never clamped to zero: a repaired model must not be
  // overconfident.
  const double top = params_.max_variance_dps2;
  if (models_sound()) {
    // The common case: nothing to repair, only the bound (vmin is std::min on
    // finite values; the spare lane, the same arithmetic as z, stays z).
    for (FlightModels& a : m_) {
      for (int j = 0; j < M; ++j) {
        a.pww[j] = vmin(a.pww[j], splat(top));
        a.pbb[j] = vmin(a.pbb[j], splat(top));
      }
    }
    return;
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(ax_[i].consider_var) || !std::isfinite(ax_[i].w_ref)) {
      ++counters_.covariance_repairs;
      ax_[i].consider_var = 0.0;
      ax_[i].w_ref = ax_[i].w_good;
    }
    FlightModels& a = m_[half(i)];
    const int l = lane(i);
    for (int j = 0; j < M; ++j) {
      const double sum = a.xw[j][l] + a.xb[j][l] + a.xd[j][l] + a.pww[j][l] + a.pwb[j][l] + a.pbb[j][l] + a.pwd[j][l] +
                         a.pbd[j][l] + a.pdd[j][l];
      const bool fault = !std::isfinite(sum) || a.pww[j][l] < 0.0 || a.pbb[j][l] < 0.0 || a.pdd[j][l] < 0.0;
      a.pww[j][l] = std::min(a.pww[j][l], top);
      a.pbb[j][l] = std::min(a.pbb[j][l], top);
      if (!fault) continue;
      ++counters_.covariance_repairs;
      if (j != kModelQuiet) {
        for (auto* e : {&a.xw, &a.xb, &a.xd, &a.pww, &a.pwb, &a.pwd, &a.pbb, &a.pbd, &a.pdd}) {
          (*e)[j][l] = (*e)[kModelQuiet][l];
        }
        continue;
      }
      const double bias_sigma = in_flight_ ? params_.bias_gm_sigma_dps : params_.turn_on_bias_sigma_dps;
      a.xw[j][l] = ax_[i].w_good;
      a.xb[j][l] = in_flight_ ? a.bias_ref[l] : 0.0;
      a.xd[j][l] = 0.0;
      a.pww[j][l] = top;
      a.pbb[j][l] = std::min(sq(bias_sigma) + ax_[i].consider_var, top);
      a.pdd[j][l] = sq(params_.drift_sigma_deg_per_sqrt_s);
      a.pwb[j][l] = a.pwd[j][l] = a.pbd[j][l] = 0.0;
    }
    // The model probabilities: a NaN likelihood poisons them all; restart
    // from equal odds (the widest mixture: conservative until the
    // likelihoods sort the models again).
    double mu_sum = 0.0;
    bool mu_bad = false;
    for (int j = 0; j < M; ++j) {
      mu_bad = mu_bad || !std::isfinite(a.mu[j][l]) || a.mu[j][l] < 0.0;
      mu_sum += a.mu[j][l];
    }
    if (mu_bad || !(std::abs(mu_sum - 1.0) < kMuSumTolerance)) {
      ++counters_.covariance_repairs;
      for (int j = 0; j < M; ++j) a.mu[j][l] = 1.0 / M;
    }
  }
  // The spare lane follows z (never trapping, never published).
  FlightModels& m = m_[1];
  for (auto* e : {&m.xw, &m.xb, &m.xd, &m.pww, &m.pwb, &m.pwd, &m.pbb, &m.pbd, &m.pdd, &m.mu}) {
    for (V& x : *e) x[1] = x[0];
  }
  m.bias_ref[1] = m.bias_ref[0];
}

double FlightFilter::drift_regressor(const FilterInput& in) const {
  double t = in.t_s;
  if (in.in_flight && params_.drift_time_origin != DriftTimeOrigin::kPowerOn) {
    t = in.flight_time_s;
    const int st = stages_.stage();
    if (params_.drift_time_origin == DriftTimeOrigin::kStageStart && st >= 0) {
      t -= program_.stages[static_cast<std::size_t>(st)].start_s;
    }
  }
  return 1.0 / std::sqrt(std::max(t, params_.drift_time_floor_s));
}

// Real motion beyond the gate: open the rate where the innovation is large,
// make the kick model likely there, and take the sample if it agrees with the
// run (else open by the smaller of the two innovations and leave the sample
// out: the next one is inside the opened gate). True: the sample was taken.
template <bool D>
bool FlightFilter::reopen_for_motion(std::array<FlightInnovation, 2>& v, const double (&d2a)[3], const Vec3& zc,
                                     double hd) {
  const Consts& c = consts_;
  bool take = true;
  for (int i = 0; i < 3; ++i) {
    // NOLINTNEXTLINE(cppcoreguidelines-init-variables): set from a lane (a clang-tidy 14 miss)
    const double nu = v[half(i)].nu_mix[lane(i)];
    if (d2a[i] > params_.gate_chi2 / 3.0) take = take && agrees_with_run(i, nu);
  }
  for (int h = 0; h < 2; ++h) {
    V add{}, kick{};
    for (int l = 0; l < 2; ++l) {
      const int i = h == 0 ? l : 2;
      const bool big = d2a[i] > params_.gate_chi2 / 3.0;
      // NOLINTNEXTLINE(cppcoreguidelines-init-variables): set from a lane (a clang-tidy 14 miss)
      const double nu2 = sq(v[h].nu_mix[l]);
      add[l] = big ? (take ? nu2 : std::min(nu2, sq(gated_nu_[i]))) : 0.0;
      kick[l] = big ? 1.0 : 0.0;
    }
    for (int j = 0; j < M; ++j) {
      m_[h].pww[j] += add;
      v[h].cbar[j] = kick * splat(j == kModelKick ? 1.0 : 0.0) + (1.0 - kick) * v[h].cbar[j];
    }
    if (take) innovate<D>(m_[h], c, lanes(zc, h), hd, v[h]);
  }
  gated_run_ = 0;
  gated_sign_.fill(0);
  reopened_ = true;
  ++counters_.reopenings;
  return take;
}

// Combines the models into the published estimate, checks them, and sets the
// manoeuvre flag (a re-open this sample, or the quiet model unlikely in flight).
void FlightFilter::finish_step(bool motion) {
  combine();
  bool bad = false;
  for (const Axis& a : ax_) bad = bad || !(std::isfinite(a.w) && a.pw >= 0.0);
  if (!bad) {
    for (Axis& a : ax_) a.w_good = a.w;
  }
  // Every model is checked every kCheckEvery samples; a non-finite or
  // negative published value (any model's NaN reaches it) at once.
  if (--check_countdown_ == 0 || bad) {
    check_countdown_ = kCheckEvery;
    check();
    combine();
  }
  bool man = motion;
  for (int i = 0; i < 3; ++i) {
    man = man || (in_flight_ && 1.0 - m_[half(i)].mu[kModelQuiet][lane(i)] > params_.manoeuvre_probability);
  }
  if (man && !manoeuvre_) ++counters_.manoeuvre_entries;
  manoeuvre_ = man;
}

template <bool D>
StepResult FlightFilter::step_models(const FilterInput& in) {
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-member-init): mix_predict fills it before any read (not zeroed per step)
  std::array<FlightInnovation, 2> v;
  const Vec3 zc = in.has_measurement ? Vec3(cal_inv_ * (in.z_dps - cal_bias_)) : Vec3::Zero();
  const double hd = D ? drift_regressor(in) : 0.0;
  const Consts& c = consts_;
  for (int h = 0; h < 2; ++h) {
    mix_predict<D>(m_[h], c, in_flight_, v[h]);
    innovate<D>(m_[h], c, lanes(zc, h), hd, v[h]);
  }
  StepResult result = in.has_measurement ? StepResult::kAccepted : StepResult::kPredictOnly;
  bool motion = false;  // a persistent-motion re-open this sample
  if (in.has_measurement) {
    const V d01 = v[0].nu_mix * v[0].nu_mix / v[0].s_mix, d2z = v[1].nu_mix * v[1].nu_mix / v[1].s_mix;
    const double d2a[3] = {d01[0], d01[1], d2z[0]};
    last_d2_ = d2a[0] + d2a[1] + d2a[2];
    if (!(last_d2_ > params_.gate_chi2)) {
      gated_run_ = 0;
      gated_sign_.fill(0);
    } else if (in_flight_ && persistent_motion(v)) {
      if (!reopen_for_motion<D>(v, d2a, zc, hd)) result = StepResult::kRejectedGate;
      motion = true;
    } else {
      result = StepResult::kRejectedGate;
    }
    for (int i = 0; i < 3; ++i) gated_nu_[i] = gated_run_ > 0 ? v[half(i)].nu_mix[lane(i)] : 0.0;
  }
  for (int h = 0; h < 2; ++h) {
    if (result == StepResult::kAccepted) update<D>(m_[h], hd, v[h]);
    else m_[h].mu = v[h].cbar;
  }
  finish_step(motion);
  return result;
}

StepResult FlightFilter::step(const FilterInput& in) {
  ++counters_.steps;
  reopened_ = false;
  if (!std::isfinite(in.t_s) || (in.in_flight && !std::isfinite(in.flight_time_s)) ||
      (in.has_measurement && !est_detail::finite_vec(in.z_dps, kMaxInputDps))) {
    ++counters_.rejected_invalid;
    return StepResult::kRejectedInvalid;
  }
  if (stages_.advance(program_, in.in_flight, in.flight_time_s)) apply_event(stages_.stage());
  if (in_flight_) add_consider();
  const StepResult result = drift_ ? step_models<true>(in) : step_models<false>(in);
  if (!aligned_) {
    bool ok = true;
    for (int i = 0; i < 3; ++i) ok = ok && m_[half(i)].pbb[kModelQuiet][lane(i)] <= sq(params_.align_bias_sigma_dps);
    aligned_ = ok;
  }
  if (result == StepResult::kAccepted) ++counters_.accepted;
  if (result == StepResult::kRejectedGate) ++counters_.rejected_gate;
  return result;
}

}  // namespace bins
