#include "bins/sim/vehicle_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bins/sim/sim_random.hpp"

namespace bins::sim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;  // m/s^2

double draw(std::mt19937_64& rng, Range r) { return rnd::uniform(rng, r.lo, r.hi); }
}  // namespace

int Timeline::stage_at(double t) const {
  int idx = -1;
  for (std::size_t i = 0; i < num_stages; ++i) {
    if (t >= stage_start_s[i]) idx = static_cast<int>(i);
  }
  return idx;
}

// ---------------------------------------------------------------- programme

void ProgrammePart::set_steps(const FlightProgram& p, const Timeline& tl) {
  tl_ = &tl;
  turn_ = false;
  for (std::size_t i = 0; i < p.num_stages; ++i) st_[i] = StageLaw{p.stages[i].rate_dps, Vec3::Zero(), 0.0};
}

void ProgrammePart::set_dispersed(const FlightProgram& p, const Timeline& tl, const SimDynamicsParams& d,
                                  std::mt19937_64& rng) {
  set_steps(p, tl);
  for (std::size_t i = 0; i < p.num_stages; ++i) {
    for (int a = 0; a < 3; ++a) {
      const double k = rnd::uniform(rng, 1.0 - d.dispersion_fraction, 1.0 + d.dispersion_fraction);
      st_[i].a[a] = p.stages[i].rate_dps[a] * k + rnd::draw(rng, d.dispersion_sigma_dps, true);
    }
    const double ramp = draw(rng, dyn::kStagingRampS);
    st_[i].ramp_s = i == 0 ? 0.0 : std::min(ramp, 0.5 * (tl.stage_end_s(i) - tl.stage_start_s[i]));
  }
}

// Point-mass pitch-over and gravity turn over stage 1 (Euler, step h_):
// zero rate until vertical_s; a linear kick ramp to kick_rate_dps; the kick
// rate held for hold_s; then a first-order blend from the kick rate into the
// gravity-turn rate q = -s g cos(gamma)/V, softly bounded by the kick rate
// (x / (1 + x^4)^(1/4): at low speed the pure turn is steeper than guidance
// lets it be), the blend no faster than the kick's 0.3 deg/s^2. gamma
// integrates the rate (zero angle of attack); V the thrust (rocket equation,
// constant mass flow) less gravity. Returns gamma at the staging.
double ProgrammePart::turn_integrate(double hold_s, bool fill) {
  const GravityTurn& g = gt_;
  const double t1 = tl_->stage_end_s(0);
  const double kick_end = g.vertical_s + g.kick_ramp_s, hold_end = kick_end + hold_s;
  // Integrated as a pitch-over from the vertical (gamma falling from 90 deg);
  // the table takes the programme's sense.
  const double kick = -std::abs(g.kick_rate_dps), sense = g.kick_rate_dps > 0.0 ? 1.0 : -1.0;
  double v = 0.0, gamma = 90.0, blend_s = -1.0;
  for (std::size_t k = 0; k < nq_; ++k) {
    const double t = static_cast<double>(k) * h_;
    const double accel = g.thrust_to_weight * kG / (1.0 - (1.0 - 1.0 / g.mass_ratio) * std::min(t / t1, 1.0));
    const double x = g.scale * kG * std::cos(gamma * kDeg) / std::max(v, 1.0) / kDeg / -kick;
    const double qgt = kick * x / std::sqrt(std::sqrt(1.0 + x * x * x * x));
    double q = 0.0;
    if (t < g.vertical_s) q = 0.0;
    else if (t < kick_end) q = kick * (t - g.vertical_s) / g.kick_ramp_s;
    else if (t < hold_end) q = kick;
    else {
      if (blend_s < 0.0) blend_s = std::max(g.blend_s, std::abs(kick - qgt) / 0.3);
      const double e = std::exp(-(t - hold_end) / blend_s);
      q = e * kick + (1.0 - e) * qgt;
    }
    if (fill) q_[k] = -sense * q;
    v += (accel - kG * std::sin(gamma * kDeg)) * h_;
    gamma += q * h_;
  }
  return gamma;
}

void ProgrammePart::set_gravity_turn(const FlightProgram& p, const Timeline& tl, std::mt19937_64& rng) {
  set_steps(p, tl);
  turn_ = true;
  GravityTurn& g = gt_;
  const double dir = p.stages[0].rate_dps.z() > 0.0 ? 1.0 : -1.0;  // pitch-over sense of the programme
  g.vertical_s = draw(rng, dyn::kVerticalRiseS);
  g.kick_ramp_s = draw(rng, dyn::kKickRampS);
  g.blend_s = draw(rng, dyn::kKickBlendS);
  g.thrust_to_weight = draw(rng, dyn::kLiftoffThrustToWeight);
  g.mass_ratio = draw(rng, dyn::kStage1MassRatio);
  g.scale = draw(rng, dyn::kGravityTurnScale);
  g.target_gamma_deg = draw(rng, dyn::kStage1EndGammaDeg);
  const double t1 = tl.stage_end_s(0);
  h_ = std::max(0.1, t1 / static_cast<double>(kTable - 1));
  nq_ = std::min(kTable, static_cast<std::size_t>(std::ceil(t1 / h_)) + 1);
  // Guidance: the kick that reaches the target flight-path angle at the
  // staging, by shooting on one parameter u in [0, 2] (more u, more turn):
  // u <= 1 the kick rate across its range, held 0 s; u > 1 the largest kick,
  // held (u - 1) x kKickMaxHoldS.
  auto set_kick = [&](double u) {
    g.kick_rate_dps = dir * (dyn::kKickRateDps.lo + std::min(u, 1.0) * (dyn::kKickRateDps.hi - dyn::kKickRateDps.lo));
    g.kick_hold_s = std::max(u - 1.0, 0.0) * dyn::kKickMaxHoldS;
  };
  double lo = 0.0, hi = 2.0;
  for (int it = 0; it < 30; ++it) {
    const double mid = 0.5 * (lo + hi);
    set_kick(mid);
    (turn_integrate(g.kick_hold_s, false) > g.target_gamma_deg ? lo : hi) = mid;
  }
  set_kick(0.5 * (lo + hi));
  g.end_gamma_deg = turn_integrate(g.kick_hold_s, true);
  // Upper stages: the nominal mean x k, decaying linearly from (1 + r) to (1 - r) of it over the stage.
  for (std::size_t i = 1; i < p.num_stages; ++i) {
    const double mean = draw(rng, dyn::kUpperStageScale) * p.stages[i].rate_dps.z();
    const double r = draw(rng, dyn::kUpperStageDecay);
    st_[i].a.z() = mean * (1.0 + r);
    st_[i].b.z() = -2.0 * mean * r;
    st_[i].ramp_s = std::min(draw(rng, dyn::kStagingRampS), 0.5 * (tl.stage_end_s(i) - tl.stage_start_s[i]));
  }
}

Vec3 ProgrammePart::law(std::size_t i, double t) const {
  const double len = tl_->stage_end_s(i) - tl_->stage_start_s[i];
  const double u = len > 0.0 ? std::clamp((t - tl_->stage_start_s[i]) / len, 0.0, 1.0) : 0.0;
  Vec3 r = st_[i].a + u * st_[i].b;
  if (i == 0 && turn_) {
    const double x = std::max(t, 0.0) / h_;
    const std::size_t k = std::min(static_cast<std::size_t>(x), nq_ - 2);
    const double w = std::min(x - static_cast<double>(k), 1.0);
    r.z() = (1.0 - w) * q_[k] + w * q_[k + 1];
  }
  return r;
}

Vec3 ProgrammePart::rate_dps(double t) const {
  const int si = tl_->stage_at(t);
  if (si < 0) return Vec3::Zero();
  const auto i = static_cast<std::size_t>(si);
  const double into = t - tl_->stage_start_s[i];
  if (i == 0 || into >= st_[i].ramp_s) return law(i, t);
  const double w = into / st_[i].ramp_s;
  return (1.0 - w) * law(i - 1, tl_->stage_start_s[i]) + w * law(i, t);
}

// -------------------------------------------------------------------- modes

void ModesPart::start(const Timeline& tl, std::mt19937_64& rng) {
  tl_ = &tl;
  const struct {
    Kind kind;
    int axis;
    Range f, rms, zeta;
  } spec[kNum] = {
      {kControl, 0, dyn::kControlHz, dyn::kControlRmsDps, dyn::kControlZeta},
      {kControl, 1, dyn::kControlHz, dyn::kControlRmsDps, dyn::kControlZeta},
      {kControl, 2, dyn::kControlHz, dyn::kControlRmsDps, dyn::kControlZeta},
      {kSlosh, 1, dyn::kSloshHz, dyn::kSloshRmsDps, dyn::kSloshZeta},
      {kSlosh, 2, dyn::kSloshHz, dyn::kSloshRmsDps, dyn::kSloshZeta},
      {kBending, 1, dyn::kBendingHz, dyn::kBendingRmsDps, dyn::kBendingZeta},
      {kBending, 2, dyn::kBendingHz, dyn::kBendingRmsDps, dyn::kBendingZeta},
  };
  for (std::size_t i = 0; i < kNum; ++i) {
    Mode& m = m_[i];
    m = Mode{};
    m.kind = spec[i].kind;
    m.axis = spec[i].axis;
    m.f_hz = draw(rng, spec[i].f);
    m.rms_dps = draw(rng, spec[i].rms);
    m.zeta = draw(rng, spec[i].zeta);
    m.drift = m.kind == kSlosh ? draw(rng, dyn::kSloshDrift) : 0.0;
    rnd::gauss_pair(rng, m.x, &m.v);  // stationary start: the drawn RMS from lift-off
    m.x *= m.rms_dps;
    m.v *= 2.0 * std::numbers::pi * frequency_hz(m, 0.0) * m.rms_dps;
  }
}

void ModesPart::discretise(Mode& m, double f_hz, double dt) {
  const double w = 2.0 * std::numbers::pi * f_hz, sg = m.zeta * w, wd = w * std::sqrt(1.0 - m.zeta * m.zeta);
  const double e = std::exp(-sg * dt), c = std::cos(wd * dt), s = std::sin(wd * dt);
  m.p11 = e * (c + sg / wd * s);
  m.p12 = e * s / wd;
  m.p21 = -e * w * w / wd * s;
  m.p22 = e * (c - sg / wd * s);
  const double pxx = m.rms_dps * m.rms_dps, pvv = w * w * pxx;
  const double q11 = pxx - (m.p11 * m.p11 * pxx + m.p12 * m.p12 * pvv);
  const double q12 = -(m.p11 * m.p21 * pxx + m.p12 * m.p22 * pvv);
  const double q22 = pvv - (m.p21 * m.p21 * pxx + m.p22 * m.p22 * pvv);
  // Cholesky of the 2x2 noise covariance; rounding can leave a tiny negative pivot.
  m.l11 = std::sqrt(std::max(q11, 0.0));
  m.l21 = m.l11 > 0.0 ? q12 / m.l11 : 0.0;
  m.l22 = std::sqrt(std::max(q22 - m.l21 * m.l21, 0.0));
  m.dt = dt;
  m.f_cached = f_hz;
}

double ModesPart::frequency_hz(const Mode& m, double t) const {
  if (m.kind != kSlosh) return m.f_hz;
  // Tanks drain over each stage: the frequency rises by `drift`, back at each staging.
  const int si = std::max(tl_->stage_at(t), 0);
  const auto i = static_cast<std::size_t>(si);
  const double len = tl_->stage_end_s(i) - tl_->stage_start_s[i];
  const double u = len > 0.0 ? std::clamp((t - tl_->stage_start_s[i]) / len, 0.0, 1.0) : 0.0;
  return m.f_hz * (1.0 + m.drift * u);
}

Vec3 ModesPart::step(double t, double dt, std::mt19937_64& rng) {
  Vec3 r = Vec3::Zero();
  for (Mode& m : m_) {
    if (dt > 0.0) {
      const double f = frequency_hz(m, t);
      if (dt != m.dt || f != m.f_cached) discretise(m, f, dt);
      double w1 = 0.0, w2 = 0.0;
      rnd::gauss_pair(rng, w1, &w2);
      const double x = m.p11 * m.x + m.p12 * m.v + m.l11 * w1;
      m.v = m.p21 * m.x + m.p22 * m.v + m.l21 * w1 + m.l22 * w2;
      m.x = x;
    }
    r[m.axis] += m.x;
  }
  return r;
}

// ------------------------------------------------------------------- events

void EventsPart::draw_separations(const Timeline& tl, std::mt19937_64& rng) {
  auto add = [&](double t0, Range pitch_yaw, Range roll) {
    TipOff& e = tip_[num_tipoffs_++];
    e.t0 = t0;
    for (int a = 0; a < 3; ++a) {
      e.amp_dps[a] = rnd::sign(rng) * draw(rng, a == 0 ? roll : pitch_yaw);
      e.tau_s[a] = draw(rng, dyn::kRecaptureS) / 3.0;
      const bool osc = rnd::uniform01(rng) < dyn::kTipOffOscillationProbability;
      const double f = draw(rng, dyn::kTipOffOscillationHz);  // drawn either way: fixed stream layout
      e.f_hz[a] = osc ? f : 0.0;
    }
  };
  for (std::size_t i = 1; i < tl.num_stages && num_tipoffs_ + 1 < kMaxTipOffs; ++i) {
    add(tl.stage_start_s[i], dyn::kTipOffPitchYawDps, dyn::kTipOffRollDps);
  }
  if (tl.fairing_s >= 0.0) add(tl.fairing_s, dyn::kFairingKickDps, dyn::kFairingKickDps);
}

void EventsPart::draw_gusts(std::mt19937_64& rng) {
  for (int axis : {2, 1}) {  // pitch, yaw
    Gust& g = gust_[num_gusts_++];
    g.axis = axis;
    g.peak_dps = rnd::sign(rng) * draw(rng, dyn::kGustPeakDps);
    g.len_s = draw(rng, dyn::kGustLengthS);
    g.t0 = rnd::uniform(rng, dyn::kGustWindowS.lo, dyn::kGustWindowS.hi - g.len_s);
  }
}

void EventsPart::draw_roll(std::mt19937_64& rng) {
  roll_.rate_dps = rnd::sign(rng) * draw(rng, dyn::kRollRateDps);
  roll_.len_s = draw(rng, dyn::kRollLengthS);
  roll_.t0 = draw(rng, dyn::kRollStartS);
  roll_.ramp_s = std::min(std::abs(roll_.rate_dps) / draw(rng, dyn::kRollAccelDps2), roll_.len_s / 3.0);
  roll_on_ = true;
}

Vec3 EventsPart::rate_dps(double t) const {
  Vec3 r = Vec3::Zero();
  for (std::size_t i = 0; i < num_tipoffs_; ++i) {
    const TipOff& e = tip_[i];
    const double dt = t - e.t0;
    if (dt < 0.0) continue;
    for (int a = 0; a < 3; ++a) {
      if (dt > 12.0 * e.tau_s[a]) continue;  // below 1e-5 of the tip-off
      const double env = e.amp_dps[a] * std::exp(-dt / e.tau_s[a]);
      r[a] += e.f_hz[a] > 0.0 ? env * std::cos(2.0 * std::numbers::pi * e.f_hz[a] * dt) : env;
    }
  }
  for (std::size_t i = 0; i < num_gusts_; ++i) {
    const Gust& g = gust_[i];
    const double u = (t - g.t0) / g.len_s;
    if (u > 0.0 && u < 1.0) r[g.axis] += 0.5 * g.peak_dps * (1.0 - std::cos(2.0 * std::numbers::pi * u));
  }
  if (roll_on_) {
    const double u = t - roll_.t0, len = roll_.len_s, ramp = roll_.ramp_s;
    const double w = u <= 0.0 || u >= len ? 0.0 : std::min({u / ramp, 1.0, (len - u) / ramp});
    r.x() += w * roll_.rate_dps;
  }
  return r;
}

// ---------------------------------------------------------------- composite

VehicleDynamics::VehicleDynamics(const SimDynamicsParams& d, const FlightProgram& program) : d_(d), program_(program) {}

bool VehicleDynamics::has_modes() const {
  return d_.model == DynamicsModel::kOscillation || d_.model == DynamicsModel::kCombined;
}

void VehicleDynamics::start_run(std::uint64_t seed, std::uint32_t run) {
  const DynamicsModel m = d_.model;
  const bool combined = m == DynamicsModel::kCombined;
  const bool jitter = m == DynamicsModel::kDispersed || m == DynamicsModel::kGravityTurn || combined;
  std::mt19937_64 rng;
  rnd::seed_stream(rng, seed, run, rnd::kTimeline);
  tl_ = Timeline{};
  tl_.num_stages = program_.num_stages;
  tl_.end_s = program_.end_s;
  const double fairing_after = draw(rng, dyn::kFairingAfterStagingS);  // first: same draw with or without jitter
  for (std::size_t i = 0; i < program_.num_stages; ++i) {
    const double j = rnd::uniform(rng, -d_.staging_jitter_s, d_.staging_jitter_s);
    double t = program_.stages[i].start_s + (i > 0 && jitter ? j : 0.0);
    if (i > 0) {  // keep the order and at least 1 s per stage
      const double lo = tl_.stage_start_s[i - 1] + 1.0;
      t = std::clamp(t, lo, std::max(tl_.end_s - 1.0, lo));
    }
    tl_.stage_start_s[i] = t;
  }
  if (tl_.num_stages > 1 && tl_.stage_start_s[1] + fairing_after < tl_.end_s) {
    tl_.fairing_s = tl_.stage_start_s[1] + fairing_after;
  }
  rnd::seed_stream(rng, seed, run, rnd::kProgramme);
  if (m == DynamicsModel::kDispersed) prog_.set_dispersed(program_, tl_, d_, rng);
  else if (m == DynamicsModel::kGravityTurn || combined) prog_.set_gravity_turn(program_, tl_, rng);
  else prog_.set_steps(program_, tl_);
  events_.clear();
  if (m == DynamicsModel::kSeparation || combined) {
    rnd::seed_stream(rng, seed, run, rnd::kSeparation);
    events_.draw_separations(tl_, rng);
  }
  if (m == DynamicsModel::kGust || combined) {
    rnd::seed_stream(rng, seed, run, rnd::kGust);
    events_.draw_gusts(rng);
  }
  if (m == DynamicsModel::kRollProgramme || combined) {
    rnd::seed_stream(rng, seed, run, rnd::kRoll);
    events_.draw_roll(rng);
  }
  if (has_modes()) {
    rnd::seed_stream(mode_rng_, seed, run, rnd::kModes);
    modes_.start(tl_, mode_rng_);
  }
  last_t_ = 0.0;
}

Vec3 VehicleDynamics::rate_dps(double t) {
  if (d_.model == DynamicsModel::kPaper) return program_.nominal_rate_dps(t);
  Vec3 r = prog_.rate_dps(t) + events_.rate_dps(t);
  if (has_modes()) r += modes_.step(t, t - last_t_, mode_rng_);
  last_t_ = t;
  return r;
}

}  // namespace bins::sim
