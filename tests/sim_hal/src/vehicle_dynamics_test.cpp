// Vehicle-motion models ([sim.dynamics]): determinism, and each profile's
// drawn parameters and resulting truth within the ranges of
// sim_hal/README.md (the numbers below are the documented ranges, not the
// code's constants, so a wrong constant fails here). Cost: ~0.5 s (about 60 whole
// flights of truth at 25 Hz).
#include "bins/sim/vehicle_dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bins/sim/gyro_model.hpp"
#include "support/sample_period.hpp"

namespace bins::sim {
namespace {

using test_consts::kT;
constexpr double kEnd = 1029.0;

SimDynamicsParams model(DynamicsModel m) {
  SimDynamicsParams d;
  d.model = m;
  return d;
}

// Truth minus the [program] rate at t = k T, k = 0 .. end.
std::vector<Vec3> deviation(VehicleDynamics& v) {
  const FlightProgram p = FlightProgram::paper2012();
  std::vector<Vec3> out;
  for (int k = 0; k * kT <= kEnd; ++k) {
    const double t = k * kT;
    out.push_back(v.rate_dps(t) - p.nominal_rate_dps(t));
  }
  return out;
}

std::vector<Vec3> flight(DynamicsModel m, std::uint64_t seed, std::uint32_t run) {
  VehicleDynamics v(model(m), FlightProgram::paper2012());
  v.start_run(seed, run);
  return deviation(v);
}

TEST(VehicleDynamics, SameSeedSameBitsEveryModelDifferentRunDiffers) {
  for (std::size_t i = 1; i < kDynamicsModelNames.size(); ++i) {
    const auto m = static_cast<DynamicsModel>(i);
    const std::vector<Vec3> a = flight(m, 11, 2), b = flight(m, 11, 2), c = flight(m, 11, 3);
    ASSERT_EQ(a.size(), b.size());
    bool same = true, differs = false;
    for (std::size_t k = 0; k < a.size(); ++k) {
      same = same && a[k] == b[k];
      differs = differs || a[k] != c[k];
    }
    EXPECT_TRUE(same) << kDynamicsModelNames[i];
    EXPECT_TRUE(differs) << kDynamicsModelNames[i];
  }
}

TEST(VehicleDynamics, PaperIsTheProgramExactly) {
  for (const Vec3& d : flight(DynamicsModel::kPaper, 1, 0)) EXPECT_EQ(d, Vec3::Zero());
}

TEST(VehicleDynamics, DispersedOffsetsJitterAndRamps) {
  const FlightProgram p = FlightProgram::paper2012();
  double sum2_xy = 0.0;
  int n_xy = 0;
  for (std::uint32_t run = 0; run < 40; ++run) {
    VehicleDynamics v(model(DynamicsModel::kDispersed), p);
    v.start_run(5, run);
    const Timeline& tl = v.timeline();
    for (std::size_t i = 1; i < 3; ++i) {
      EXPECT_LE(std::abs(tl.stage_start_s[i] - p.stages[i].start_s), 3.0);  // staging +-3 s
      EXPECT_GE(v.programme().ramp_s(i), 1.0);
      EXPECT_LE(v.programme().ramp_s(i), 5.0);
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const double mid = 0.5 * (tl.stage_start_s[i] + tl.stage_end_s(i));
      const Vec3 off = v.programme().rate_dps(mid) - p.stages[i].rate_dps;
      EXPECT_LE(std::abs(off.z()), 0.3 * std::abs(p.stages[i].rate_dps.z()) + 3 * 0.05 + 1e-12);
      for (int a = 0; a < 2; ++a, ++n_xy) sum2_xy += off[a] * off[a];  // zero nominal: N(0, 0.05)
    }
    // Inside a ramp the rate lies between the two stage values.
    const double t = tl.stage_start_s[1] + 0.5 * v.programme().ramp_s(1);
    const double lo = v.programme().rate_dps(tl.stage_start_s[1] - 1e-6).z();
    const double hi = v.programme().rate_dps(tl.stage_start_s[1] + v.programme().ramp_s(1) + 1e-6).z();
    EXPECT_NEAR(v.programme().rate_dps(t).z(), 0.5 * (lo + hi), 0.05 * std::abs(hi - lo) + 1e-3);
  }
  EXPECT_NEAR(std::sqrt(sum2_xy / n_xy), 0.05 * 0.986, 0.012);  // truncated normal, 240 draws
}

TEST(VehicleDynamics, GravityTurnRiseKickTurnAndUpperStages) {
  for (std::uint32_t run = 0; run < 12; ++run) {
    VehicleDynamics v(model(DynamicsModel::kGravityTurn), FlightProgram::paper2012());
    v.start_run(3, run);
    const ProgrammePart::GravityTurn& g = v.programme().gravity_turn();
    EXPECT_GE(g.vertical_s, 8.0);
    EXPECT_LE(g.vertical_s, 20.0);
    EXPECT_GE(-g.kick_rate_dps, 0.5);
    EXPECT_LE(-g.kick_rate_dps, 1.5);
    EXPECT_GE(g.kick_ramp_s, 5.0);
    EXPECT_LE(g.kick_ramp_s, 10.0);
    const Timeline& tl = v.timeline();
    double prev = 0.0, max_dq = 0.0, sum_60_100 = 0.0;
    int n_60_100 = 0;
    for (double t = 0.0; t < tl.stage_start_s[1]; t += kT) {
      const double q = v.rate_dps(t).z();
      if (t < g.vertical_s - 0.1) {  // the turn is tabulated every 0.1 s
        EXPECT_EQ(q, 0.0) << "vertical rise";
      }
      EXPECT_LE(q, 1e-12) << "pitch-over only";
      EXPECT_GE(q, g.kick_rate_dps - 1e-9) << "never steeper than the kick";
      if (t > 0.0) max_dq = std::max(max_dq, std::abs(q - prev) / kT);
      if (t >= 60.0 && t <= 100.0) {
        sum_60_100 += q;
        ++n_60_100;
      }
      prev = q;
    }
    EXPECT_LE(max_dq, 0.31) << "smooth: at most the kick's 0.3 deg/s^2";
    EXPECT_LT(sum_60_100 / n_60_100, -0.2) << "Falcon 9 ~-0.6 deg/s at 60-100 s (refs S5)";
    EXPECT_GT(sum_60_100 / n_60_100, -1.0);
    EXPECT_NEAR(g.end_gamma_deg, g.target_gamma_deg, 0.5) << "the shooting reached its target";
    // Stage 2 decays in magnitude inside -0.05...-0.25 (refs P2), stage 3 varies about +0.1.
    const double s2a = v.rate_dps(tl.stage_start_s[1] + 6.0).z(), s2b = v.rate_dps(tl.end_s - 700.0).z();
    EXPECT_LT(s2a, s2b);
    EXPECT_LE(s2a, -0.05);
    EXPECT_GE(s2a, -0.25);
    EXPECT_GT(v.rate_dps(tl.stage_start_s[2] + 6.0).z(), 0.05);
  }
}

// Sample RMS and zero-crossing frequency of the deviation, ensemble over runs.
TEST(VehicleDynamics, OscillationModesHaveTheirRmsAndFrequency) {
  double ms_seen[3] = {0, 0, 0}, ms_drawn[3] = {0, 0, 0}, f_ratio_worst = 0.0;
  const int runs = 10;
  for (std::uint32_t run = 0; run < runs; ++run) {
    VehicleDynamics v(model(DynamicsModel::kOscillation), FlightProgram::paper2012());
    v.start_run(9, run);
    const std::vector<Vec3> d = deviation(v);
    int crossings = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      for (int a = 0; a < 3; ++a) ms_seen[a] += d[k][a] * d[k][a] / static_cast<double>(d.size());
      if (k > 0 && (d[k].x() > 0.0) != (d[k - 1].x() > 0.0)) ++crossings;
    }
    for (const ModesPart::Mode& m : v.modes().modes()) {
      ms_drawn[m.axis] += m.rms_dps * m.rms_dps;
      if (m.kind == ModesPart::kControl) {
        EXPECT_GE(m.f_hz, 0.1);
        EXPECT_LE(m.f_hz, 0.4);
        EXPECT_GE(m.rms_dps, 0.02);
        EXPECT_LE(m.rms_dps, 0.2);
        if (m.axis == 0) {  // x has the control mode alone: 2 crossings per cycle
          f_ratio_worst = std::max(f_ratio_worst, std::abs(crossings / (2.0 * kEnd) / m.f_hz - 1.0));
        }
      } else if (m.kind == ModesPart::kSlosh) {
        const Timeline& tl = v.timeline();
        EXPECT_GE(v.modes().frequency_hz(m, 1.0), 0.5);
        EXPECT_LE(v.modes().frequency_hz(m, tl.stage_end_s(0) - 1e-3), 1.2);
        EXPECT_GT(v.modes().frequency_hz(m, tl.stage_end_s(0) - 1e-3), 1.19 * v.modes().frequency_hz(m, 1.0))
            << "drifts up 20-50 % as the tanks drain";
        EXPECT_GE(m.rms_dps, 0.01);
        EXPECT_LE(m.rms_dps, 0.1);
      } else {
        EXPECT_GE(m.f_hz, 1.5);
        EXPECT_LE(m.f_hz, 8.0);
        EXPECT_GE(m.rms_dps, 0.005);
        EXPECT_LE(m.rms_dps, 0.05);
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(ms_seen[a] / ms_drawn[a], 1.0, 0.2) << "axis " << a << ": mean square as drawn";
  }
  EXPECT_LT(f_ratio_worst, 0.1) << "x oscillates at its drawn control frequency";
}

TEST(VehicleDynamics, SeparationTipOffsAndRecapture) {
  for (std::uint32_t run = 0; run < 12; ++run) {
    VehicleDynamics v(model(DynamicsModel::kSeparation), FlightProgram::paper2012());
    v.start_run(4, run);
    const EventsPart& ev = v.events();
    ASSERT_EQ(ev.num_tipoffs(), 3u) << "two stagings and the fairing";
    const Timeline& tl = v.timeline();
    EXPECT_GE(tl.fairing_s - 110.0, 30.0);
    EXPECT_LE(tl.fairing_s - 110.0, 65.0);
    const FlightProgram p = FlightProgram::paper2012();
    for (std::size_t i = 0; i < 3; ++i) {
      const EventsPart::TipOff& e = ev.tipoff(i);
      const bool fairing = i == 2;
      // The rate right after the event minus the nominal: the tip-off itself.
      const Vec3 jump =
          v.rate_dps(e.t0) - p.nominal_rate_dps(e.t0) - (v.rate_dps(e.t0 - 1e-9) - p.nominal_rate_dps(e.t0 - 1e-9));
      for (int a = 0; a < 3; ++a) {
        const double lo = fairing ? 0.05 : a == 0 ? 0.5 : 0.2, hi = fairing ? 0.3 : a == 0 ? 3.0 : 2.0;
        EXPECT_GE(std::abs(jump[a]), lo - 1e-9);
        EXPECT_LE(std::abs(jump[a]), hi + 0.01);
        EXPECT_GE(3.0 * e.tau_s[a], 1.0);
        EXPECT_LE(3.0 * e.tau_s[a], 5.0);
        // Recaptured: within 5 % of the tip-off once its recapture time has passed.
        const double t_r = e.t0 + 3.0 * e.tau_s[a];
        EXPECT_LE(std::abs(v.rate_dps(t_r + 1e-6)[a] - p.nominal_rate_dps(t_r)[a]),
                  0.05 * std::abs(e.amp_dps[a]) + 1e-9);
      }
    }
  }
}

TEST(VehicleDynamics, GustsAreOneCosineBumpsInsideMaxQWindow) {
  for (std::uint32_t run = 0; run < 20; ++run) {
    const std::vector<Vec3> d = flight(DynamicsModel::kGust, 6, run);
    for (int a = 1; a < 3; ++a) {
      double first = -1, last = -1, peak = 0;
      for (std::size_t k = 0; k < d.size(); ++k) {
        if (std::abs(d[k][a]) > 1e-12) {
          if (first < 0) first = static_cast<double>(k) * kT;
          last = static_cast<double>(k) * kT;
          peak = std::max(peak, std::abs(d[k][a]));
        }
      }
      EXPECT_GE(first, 50.0);
      EXPECT_LE(last, 90.0);
      EXPECT_GE(last - first, 2.0 - 2 * kT);
      EXPECT_LE(last - first, 10.0);
      EXPECT_GE(peak, 0.1 * 0.98);
      EXPECT_LE(peak, 0.5);
    }
    for (const Vec3& v : d) EXPECT_EQ(v.x(), 0.0) << "no gust in roll";
  }
}

TEST(VehicleDynamics, RollProgrammeIsATrapezoidEarlyInStageOne) {
  for (std::uint32_t run = 0; run < 20; ++run) {
    const std::vector<Vec3> d = flight(DynamicsModel::kRollProgramme, 8, run);
    double first = -1, last = -1, peak = 0;
    int at_peak = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (std::abs(d[k].x()) > 1e-12) {
        if (first < 0) first = static_cast<double>(k) * kT;
        last = static_cast<double>(k) * kT;
        peak = std::max(peak, std::abs(d[k].x()));
      }
      EXPECT_EQ(d[k].y(), 0.0);
      EXPECT_EQ(d[k].z(), 0.0);
    }
    for (const Vec3& v : d) at_peak += std::abs(std::abs(v.x()) - peak) < 1e-12;
    EXPECT_GE(first, 8.0);
    EXPECT_LE(last, 40.0);
    EXPECT_GE(last - first, 5.0 - 2 * kT);
    EXPECT_LE(last - first, 20.0);
    EXPECT_GE(peak, 1.0);
    EXPECT_LE(peak, 5.0);
    EXPECT_GT(at_peak, 1) << "a flat top, not a spike";
  }
}

TEST(VehicleDynamics, CombinedHasEveryPartWithTheSingleModelsDraws) {
  VehicleDynamics c(model(DynamicsModel::kCombined), FlightProgram::paper2012());
  VehicleDynamics r(model(DynamicsModel::kRollProgramme), FlightProgram::paper2012());
  VehicleDynamics s(model(DynamicsModel::kSeparation), FlightProgram::paper2012());
  VehicleDynamics o(model(DynamicsModel::kOscillation), FlightProgram::paper2012());
  VehicleDynamics g(model(DynamicsModel::kGravityTurn), FlightProgram::paper2012());
  for (VehicleDynamics* v : {&c, &r, &s, &o, &g}) v->start_run(2, 7);
  EXPECT_EQ(c.events().roll().rate_dps, r.events().roll().rate_dps);
  EXPECT_EQ(c.events().tipoff(0).amp_dps, s.events().tipoff(0).amp_dps);
  EXPECT_EQ(c.modes().modes()[3].f_hz, o.modes().modes()[3].f_hz);
  EXPECT_EQ(c.programme().gravity_turn().kick_rate_dps, g.programme().gravity_turn().kick_rate_dps);
  EXPECT_EQ(c.events().num_gusts(), 2u);
  EXPECT_EQ(c.timeline().stage_start_s[1], g.timeline().stage_start_s[1]) << "one jittered timeline";
}

TEST(VehicleDynamics, ModeDiscretisationIsExactForAnyStep) {
  // Four steps of 0.01 s are one step of 0.04 s (the transition is the exact
  // matrix exponential), and the step noise keeps the stationary covariance
  // diag(rms^2, w^2 rms^2): P = Phi P Phi^T + L L^T.
  ModesPart::Mode a, b;
  a.rms_dps = b.rms_dps = 0.1;
  a.zeta = b.zeta = 0.02;
  ModesPart::discretise(a, 0.9, 0.01);
  ModesPart::discretise(b, 0.9, 0.04);
  Eigen::Matrix2d pa, pb;
  pa << a.p11, a.p12, a.p21, a.p22;
  pb << b.p11, b.p12, b.p21, b.p22;
  EXPECT_LT((pa * pa * pa * pa - pb).norm(), 1e-12);
  for (const ModesPart::Mode* m : {&a, &b}) {
    Eigen::Matrix2d phi, l, p0;
    phi << m->p11, m->p12, m->p21, m->p22;
    l << m->l11, 0.0, m->l21, m->l22;
    const double w = 2.0 * 3.14159265358979323846 * 0.9;
    p0 << 0.01, 0.0, 0.0, w * w * 0.01;
    EXPECT_LT((phi * p0 * phi.transpose() + l * l.transpose() - p0).norm(), 1e-12 * p0.norm());
  }
}

}  // namespace
}  // namespace bins::sim
