#pragma once
// bins-bench data model: the scenario it plays, what it records, the checks
// it judges. Bench-side code (bench PC or the emulated flight computer's
// bench process), not flight code: it allocates and uses the standard library.
// Times are seconds on the bench's CLOCK_MONOTONIC since the run started
// (t = 0 at the first gyro sample), unless named otherwise.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace bins::bench {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

enum class FaultKind : std::uint8_t {
  kNone = 0,
  kSilence,    // no frame for `count` samples
  kBadCrc,     // frame with a wrong CRC (and a wild value), `count` in a row
  kWrongDlc,   // frame of DLC 7
  kNan,        // invalid (NaN) axis value
  kOutlier,    // a spike of `magnitude_dps` on every axis
  kSeqGap,     // sequence counter skips `count` values
  kDuplicate,  // the same frame (same seq) sent twice
};
const char* to_string(FaultKind k);
bool fault_from_string(const std::string& s, FaultKind& out);

struct FaultSpec {
  FaultKind kind = FaultKind::kNone;
  double at_flight_s = 0.0;     // start, time from the bench's lift-off request
  int count = 1;                // samples affected (silence length, frames, gap size)
  double magnitude_dps = 50.0;  // outlier spike
};

enum class LiftoffMethod : std::uint8_t {
  kNone = 0,    // the firmware lifts off by itself (time trigger) or never
  kExec,        // run a shell command (e.g. pulse a bench relay; in the VM: ask the host)
  kCanCommand,  // send the guarded lift-off command frame
  kGpio,        // pulse a bench output line wired to the firmware's discrete
};

enum class FlagSenseMethod : std::uint8_t {
  kNone = 0,
  kDebugfs,  // /sys/kernel/debug/gpio: levels of the firmware's own held output lines (same machine)
  kGpiod,    // bench input lines wired to the firmware's outputs (libgpiod v1)
};

// One sensed discrete: firmware output bit (0..31 visibility flag n,
// 32 heartbeat, 33 navigate, 34 healthy; hal/discrete_io.hpp) on a line.
struct SensedLine {
  std::uint32_t bit = 0;
  std::uint32_t offset = 0;
};

struct Limits {
  double period_tolerance_ms = 1.0;  // |median period - nominal|
  double period_p99_ms = 0.0;        // 0: nominal + platform p99 lateness + 5 ms
  double extra_missed_ticks = 0;     // missed ticks allowed beyond the platform's own rate
  double latency_p99_ms = 20.0;      // sample sent -> estimate received
  double latency_max_ms = 40.0;
  std::vector<double> band_dps{0.083, 0.066, 0.056};  // per stage: settled max |error|
  double settle_s = 2.0;                              // excluded after each stage start and each fault
  double sigma_coverage_min = 0.95;                   // fraction of settled |error| <= 3 sigma (+ wire resolution)
  // Wire resolutions (the DBC's factors; the player sets them from the codec):
  // a published sigma below its resolution reads 0, a rate is rounded.
  double rate_resolution_dps = 0.001;
  double sigma_resolution_dps = 0.0001;
  double liftoff_max_s = 1.0;        // lift-off request -> NAVIGATE
  double startup_timeout_s = 5.0;    // first firmware frame
  double error_frame_abort_s = 2.0;  // error frames without any firmware frame -> abort
  int flag_mismatch_max = 0;         // GPIO vs CAN disagreements (outside 1-tick transitions)
  // Visibility flags vs the bench-side schedule (bench_schedule.hpp):
  double schedule_tolerance_ms = 100.0;  // no judgement this close to a scheduled edge (tick + read + clock offset)
  double flag_edge_delay_ms = 100.0;     // scheduled edge -> first CAN tick showing it
  int min_schedule_edges = 0;            // scheduled edges the run must contain (0: none required)
};

struct Scenario {
  std::string name = "default";
  double pad_s = 20.0;     // gyro on the pad before the lift-off request
  double flight_s = 45.0;  // after the lift-off request
  std::uint64_t seed = 1;
  std::vector<FaultSpec> faults;
  LiftoffMethod liftoff = LiftoffMethod::kCanCommand;
  std::string liftoff_exec;       // kExec
  std::string liftoff_gpio_chip;  // kGpio
  std::uint32_t liftoff_gpio_line = 0;
  bool liftoff_gpio_active_low = false;
  double liftoff_pulse_s = 0.1;
  FlagSenseMethod flags = FlagSenseMethod::kNone;
  std::string flags_chip = "gpiochip0";
  std::vector<SensedLine> flag_lines;
  std::string expect_consumer = "bins-fw";  // debugfs: holder of the sensed lines
  Limits limits;
};

// --- records ------------------------------------------------------------------
struct SentSample {
  double t_s = 0.0;          // when the bench sent it (or would have: silence)
  double flight_time_s = 0;  // truth: time from the bench's lift-off (negative on the pad)
  std::array<double, 3> truth_dps{};
  std::array<double, 3> measured_dps{};
  std::uint8_t seq = 0;
  FaultKind fault = FaultKind::kNone;
  bool sent = true;  // false: silenced
};

// One firmware tick: the BinsRate/BinsSigma/BinsStatus/BinsCounters frames
// carrying the same 4-bit counter, grouped in arrival order.
struct FwTick {
  double t_s = kNaN;       // receive time of the tick's first frame (kernel timestamp)
  double t_read_s = kNaN;  // when the bench read that frame (diagnostics)
  std::uint8_t counter = 0;
  bool has_rate = false, has_sigma = false, has_status = false, has_counters = false;
  std::array<double, 3> rate_dps{kNaN, kNaN, kNaN};
  std::array<double, 3> sigma_dps{kNaN, kNaN, kNaN};
  bool valid = false;
  std::uint8_t mode = 0;
  std::uint32_t health = 0;  // BinsStatus.Health (18 bits)
  std::uint32_t visibility = 0;
  std::uint32_t slips = 0, overruns = 0, rejected = 0, dropped = 0;
};

struct FlagSample {
  double t_s = 0.0;
  bool ok = false;          // read succeeded and every line was found held
  std::uint64_t word = 0;   // bit = firmware output bit (see SensedLine)
  std::uint64_t known = 0;  // which bits were sensed
  std::string consumer;     // holder seen (debugfs), first sensed line
};

struct BusStats {
  std::uint64_t fw_frames = 0;      // frames with one of the firmware's ids
  std::uint64_t decode_errors = 0;  // firmware frames that failed to decode (CRC/DLC)
  std::uint64_t other_frames = 0;   // frames with ids not ours
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off = 0, error_passive = 0, controller_problems = 0;
  std::uint64_t tx_full = 0, tx_errors = 0;
  std::uint64_t own_echo = 0;  // our own gyro/command ids seen (another sender?)
};

struct Record {
  std::vector<SentSample> sent;
  std::vector<FwTick> ticks;
  std::vector<FlagSample> flags;
  BusStats bus;
  double liftoff_request_t_s = kNaN;
  double utc_at_t0_s = kNaN;  // bench UTC (CLOCK_REALTIME) at t = 0: t_s + this = UTC
  double end_t_s = 0.0;
  std::string abort_reason;  // non-empty: the run stopped early (no firmware, bus errors, ...)
};

struct PlatformFloor {  // clock_nanosleep test on this machine, same boot
  bool measured = false;
  int n = 0;
  double median_us = 0, p99_us = 0, max_us = 0;
  int missed = 0;
};

// --- verdict ----------------------------------------------------------------------
struct Check {
  std::string name;  // e.g. "accuracy.stage1.z.settled_max"
  std::string what;  // one line of what it means / what was seen
  double figure = kNaN;
  double limit = kNaN;
  std::string unit;
  std::string relation;  // "<=", ">=", "==", "in"
  bool pass = false;
};

struct Verdict {
  std::vector<Check> checks;
  int failed() const;
};

}  // namespace bins::bench
