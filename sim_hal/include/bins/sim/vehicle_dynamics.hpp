#pragma once
// Truth vehicle motion of the sim ([sim.dynamics], params.hpp): the true body
// rate, instrument axes (x roll, y yaw, z pitch as in the paper), versus time
// from lift-off, as
//
//   programme part (steps, dispersed steps or a gravity turn, with staging ramps)
//   + mode parts   (noise-driven lightly damped second-order oscillations)
//   + event parts  (separation tip-offs, gusts, roll programme)
//
// on one per-run Timeline (staging and fairing times). start_run() draws every
// parameter of the run from (seed, run), each part from its own stream (so the
// parts of `combined` are the same draws as the single-effect models of the
// same seed, up to the jittered timeline); rate_dps() is then called once per
// sample in time order. Deterministic and platform-independent like
// GyroModel; fixed size, no heap after construction. Ranges and their sources:
// the k* constants below and sim_hal/README.md ([E] = an estimate, an
// assumption rather than a sourced figure).
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>

#include "bins/config/params.hpp"
#include "bins/core/types.hpp"
#include "bins/estimation/flight_program.hpp"

namespace bins::sim {

struct Range {
  double lo, hi;
};

namespace dyn {
// Programme (vehicle-motion-references.md, "Parameter ranges" and P1, P2)
inline constexpr Range kStagingRampS{1.0, 5.0};           // P1/P2 [E]
inline constexpr Range kVerticalRiseS{8.0, 20.0};         // Ariane 5 ~13 s, Apollo 8 T+14 s (S3, S12)
inline constexpr Range kKickRateDps{0.5, 1.5};            // P2 [E]; chosen in this range by a shooting on
                                                          // kStage1EndGammaDeg (a guidance choice), held if needed
inline constexpr Range kKickRampS{5.0, 10.0};             // P2; 0.05-0.3 deg/s^2 ("0.1-0.3 at the kick" [E])
inline constexpr double kKickMaxHoldS = 40.0;             // [E] bound of the shooting's hold of the largest kick
inline constexpr Range kKickBlendS{2.0, 5.0};             // [E] kick -> gravity-turn rate, time constant
inline constexpr Range kLiftoffThrustToWeight{1.3, 1.6};  // [E]
inline constexpr Range kStage1MassRatio{2.5, 3.5};        // [E] (3.6-5.2 g at burnout)
inline constexpr Range kGravityTurnScale{0.85, 1.15};     // P2: q = -g cos(gamma)/V x (1 +- 0.15)
inline constexpr Range kStage1EndGammaDeg{20.0, 35.0};    // [E] flight-path angle at first staging (shooting target)
inline constexpr Range kUpperStageScale{0.85, 1.15};      // P2 (x (1 +- 0.15))
inline constexpr Range kUpperStageDecay{0.2, 0.5};        // P2 "stage 2: -0.05...-0.25, decaying": the stage
                                                          // mean x (1 + r) at its start, x (1 - r) at its end [E]
// Modes (P3; slosh S8, S9; bending S10, S11)
inline constexpr Range kControlHz{0.1, 0.4};
inline constexpr Range kControlRmsDps{0.02, 0.2};  // [E]
inline constexpr Range kControlZeta{0.005, 0.05};  // P3
inline constexpr Range kSloshHz{0.5, 0.8};         // start of each stage; x (1 + drift) by its end <= 1.2 Hz
inline constexpr Range kSloshDrift{0.2, 0.5};      // P3 "drifting up 20-50 %"
inline constexpr Range kSloshRmsDps{0.01, 0.1};    // P3
inline constexpr Range kSloshZeta{0.0005, 0.01};   // S9 0.05 % (smooth) to ~1 % (baffled, [E])
inline constexpr Range kBendingHz{1.5, 8.0};  // issue; S10/S11 (0.8-3 Hz large vehicles [E], 8-13 Hz sounding rocket)
inline constexpr Range kBendingRmsDps{0.005, 0.05};  // P3
inline constexpr Range kBendingZeta{0.005, 0.05};    // P3
// Events (P4, P5, P6)
inline constexpr Range kTipOffPitchYawDps{0.2, 2.0};          // P4 [E]
inline constexpr Range kTipOffRollDps{0.5, 3.0};              // P4 [E]
inline constexpr Range kRecaptureS{1.0, 5.0};                 // P4 [E]: decays to 5 % (tau = recapture / 3)
inline constexpr double kTipOffOscillationProbability = 0.5;  // "some as damped oscillations" [E]
inline constexpr Range kTipOffOscillationHz{0.2, 0.5};        // P4
inline constexpr Range kFairingAfterStagingS{30.0, 65.0};  // Ariane 5 +53 s, Zenit +32 s, Falcon 9 ~+61 s (S3, S4, S13)
inline constexpr Range kFairingKickDps{0.05, 0.3};         // P4
inline constexpr Range kGustPeakDps{0.1, 0.5};             // P5 [E]
inline constexpr Range kGustLengthS{2.0, 10.0};            // P5 [E]
inline constexpr Range kGustWindowS{50.0, 90.0};           // P5; Ariane 5 max-Q 69 s (S3)
inline constexpr Range kRollRateDps{1.0, 5.0};             // P6 [E] (Saturn V 18 deg, Ares I-X 90 deg: S6, S7)
inline constexpr Range kRollLengthS{5.0, 20.0};            // P6 [E]
inline constexpr Range kRollStartS{8.0, 20.0};             // during the vertical rise (S3, S12) [E]
inline constexpr Range kRollAccelDps2{1.0, 2.0};           // ramps at 1-2 deg/s^2 (floors table, P6) [E]
}  // namespace dyn

// Event times of one run, in flight time (s from lift-off).
struct Timeline {
  std::array<double, FlightProgram::kMaxStages> stage_start_s{};  // [0] = 0: lift-off
  std::size_t num_stages = 0;
  double end_s = 0.0;
  double fairing_s = -1.0;  // < 0: no fairing event
  int stage_at(double t) const;
  double stage_end_s(std::size_t i) const { return i + 1 < num_stages ? stage_start_s[i + 1] : end_s; }
};

// Programme part: per stage and axis a linear law a + b u (u = 0 at the stage
// start, 1 at its end), entered through a linear ramp of ramp_s from the value
// the previous law had at the staging (ramp 0: a step, as the paper's); the
// gravity turn replaces stage 1's pitch law by a tabulated point-mass turn.
class ProgrammePart {
 public:
  struct GravityTurn {  // drawn parameters, for tests and reports
    double vertical_s = 0, kick_rate_dps = 0, kick_ramp_s = 0, kick_hold_s = 0, blend_s = 0;
    double thrust_to_weight = 0, mass_ratio = 0, scale = 0, target_gamma_deg = 0, end_gamma_deg = 0;
  };
  void set_steps(const FlightProgram& p, const Timeline& tl);
  void set_dispersed(const FlightProgram& p, const Timeline& tl, const SimDynamicsParams& d, std::mt19937_64& rng);
  void set_gravity_turn(const FlightProgram& p, const Timeline& tl, std::mt19937_64& rng);
  Vec3 rate_dps(double t) const;
  const GravityTurn& gravity_turn() const { return gt_; }
  double ramp_s(std::size_t stage) const { return st_[stage].ramp_s; }

 private:
  struct StageLaw {
    Vec3 a = Vec3::Zero(), b = Vec3::Zero();
    double ramp_s = 0.0;
  };
  static constexpr std::size_t kTable = 2048;
  Vec3 law(std::size_t i, double t) const;
  double turn_integrate(double hold_s, bool fill);
  const Timeline* tl_ = nullptr;
  std::array<StageLaw, FlightProgram::kMaxStages> st_{};
  bool turn_ = false;
  GravityTurn gt_{};
  std::array<double, kTable> q_{};  // stage-1 pitch rate at t = k h
  double h_ = 0.1;
  std::size_t nq_ = 0;
};

// Narrow-band modes: x'' + 2 zeta w x' + w^2 x = white noise, the rate being
// x. Exact discretisation for any dt: (x, x') advances by the closed-form
// transition matrix, the noise covariance is P - Phi P Phi^T with P the
// stationary covariance diag(rms^2, w^2 rms^2), so x keeps the drawn RMS;
// a slosh mode's w drifts with the stage (coefficients recomputed per sample).
class ModesPart {
 public:
  enum Kind : std::uint8_t { kControl = 0, kSlosh = 1, kBending = 2 };
  struct Mode {
    Kind kind = kControl;
    int axis = 0;
    double rms_dps = 0, f_hz = 0, zeta = 0, drift = 0;  // drift: slosh only
    double x = 0, v = 0;                                // state: rate (deg/s), its derivative
    double dt = -1, f_cached = -1;                      // the coefficients below are for (dt, f)
    double p11 = 0, p12 = 0, p21 = 0, p22 = 0, l11 = 0, l21 = 0, l22 = 0;
  };
  static constexpr std::size_t kNum = 7;  // control x y z, slosh y z, bending y z
  void start(const Timeline& tl, std::mt19937_64& rng);
  Vec3 step(double t, double dt, std::mt19937_64& rng);
  const std::array<Mode, kNum>& modes() const { return m_; }
  double frequency_hz(const Mode& m, double t) const;
  // Sets m's transition (p..) and noise Cholesky factor (l..) for (f_hz, dt).
  static void discretise(Mode& m, double f_hz, double dt);

 private:
  const Timeline* tl_ = nullptr;
  std::array<Mode, kNum> m_{};
};

// Event parts: deterministic functions of flight time once drawn.
class EventsPart {
 public:
  struct TipOff {  // per axis: A e^(-dt/tau) [cos(2 pi f dt)] from t0 on
    double t0 = 0;
    Vec3 amp_dps = Vec3::Zero(), tau_s = Vec3::Ones(), f_hz = Vec3::Zero();  // f 0: pure decay
  };
  struct Gust {  // (A/2)(1 - cos(2 pi (t - t0)/len)) on t0..t0+len
    int axis = 2;
    double t0 = 0, len_s = 1, peak_dps = 0;
  };
  struct Roll {  // trapezoid on x: ramp up, hold, ramp down
    double t0 = 0, len_s = 0, ramp_s = 0, rate_dps = 0;
  };
  static constexpr std::size_t kMaxTipOffs = FlightProgram::kMaxStages;  // stagings + fairing
  static constexpr std::size_t kNumGusts = 2;                            // pitch and yaw
  void clear() {
    num_tipoffs_ = 0;
    num_gusts_ = 0;
    roll_on_ = false;
  }
  void draw_separations(const Timeline& tl, std::mt19937_64& rng);
  void draw_gusts(std::mt19937_64& rng);
  void draw_roll(std::mt19937_64& rng);
  Vec3 rate_dps(double t) const;
  std::size_t num_tipoffs() const { return num_tipoffs_; }
  const TipOff& tipoff(std::size_t i) const { return tip_[i]; }
  std::size_t num_gusts() const { return num_gusts_; }
  const Gust& gust(std::size_t i) const { return gust_[i]; }
  bool has_roll() const { return roll_on_; }
  const Roll& roll() const { return roll_; }

 private:
  std::array<TipOff, kMaxTipOffs> tip_{};
  std::size_t num_tipoffs_ = 0;
  std::array<Gust, kNumGusts> gust_{};
  std::size_t num_gusts_ = 0;
  Roll roll_{};
  bool roll_on_ = false;
};

class VehicleDynamics {
 public:
  VehicleDynamics(const SimDynamicsParams& d, const FlightProgram& program);
  void start_run(std::uint64_t seed, std::uint32_t run);
  // True rate at flight time t >= 0 (non-decreasing between calls).
  Vec3 rate_dps(double flight_time_s);

  DynamicsModel model() const { return d_.model; }
  const Timeline& timeline() const { return tl_; }
  const ProgrammePart& programme() const { return prog_; }
  const ModesPart& modes() const { return modes_; }
  const EventsPart& events() const { return events_; }
  bool has_modes() const;

 private:
  SimDynamicsParams d_;
  FlightProgram program_;
  Timeline tl_{};
  ProgrammePart prog_{};
  ModesPart modes_{};
  EventsPart events_{};
  std::mt19937_64 mode_rng_;
  double last_t_ = 0.0;
};

}  // namespace bins::sim
