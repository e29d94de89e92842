#pragma once
// All run-time parameters of the firmware in one struct, loaded once at init
// from a TOML file (see config_loader.hpp and firmware/config/default.toml).
// Units are in the names; ranges are checked at load. Module-specific blocks
// live in their module's header so each module owns its parameters.
#include <array>
#include <cstdint>
#include <string_view>

#include "bins/core/types.hpp"
#include "bins/estimation/filter_params.hpp"
#include "bins/estimation/flight_program.hpp"
#include "bins/hal/gpio_params.hpp"
#include "bins/protocol/can_params.hpp"
#include "bins/visibility/flag_source.hpp"

namespace bins {

struct ExecutiveParams {
  double period_s = 0.04;                  // loop period (25 Hz)
  std::uint32_t max_samples_per_tick = 8;  // bound on the per-tick drain
  std::uint32_t max_commands_per_tick = 4;
  std::uint32_t silence_limit_samples = 5;  // missed samples -> DEGRADED
  std::uint32_t reject_limit_samples = 10;  // consecutive rejections -> DEGRADED
  std::uint32_t recover_good_samples = 3;   // good samples to leave DEGRADED
  double max_abs_rate_dps = 300.0;          // samples beyond this are invalid (sensor range)
  double liftoff_time_s = -1.0;             // >= 0: time-based lift-off trigger (from start)
  bool liftoff_from_discrete = true;        // lift-off discrete input is honoured
  bool liftoff_from_command = true;         // lift-off CAN command is honoured
  double warn_interval_s = 1.0;             // throttle: at most one warning per class per interval
  // Phase lock of the tick grid to the sensor (executive/phase_lock.hpp), used
  // when the gyro input is wired with a SampleWait.
  bool phase_lock = true;
  double phase_margin_s = -0.001;  // target deadline relative to the sample (-: before it)
  double sample_wait_s = 0.015;    // capture window after the deadline (< period_s)
  double phase_gain = 0.3;         // tracking gain (acquisition takes the first error whole)
  // A restart record whose lift-off is older than this is ignored (a flight
  // long over, e.g. a bench run earlier in the same boot).
  double restart_max_age_s = 3600.0;
  bool operator==(const ExecutiveParams&) const = default;
};

// Truth vehicle motion of the sim ([sim.dynamics]). `paper` flies the
// [program] table exactly (the paper's truth); the others depart from it as a
// real vehicle does, each run drawing its parameters from the seed within the
// ranges of sim_hal/README.md (sources there). The firmware still knows only
// [program]: the deviation is what its filters are judged on.
enum class DynamicsModel : std::uint8_t {
  kPaper = 0,          // Table 1 steps (the reproduction)
  kDispersed = 1,      // per-stage, per-axis offsets, jittered staging, staging ramps
  kGravityTurn = 2,    // vertical rise, pitch-over kick, gravity turn, varying upper stages
  kOscillation = 3,    // control limit cycle, propellant slosh, first bending mode
  kSeparation = 4,     // tip-off rates at staging, fairing-jettison kick
  kGust = 5,           // 1-cosine rate bumps around max-Q
  kRollProgramme = 6,  // roll trapezoid early in stage 1
  kCombined = 7,       // gravity-turn + oscillation + separation + gust + roll-programme
};
inline constexpr std::array<std::string_view, 8> kDynamicsModelNames{
    "paper", "dispersed", "gravity-turn", "oscillation", "separation", "gust", "roll-programme", "combined"};
inline const char* to_string(DynamicsModel m) { return kDynamicsModelNames[static_cast<std::size_t>(m)].data(); }

struct SimDynamicsParams {
  DynamicsModel model = DynamicsModel::kPaper;
  // dispersed: stage i's true rate = nominal_i x U(1 - f, 1 + f) + N(0, sigma)
  // per axis (sigma truncated at 3 sigma), staging times + U(-jitter, jitter).
  double dispersion_sigma_dps = 0.05;
  double dispersion_fraction = 0.3;
  double staging_jitter_s = 3.0;  // dispersed, gravity-turn, combined
  bool operator==(const SimDynamicsParams&) const = default;
};

// Sim HAL settings: the truth and gyro error model of the paper (eq. 3-4,
// Table 2) and the realistic extensions. Owned by sim_hal but kept here so one
// TOML file configures a run.
struct SimParams {
  double pad_s = 60.0;  // pad phase before lift-off
  std::uint64_t seed = 1;
  double duration_s = 0.0;             // 0: pad + program end
  Vec3 earth_rate_dps = Vec3::Zero();  // true rate on the pad
  SimErrorModelParams error_model{};   // estimation/filter_params.hpp
  SimDynamicsParams dynamics{};        // [sim.dynamics]
  bool operator==(const SimParams&) const = default;
};

struct Params {
  FilterParams filter{};
  FlightProgram program = FlightProgram::paper2012();
  GyroCalibration calibration{};
  ExecutiveParams executive{};
  SimParams sim{};
  protocol::CanParams can{};                  // [can] (protocol/can_params.hpp)
  protocol::RuntimeParams runtime{};          // [runtime] (protocol/can_params.hpp)
  visibility::VisibilityParams visibility{};  // [visibility] (visibility/flag_source.hpp)
  hal_linux::GpioParams gpio{};               // [gpio] (hal/gpio_params.hpp; used by bins-fw's libgpiod backend)
  // Memberwise, every block: tests/firmware/config compares the shipped
  // default.toml with the built-in defaults through it.
  bool operator==(const Params&) const = default;
};

}  // namespace bins
