#include "bins/visibility/schedule.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace bins::visibility {

namespace {
constexpr double kEps = 2.220446049250313e-16;

Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return Vec3d{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }

// Brent's root finder on a bracket with f(a), f(b) of opposite sign (or zero).
template <typename F>
double brent_root(F&& f, double a, double b, double fa, double fb, double tol, bool& ok) {
  ok = true;
  double c = b, fc = fb, d = b - a, e = d;
  for (int iter = 0; iter < 100; ++iter) {
    if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
      c = a;
      fc = fa;
      e = d = b - a;
    }
    if (std::fabs(fc) < std::fabs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol1 = 2.0 * kEps * std::fabs(b) + 0.5 * tol;
    const double xm = 0.5 * (c - b);
    if (std::fabs(xm) <= tol1 || fb == 0.0) return b;
    if (std::fabs(e) >= tol1 && std::fabs(fa) > std::fabs(fb)) {
      double p = 0.0, q = 0.0;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * xm * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, r = fb / fc;
        p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
        q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::fabs(p);
      const double min1 = 3.0 * xm * q - std::fabs(tol1 * q);
      const double min2 = std::fabs(e * q);
      if (2.0 * p < std::min(min1, min2)) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::fabs(d) > tol1 ? d : std::copysign(tol1, xm);
    if (!f(b, fb)) {
      ok = false;
      return b;
    }
  }
  return b;
}

// Safeguarded Newton on a bracket, started from the cubic Hermite
// interpolant of the bracket's values and slopes (no propagation).
template <typename G>
double newton_root(G&& g, double a, double b, double fa, double da, double fb, double db, double tol, bool& ok) {
  ok = true;
  double lo = a, hi = b;
  if (fa > 0.0) {
    lo = b;
    hi = a;
  }  // f(lo) < 0 <= f(hi); lo may be > hi
  const double h = b - a;
  auto herm = [&](double u) {
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * fa + (u3 - 2 * u2 + u) * h * da + (-2 * u3 + 3 * u2) * fb + (u3 - u2) * h * db;
  };
  double ul = 0.0, uh = 1.0;
  if (fa > 0.0) {
    ul = 1.0;
    uh = 0.0;
  }
  for (int k = 0; k < 30; ++k) {
    const double um = 0.5 * (ul + uh);
    if (herm(um) < 0.0) ul = um;
    else uh = um;
  }
  double x = a + 0.5 * (ul + uh) * h;
  for (int it = 0; it < 40; ++it) {
    double fx = 0, dx = 0;
    if (!g(x, fx, dx)) {
      ok = false;
      return x;
    }
    if (fx < 0.0) lo = x;
    else hi = x;
    // Converged: tested before the bracket safeguard, because at unix-time
    // magnitudes (ulp 0.24 us) a step this small may round to x itself, which
    // the safeguard would take for a step out of the bracket and bisect.
    if (dx != 0.0 && std::fabs(fx / dx) < tol) return x - fx / dx;
    double xn = dx != 0.0 ? x - fx / dx : 0.5 * (lo + hi);
    const double mn = std::min(lo, hi), mx = std::max(lo, hi);
    if (!(xn > mn && xn < mx)) xn = 0.5 * (lo + hi);
    if (std::fabs(xn - x) < tol || std::fabs(hi - lo) < tol) return xn;
    x = xn;
  }
  return x;
}

}  // namespace

const char* to_string(ScheduleStatus s) {
  switch (s) {
    case ScheduleStatus::kOk: return "ok";
    case ScheduleStatus::kBadSpan: return "span must be finite, positive and at most 31 days";
    case ScheduleStatus::kCapacity: return "capacity exceeded (windows dropped)";
    case ScheduleStatus::kSgp4Error: return "a satellite failed to propagate inside the span";
    case ScheduleStatus::kNoInput: return "no satellites or no stations (or more than 16 stations)";
  }
  return "?";
}

bool WindowList::push(const Window& w) {
  if (n_ >= kMaxWindows) {
    overflow_ = true;
    return false;
  }
  w_[n_++] = w;
  return true;
}

void WindowList::sort() {
  std::sort(w_, w_ + n_, [](const Window& a, const Window& b) {
    if (a.aos_s != b.aos_s) return a.aos_s < b.aos_s;
    if (a.sat != b.sat) return a.sat < b.sat;
    return a.station < b.station;
  });
}

// ---------------------------------------------------------------------------
// Per-pair window tracker: consumes samples in time order, refines crossings
// and maxima through the scheduler's evaluator.
struct Scheduler::Tracker {
  Scheduler* s = nullptr;
  std::size_t sat = 0, st = 0;
  double mask = 0;      // rad
  double lam_near = 0;  // hidden-peak check only when the satellite is this close
  WindowList* out = nullptr;
  bool have1 = false, have2 = false;
  Sample p1, p2;
  bool open = false;
  Window w;
  Sample best, best_prev, best_next;
  bool best_is_last = false;
  bool failed = false;
  bool dropped = false;

  bool f(double t, double& v) {
    Sample x;
    if (!s->eval(sat, st, t, x)) {
      failed = true;
      return false;
    }
    v = x.el - mask;
    return true;
  }
  bool el(double t, double& v) {
    Sample x;
    if (!s->eval(sat, st, t, x)) {
      failed = true;
      return false;
    }
    v = x.el;
    return true;
  }
  bool fd(double t, double& v, double& d) {
    Sample x;
    if (!s->eval(sat, st, t, x)) {
      failed = true;
      return false;
    }
    v = x.el - mask;
    d = x.eld;
    return true;
  }
  double root(const Sample& a, const Sample& b) {
    ++s->counters_.root_refinements;
    bool ok = true;
    return newton_root([this](double t, double& v, double& d) { return fd(t, v, d); }, a.t, b.t, a.el - mask, a.eld,
                       b.el - mask, b.eld, 0.2 * kRootTolS, ok);
  }
  // Maximum of el between samples a and b with eld(a) > 0 > eld(b).
  bool peak(const Sample& a, const Sample& b, double& tm, double& em) {
    ++s->counters_.max_refinements;
    bool ok = true;
    tm = brent_root(
        [this](double t, double& v) {
          Sample x;
          if (!s->eval(sat, st, t, x)) {
            failed = true;
            return false;
          }
          v = x.eld;
          return true;
        },
        a.t, b.t, a.eld, b.eld, kMaxTolS, ok);
    if (!ok) return false;
    return el(tm, em);
  }
  void reset() {
    have1 = have2 = false;
    open = false;
  }
  void emit(double los, bool clipped) {
    w.los_s = los;
    w.los_clipped = clipped;
    double tm = best.t, em = best.el;
    // The maximum lies where eld changes sign next to the best sample.
    const Sample* lo = nullptr;
    const Sample* hi = nullptr;
    if (best.eld > 0.0 && !best_is_last && best_next.eld < 0.0) {
      lo = &best;
      hi = &best_next;
    } else if (best.eld < 0.0 && best_prev.t < best.t && best_prev.eld > 0.0) {
      lo = &best_prev;
      hi = &best;
    }
    if (lo != nullptr && hi->t - lo->t > 2.0 * kMaxTolS) {
      double t2 = 0, e2 = -10;
      if (peak(*lo, *hi, t2, e2) && e2 > em) {
        tm = t2;
        em = e2;
      }
    }
    w.max_el_time_s = tm;
    w.max_el_deg = em * kDegPerRad;
    if (!out->push(w)) dropped = true;
    open = false;
  }
  void start_window(double aos, bool clipped, const Sample& first, const Sample& prev) {
    open = true;
    w = Window{};
    w.sat = static_cast<std::uint16_t>(sat);
    w.station = static_cast<std::uint16_t>(st);
    w.aos_s = aos;
    w.aos_clipped = clipped;
    best = first;
    best_prev = prev;
    best_is_last = true;
  }
  // `span_start`: the first sample of the whole span (clipping).
  void feed(const Sample& x, bool at_span_start) {
    if (failed) return;
    if (!have1) {
      if (x.el >= mask) start_window(x.t, at_span_start, x, x);
      p1 = x;
      have1 = true;
      return;
    }
    const double fx = x.el - mask;
    if (open) {
      if (best_is_last) {
        best_next = x;
        best_is_last = false;
      }
      if (fx < 0.0) {
        const double los = root(p1, x);
        if (failed) return;
        emit(los, false);
      } else if (x.el > best.el) {
        best = x;
        best_prev = p1;
        best_is_last = true;
      }
    } else if (fx >= 0.0) {
      const double aos = root(p1, x);
      if (failed) return;
      start_window(aos, false, x, p1);
    } else if (have2 && p1.el >= p2.el && p1.el >= x.el && p1.lam <= lam_near) {
      // Sampled local maximum below the mask: a short window may hide between samples.
      const Sample* lo = nullptr;
      const Sample* hi = nullptr;
      if (p1.eld > 0.0 && x.eld < 0.0) {
        lo = &p1;
        hi = &x;
      } else if (p1.eld < 0.0 && p2.eld > 0.0) {
        lo = &p2;
        hi = &p1;
      }
      double tm = p1.t, em = p1.el;
      if (lo != nullptr && !peak(*lo, *hi, tm, em)) return;
      if (em >= mask) {
        Sample m;
        if (!s->eval(sat, st, tm, m)) {
          failed = true;
          return;
        }
        const double aos = root(p2, m);
        const double los = root(m, x);
        if (failed) return;
        start_window(aos, false, m, m);
        best_next = m;
        best_is_last = false;
        emit(los, false);
      }
    }
    p2 = p1;
    have2 = true;
    p1 = x;
  }
  void finish(bool at_span_stop) {
    if (failed || !open) return;
    emit(p1.t, at_span_stop);
  }
};

// ---------------------------------------------------------------------------
ScheduleStatus Scheduler::bind(const Constellation* c, const Station* stations, std::size_t n) {
  c_ = c;
  st_ = stations;
  nst_ = n;
  if (c == nullptr || c->size() == 0 || stations == nullptr || n == 0 || n > kMaxStations)
    return ScheduleStatus::kNoInput;
  for (std::size_t i = 0; i < c->size(); ++i) {
    const Sgp4& g = c->sat(i).sgp4;
    const double a = g.semi_major_axis_er() * Sgp4Constants::kRadiusKm;
    const double e = g.ecc();
    Bounds b;
    if (!g.deep_space()) {
      b.r_max_km = a * (1.0 + e) * 1.01 + 30.0;
      b.r_min_km = std::max(6000.0, a * (1.0 - e) * 0.99 - 30.0);
      b.out_of_plane_rad = 0.5 * kRadPerDeg;
    } else {
      b.r_max_km = a * (1.0 + e + 0.03) + 100.0;
      b.r_min_km = std::max(6000.0, a * (1.0 - e - 0.03) - 100.0);
      b.out_of_plane_rad = 1.5 * kRadPerDeg;
    }
    const double hmom = std::sqrt(Sgp4Constants::kMu * a * (1.0 - e * e));
    b.omega_max = 1.05 * hmom / (b.r_min_km * b.r_min_km) + kEarthRateRadS;
    const double period_s = 2.0 * kPi / g.mean_motion_rad_min() * 60.0;
    b.h_near_s = std::clamp(period_s / 100.0, 2.0, 600.0);
    b.sin_incl = std::sin(g.incl_rad());
    b.cos_incl = std::cos(g.incl_rad());
    b.sin_out_of_plane = std::sin(b.out_of_plane_rad);
    bounds_[i] = b;
  }
  return ScheduleStatus::kOk;
}

double Scheduler::lambda_limit(std::size_t sat, std::size_t st) const {
  const Station& s = st_[st];
  const double m = s.mask_deg * kRadPerDeg - s.vertical_deflection_rad - 0.02 * kRadPerDeg;
  const double x = s.radius_km * std::cos(m) / bounds_[sat].r_max_km;
  if (x >= 1.0) return 0.0;
  return std::acos(x) - m;
}

bool Scheduler::eval_state(std::size_t sat, double t, Vec3d& ecef, Vec3d& ve, Vec3d& r, Vec3d& v, Vec3d* h_ecef) {
  const Sgp4& g = c_->sat(sat).sgp4;
  ++counters_.propagations;
  const Sgp4Error e = g.propagate((t - g.epoch_unix_s()) / 60.0, r, v);
  if (e != Sgp4Error::kNone) {
    if (!sat_failed_[sat] && fault_.error == Sgp4Error::kNone) {
      fault_.sat = static_cast<std::uint16_t>(sat);
      fault_.t_s = t;
      fault_.error = e;
    }
    sat_failed_[sat] = true;
    return false;
  }
  // One GMST and one sincos serve position, velocity and the plane normal.
  const double g82 = gmst82(t), cg = std::cos(g82), sg = std::sin(g82);
  ecef = teme_to_ecef(r, cg, sg);
  ve = teme_to_ecef_velocity(v, ecef, cg, sg);
  // Re-check the pruning bounds on every state.
  const Bounds& b = bounds_[sat];
  const double rn = norm(r);
  const double w = norm(cross(r, v)) / (rn * rn);
  const double o = g.raan_rad() + g.raan_rate_rad_min() * (t - g.epoch_unix_s()) / 60.0;
  const Vec3d hm{b.sin_incl * std::sin(o), -b.sin_incl * std::cos(o), b.cos_incl};  // mean-plane normal, TEME
  // |asin(x)| > limit  <=>  |x| > sin(limit) (limit < 90 deg)
  const bool out_of_plane = std::fabs(dot(r, hm) / rn) > b.sin_out_of_plane;
  if (rn > b.r_max_km || rn < b.r_min_km || w > b.omega_max - kEarthRateRadS || out_of_plane)
    ++counters_.margin_violations;
  if (h_ecef != nullptr) *h_ecef = teme_to_ecef(hm, cg, sg);  // = plane_normal_ecef(sat, t)
  return true;
}

bool Scheduler::eval(std::size_t sat, std::size_t st, double t, Sample& s) {
  Vec3d ecef, ve, r, v, h;
  if (!eval_state(sat, t, ecef, ve, r, v, &h)) return false;
  const Station& k = st_[st];
  s.t = t;
  s.el = elevation_rad(k, ecef, ve, s.eld);
  const double rn = norm(ecef);
  s.lam = std::acos(std::clamp(dot(ecef, k.radial) / rn, -1.0, 1.0));
  // Angle along the satellite's mean plane (normal h) from the station's projection.
  const double sh = dot(k.radial, h), eh = dot(ecef, h) / rn;
  const Vec3d sp{k.radial.x - sh * h.x, k.radial.y - sh * h.y, k.radial.z - sh * h.z};
  const Vec3d ep{ecef.x / rn - eh * h.x, ecef.y / rn - eh * h.y, ecef.z / rn - eh * h.z};
  double du = std::atan2(dot(h, cross(sp, ep)), dot(sp, ep));
  if (du < 0.0) du += 2.0 * kPi;
  s.du = du;
  return true;
}

ScheduleStatus Scheduler::scan(double start, double stop, WindowList& out) {
  if (c_ == nullptr || nst_ == 0) return ScheduleStatus::kNoInput;
  if (!std::isfinite(start) || !std::isfinite(stop) || !(stop > start) || stop - start > kMaxSpanS)
    return ScheduleStatus::kBadSpan;
  out.clear();
  fault_ = {};
  std::fill(sat_failed_, sat_failed_ + kMaxSatellites, false);
  start_ = start;
  stop_ = stop;
  const std::size_t nsteps = static_cast<std::size_t>(std::ceil(stop - start));
  bool dropped = false;
  for (std::size_t i = 0; i < c_->size(); ++i) {
    Tracker tr[kMaxStations];
    for (std::size_t k = 0; k < nst_; ++k) {
      tr[k].s = this;
      tr[k].sat = i;
      tr[k].st = k;
      tr[k].mask = st_[k].mask_deg * kRadPerDeg;
      tr[k].lam_near = lambda_limit(i, k);
      tr[k].out = &out;
    }
    for (std::size_t n = 0; n <= nsteps && !sat_failed_[i]; ++n) {
      const double t = n == nsteps ? stop : start + static_cast<double>(n);
      Vec3d ecef, ve, r, v;
      if (!eval_state(i, t, ecef, ve, r, v)) break;
      const double rn = norm(ecef);
      for (std::size_t k = 0; k < nst_; ++k) {
        Sample s;
        s.t = t;
        s.el = elevation_rad(st_[k], ecef, ve, s.eld);
        s.lam = std::acos(std::clamp(dot(ecef, st_[k].radial) / rn, -1.0, 1.0));
        tr[k].feed(s, n == 0);
      }
    }
    for (std::size_t k = 0; k < nst_; ++k) {
      if (!sat_failed_[i]) tr[k].finish(true);
      dropped = dropped || tr[k].dropped;
    }
  }
  out.sort();
  if (dropped || out.overflow()) return ScheduleStatus::kCapacity;
  return fault_.error != Sgp4Error::kNone ? ScheduleStatus::kSgp4Error : ScheduleStatus::kOk;
}

void Scheduler::plane_normal_ecef(std::size_t sat, double t, Vec3d& h) const {
  const Sgp4& g = c_->sat(sat).sgp4;
  const double i = g.incl_rad();
  const double o = g.raan_rad() + g.raan_rate_rad_min() * (t - g.epoch_unix_s()) / 60.0;
  const double phi = o - gmst82(t);  // RAAN measured from the Greenwich meridian
  h = Vec3d{std::sin(i) * std::sin(phi), -std::sin(i) * std::cos(phi), std::cos(i)};
}

// Intervals of [a, b] in which |sin(angle(station, reference plane))| <= sin(B).
ScheduleStatus Scheduler::plane_intervals(std::size_t fam, std::size_t st, double a, double b) {
  const std::size_t ref = c_->family(fam).reference_sat;
  const double lim = lambda_limit(ref, st) + bounds_[ref].out_of_plane_rad;
  ref_off_[fam][st] = static_cast<std::uint32_t>(pool_n_);
  ref_cnt_[fam][st] = 0;
  auto push = [&](double x, double y) {
    if (pool_n_ >= kMaxIntervalPool) {
      pool_overflow_ = true;
      return;
    }
    pool_[pool_n_++] = Span{x, y};
    ++ref_cnt_[fam][st];
  };
  if (lim >= 0.5 * kPi) {  // the cone always reaches the plane
    push(a, b);
    return pool_overflow_ ? ScheduleStatus::kCapacity : ScheduleStatus::kOk;
  }
  const double slim = std::sin(lim);
  const double rate = kEarthRateRadS + std::fabs(c_->sat(ref).sgp4.raan_rate_rad_min()) / 60.0;
  const Vec3d& sr = st_[st].radial;
  auto g = [&](double t) {
    ++counters_.plane_evaluations;
    Vec3d h;
    plane_normal_ecef(ref, t, h);
    return std::fabs(dot(sr, h)) - slim;  // <= 0: plane visible
  };
  auto edge = [&](double lo, double hi, bool rising) {  // bisection to 1 s
    for (int k = 0; k < 40 && hi - lo > 1.0; ++k) {
      const double m = 0.5 * (lo + hi);
      if ((g(m) <= 0.0) == rising) hi = m;
      else lo = m;
    }
    return rising ? lo : hi;  // widen outward
  };
  constexpr double kInside = 60.0;
  double t = a, gt = g(a);
  bool in = gt <= 0.0;
  double open_t = a;
  while (t < b) {
    // |d(s.h)/dt| <= rate: outside, no entry before the cone distance is covered.
    const double dt = in ? kInside : std::max(gt / rate, 1.0);
    const double tn = std::min(b, t + dt);
    const double gn = g(tn);
    const bool inn = gn <= 0.0;
    if (inn && !in) open_t = edge(t, tn, true);
    if (!inn && in) push(open_t, edge(t, tn, false));
    t = tn;
    gt = gn;
    in = inn;
  }
  if (in) push(open_t, b);
  return pool_overflow_ ? ScheduleStatus::kCapacity : ScheduleStatus::kOk;
}

ScheduleStatus Scheduler::prepare_fast(double start, double stop) {
  if (c_ == nullptr || nst_ == 0) return ScheduleStatus::kNoInput;
  if (!std::isfinite(start) || !std::isfinite(stop) || !(stop > start) || stop - start > kMaxSpanS)
    return ScheduleStatus::kBadSpan;
  start_ = start;
  stop_ = stop;
  pool_n_ = 0;
  pool_overflow_ = false;
  fault_ = {};
  std::fill(sat_failed_, sat_failed_ + kMaxSatellites, false);
  for (std::size_t f = 0; f < c_->family_count(); ++f) {
    const std::size_t ref = c_->family(f).reference_sat;
    const double rel = kEarthRateRadS - c_->sat(ref).sgp4.raan_rate_rad_min() / 60.0;
    const double lead = c_->family(f).shifted ? 2.0 * kPi / rel + 60.0 : 0.0;
    for (std::size_t k = 0; k < nst_; ++k) {
      const ScheduleStatus s = plane_intervals(f, k, start - lead - 2.0, stop + 2.0);
      if (s != ScheduleStatus::kOk) return s;
    }
  }
  return ScheduleStatus::kOk;
}

ScheduleStatus Scheduler::fast_pair(std::size_t i, std::size_t k, WindowList& out) {
  return fast_pair(i, k, out, start_, stop_);
}

ScheduleStatus Scheduler::fast_pair(std::size_t i, std::size_t k, WindowList& out, double lo, double hi) {
  if (sat_failed_[i]) return ScheduleStatus::kSgp4Error;
  const double start = std::max(lo, start_), stop = std::min(hi, stop_);
  if (!(stop > start)) return ScheduleStatus::kOk;
  const SatelliteInfo& si = c_->sat(i);
  const std::size_t fam = si.family;
  const std::size_t ref = c_->family(fam).reference_sat;
  const double rel = kEarthRateRadS - c_->sat(ref).sgp4.raan_rate_rad_min() / 60.0;
  const double shift = si.raan_offset_rad / rel;
  // Shifted reference intervals, clipped to the span (they are sorted and disjoint).
  Span iv[512];
  std::size_t n = 0;
  for (std::uint32_t q = 0; q < ref_cnt_[fam][k]; ++q) {
    const Span& p = pool_[ref_off_[fam][k] + q];
    const double a = std::max(start, p.a + shift), b = std::min(stop, p.b + shift);
    if (b < a) continue;
    if (n > 0 && a <= iv[n - 1].b) {
      iv[n - 1].b = std::max(iv[n - 1].b, b);
      continue;
    }
    if (n >= 512) return ScheduleStatus::kCapacity;
    iv[n++] = Span{a, b};
  }
  const Bounds& bd = bounds_[i];
  const double lam_lim = lambda_limit(i, k);
  const double h = bd.h_near_s;
  // Period step. With du the in-plane angle from the station's projection
  // onto the satellite's mean plane to the satellite, lambda >= |du| up to the
  // out-of-plane margin (spherical triangle), so no visibility while du stays
  // in (lim_u, 2pi - lim_u). du' = in-plane rate of the satellite (inertial,
  // in [h_min/r_max^2, h_max/r_min^2], plus node drift) minus that of the
  // station's projection, which inside a plane interval (|beta| <= B) is at
  // most (earth rate + node rate) / cos B. When du' > 0 throughout, du only
  // grows: no pass before it wraps round to 2pi - lim_u.
  const Sgp4& g = si.sgp4;
  const double node_rate = std::fabs(g.raan_rate_rad_min()) / 60.0;
  const double a_km = g.semi_major_axis_er() * Sgp4Constants::kRadiusKm;
  const double h_min = 0.95 * std::sqrt(Sgp4Constants::kMu * a_km * (1.0 - g.ecc() * g.ecc()));
  const double plane_b = lambda_limit(ref, k) + bounds_[ref].out_of_plane_rad + kRadPerDeg;
  const double proj_rate = plane_b < 80.0 * kRadPerDeg ? (kEarthRateRadS + node_rate) / std::cos(plane_b) : 1e9;
  const double rate_min = h_min / (bd.r_max_km * bd.r_max_km) - node_rate - proj_rate;
  const double rate_max = (bd.omega_max - kEarthRateRadS) + node_rate + proj_rate;
  const double lim_u = lam_lim + 2.0 * bd.out_of_plane_rad + kRadPerDeg;
  const bool period_step = rate_min > 0.0 && lam_lim + bd.out_of_plane_rad < 0.5 * kPi - kRadPerDeg;
  Tracker tr;
  tr.s = this;
  tr.sat = i;
  tr.st = k;
  tr.mask = st_[k].mask_deg * kRadPerDeg;
  tr.lam_near = lam_lim + bd.omega_max * h;
  tr.out = &out;
  for (std::size_t q = 0; q < n; ++q) {
    double t = iv[q].a;
    const double b = iv[q].b;
    tr.reset();
    Sample s;
    if (!eval(i, k, t, s)) return ScheduleStatus::kSgp4Error;
    if (s.el >= tr.mask && t > start) {
      // Inside a window at an interval edge: the plane margin was too small.
      ++counters_.margin_violations;
      for (int back = 0; back < 100000 && s.el >= tr.mask && t > start; ++back) {
        t = std::max(start, t - h);
        if (!eval(i, k, t, s)) return ScheduleStatus::kSgp4Error;
      }
    }
    for (;;) {
      tr.feed(s, t <= start);
      if (tr.failed) return ScheduleStatus::kSgp4Error;
      if (t >= stop) {
        tr.finish(true);
        break;
      }
      if (t >= b && !tr.open) break;
      if (t >= b) ++counters_.margin_violations;  // window runs past the plane interval
      double dt = s.lam > lam_lim ? std::max((s.lam - lam_lim) / bd.omega_max, h) : h;
      if (period_step && s.du > lim_u && s.du < 2.0 * kPi - lim_u)
        dt = std::max(dt, (2.0 * kPi - lim_u - s.du) / rate_max);
      const double tn = t < b ? std::min(b, t + dt) : std::min(stop, t + h);
      t = tn;
      if (!eval(i, k, t, s)) return ScheduleStatus::kSgp4Error;
    }
    if (tr.dropped) return ScheduleStatus::kCapacity;
  }
  return ScheduleStatus::kOk;
}

ScheduleStatus Scheduler::fast(double start, double stop, WindowList& out) {
  const ScheduleStatus p = prepare_fast(start, stop);
  if (p != ScheduleStatus::kOk) return p;
  out.clear();
  ScheduleStatus worst = ScheduleStatus::kOk;
  for (std::size_t i = 0; i < c_->size(); ++i) {
    for (std::size_t k = 0; k < nst_; ++k) {
      const ScheduleStatus s = fast_pair(i, k, out);
      // Capacity overrides; otherwise the first error is kept.
      if (s == ScheduleStatus::kCapacity || (s != ScheduleStatus::kOk && worst == ScheduleStatus::kOk)) worst = s;
      if (s == ScheduleStatus::kSgp4Error) break;
    }
  }
  out.sort();
  if (out.overflow()) return ScheduleStatus::kCapacity;
  return worst;
}

// ---------------------------------------------------------------------------
namespace {
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}
}  // namespace

void format_iso8601_ms(double unix_s, char out[25]) {
  const long long ms = std::llround(unix_s * 1000.0);
  long long days = ms / 86400000LL;
  long long rem = ms % 86400000LL;
  if (rem < 0) {
    rem += 86400000LL;
    --days;
  }
  long z = static_cast<long>(days) + 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  long y = yoe + era * 400;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  const long d = doy - (153 * mp + 2) / 5 + 1;
  const long m = mp < 10 ? mp + 3 : mp - 9;
  if (m <= 2) ++y;
  const int hh = static_cast<int>(rem / 3600000), mi = static_cast<int>(rem / 60000 % 60);
  const int ss = static_cast<int>(rem / 1000 % 60), mss = static_cast<int>(rem % 1000);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", static_cast<int>(y % 10000),
                static_cast<int>(m), static_cast<int>(d), hh, mi, ss, mss);
  std::memcpy(out, buf, 24);
  out[24] = '\0';
}

bool parse_iso8601(const char* s, double& unix_s) {
  if (s == nullptr) return false;
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double sec = 0.0;
  const std::size_t n = std::strlen(s);
  if (n < 16 || n > 40) return false;
  auto digits = [&](std::size_t at, std::size_t cnt, int& v) {
    v = 0;
    for (std::size_t k = 0; k < cnt; ++k) {
      if (at + k >= n || s[at + k] < '0' || s[at + k] > '9') return false;
      v = v * 10 + (s[at + k] - '0');
    }
    return true;
  };
  if (!digits(0, 4, y) || s[4] != '-' || !digits(5, 2, mo) || s[7] != '-' || !digits(8, 2, d) ||
      (s[10] != 'T' && s[10] != ' ') || !digits(11, 2, h) || s[13] != ':' || !digits(14, 2, mi))
    return false;
  std::size_t p = 16;
  if (p < n && s[p] == ':') {
    int si = 0;
    if (!digits(p + 1, 2, si)) return false;
    sec = si;
    p += 3;
    if (p < n && s[p] == '.') {
      ++p;
      double scale = 0.1;
      std::size_t k = 0;
      while (p < n && s[p] >= '0' && s[p] <= '9' && k < 9) {
        sec += (s[p] - '0') * scale;
        scale *= 0.1;
        ++p;
        ++k;
      }
      if (k == 0) return false;
    }
  }
  if (p < n && s[p] == 'Z') ++p;
  if (p != n) return false;
  static const int mdays[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (y < 1957 || y > 2056 || mo < 1 || mo > 12 || d < 1 || d > mdays[mo - 1] || (mo == 2 && d == 29 && !leap) ||
      h > 23 || mi > 59 || sec >= 60.0)
    return false;
  unix_s = static_cast<double>(days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d))) * 86400.0 +
           h * 3600.0 + mi * 60.0 + sec;
  return true;
}

}  // namespace bins::visibility
