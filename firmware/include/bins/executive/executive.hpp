#pragma once
// The 25 Hz executive: a fixed-rate loop on the HAL clock with absolute
// deadlines, and the one tick driver every program runs (bins-fw, bins-sitl,
// bins-sim, bins-replay, the tests). Per tick() it (1) sleeps to the next
// deadline, (2) waits, bounded by sample_wait_s, for this period's sample
// when the input is wired with a SampleWait (capture window), (3) reads
// commands and discretes (lift-off, reset-to-align), (4) drains the gyro
// input (bounded by max_samples_per_tick), validates every sample (finite,
// range, sequence) and feeds it to the filter, (5) publishes exactly one
// estimate (rates, 1-sigma, mode, health, counters) and the discrete outputs,
// (6) gives the flag source a bounded slice of background work, then (7)
// moves its deadline grid toward the newest sample (phase lock), so the
// sensor's and the loop's free-running clocks stay in step.
//
// Modes: INIT -> ALIGN (first good sample) -> NAVIGATE (lift-off);
// ALIGN/NAVIGATE -> DEGRADED on silence (silence_limit_samples ticks without
// any sample) or persistent rejection (reject_limit_samples in a row), back
// after recover_good_samples consecutive good samples.
//
// Timing: deadlines are start + k*period + the phase lock's shifts (never
// accumulated from wake-up times). A wake-up later than one period skips the
// missed deadlines and counts them as slips; a cycle (from the end of the
// capture window to the end of the work) longer than the period is an overrun.
//
// Filter time: FilterInput::t_s (the drift term's 1/sqrt(t) on the pad, and
// in flight with drift_time_origin = "power-on") counts from the sensor's
// power-on, taken as one period before the first sample the executive sees
// (every sensor here takes its first sample one period after power-on), not
// from start(): bins-fw is usually up before the sensor, and a time base
// offset by that wait (seconds) mis-splits the pad's bias and drift.
//
// Replay: given the same inputs in the same reads, tick() is deterministic.
// What depends on the platform's timing -- which frames each tick read and
// in which phase (capture window + command poll, or gyro drain), the deadlines
// skipped, the cycles that overran, the publishes the bus refused -- goes out
// with every estimate (hal::EstimateMessage's replay record, the BinsTick
// frame), so a replay of a bus log drives this same tick() to the same
// estimates bit for bit (sim_hal/include/bins/sim/replay_candump.hpp).
// A frame is read either before the drain (capture window, command poll:
// its command is applied this tick) or in the drain (its command waits for
// the next tick's poll); the record counts both.
//
// Restart (executive/README.md, "Restart"): with a hal::RestartStore wired,
// start() reads the restart record once. A valid record of this boot (and of
// the filter in use) starts the executive in flight with the recorded
// lift-off time, filter time origin and alignment: NAVIGATE from the first
// accepted sample, health bit `restarted`. A rejected record is counted and
// logged with its reason and ignored. Then, still in start(), if not in
// flight and the lift-off discrete already reads asserted (no edge will
// come): in flight with the lift-off time unknown (taken as start; the
// filter does not follow the programme and takes the bias from the nominal:
// RateFilter::resume_in_flight), health bits `restarted` + `not_aligned`.
// Either way never ALIGN again. When lift-off is latched normally, the
// record is written once, after that tick's publish (a failure is counted
// and logged; the loop goes on). Start-up and the one write are the only
// store calls; no heap.
//
// Ownership: all collaborators are wired once at construction and outlive
// the executive. No heap, no exceptions; tick() is bounded.
#include <array>
#include <cstdint>

#include "bins/config/params.hpp"
#include "bins/core/mode.hpp"
#include "bins/estimation/rate_filter.hpp"
#include "bins/executive/flag_source.hpp"
#include "bins/executive/phase_lock.hpp"
#include "bins/executive/restart_record.hpp"
#include "bins/hal/clock.hpp"
#include "bins/hal/command_input.hpp"
#include "bins/hal/discrete_io.hpp"
#include "bins/hal/estimate_output.hpp"
#include "bins/hal/gyro_input.hpp"
#include "bins/hal/restart_store.hpp"

namespace bins {

// Receives rate-limited human-readable warnings (stderr in bins-fw).
class WarningSink {
 public:
  virtual ~WarningSink() = default;
  virtual void warn(const char* message) = 0;  // must not block for long
};

// Observer of every sample the executive processes (sim recorders, tests).
class SampleObserver {
 public:
  virtual ~SampleObserver() = default;
  virtual void on_sample(const hal::GyroSample& s, StepResult r) = 0;
};

struct ExecutiveCounters {
  std::uint64_t ticks = 0;
  std::uint64_t slips = 0;             // deadlines missed (ticks skipped)
  std::uint64_t overruns = 0;          // cycles longer than the period
  std::uint64_t samples_received = 0;  // everything the gyro input returned
  std::uint64_t samples_accepted = 0;
  std::uint64_t rejected_invalid = 0;   // non-finite / out of range
  std::uint64_t rejected_gate = 0;      // filter innovation gate
  std::uint64_t rejected_sequence = 0;  // duplicate / out of order
  std::uint64_t sequence_gaps = 0;      // samples missing by sequence number
  std::uint64_t drain_limited = 0;      // ticks that left samples queued (bound hit)
  std::uint64_t silent_ticks = 0;
  std::uint64_t degraded_entries = 0;
  std::uint64_t publish_errors = 0;
  std::uint64_t output_errors = 0;  // discrete write failures
  std::uint64_t input_errors = 0;   // gyro/discrete/command read errors
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_ignored = 0;  // valid but not applicable (e.g. reset in flight)
  std::uint64_t warnings_suppressed = 0;
  std::int64_t max_cycle_ns = 0;     // longest tick (wake-up to end of work)
  std::int64_t max_lateness_ns = 0;  // worst wake-up lateness (at the deadline's wake-up)
  std::int64_t last_lateness_ns = 0;
  std::int64_t last_capture_wait_ns = 0;  // time spent in this tick's capture window
  std::int64_t last_cycle_ns = 0;
  // Restart (see "Restart" above): how the executive entered flight, the
  // records rejected at start-up, and the record writes.
  std::uint64_t restart_resumed = 0;          // 1: in flight from a valid restart record
  std::uint64_t restart_liftoff_unknown = 0;  // 1: in flight at start-up, lift-off discrete asserted, no record
  std::uint64_t restart_records_rejected = 0;
  std::uint64_t restart_writes = 0;
  std::uint64_t restart_write_errors = 0;  // record not written (store failure, boot id unknown)
  std::uint64_t rejected_total() const { return rejected_invalid + rejected_gate + rejected_sequence; }
};

struct ExecutiveWiring {
  hal::Clock* clock = nullptr;             // required
  hal::GyroInput* gyro = nullptr;          // required
  hal::SampleWait* sample_wait = nullptr;  // optional: capture window + phase lock (same input as gyro)
  hal::EstimateOutput* output = nullptr;   // required
  RateFilter* filter = nullptr;            // required
  hal::CommandInput* commands = nullptr;   // optional
  hal::DiscreteIo* discretes = nullptr;    // optional
  FlagSource* flags = nullptr;             // optional
  WarningSink* warnings = nullptr;         // optional
  SampleObserver* observer = nullptr;      // optional
  hal::RestartStore* restart = nullptr;    // optional: restart record (resume in flight after a restart)
};

// How the executive entered flight.
enum class FlightEntry : std::uint8_t {
  kNone = 0,            // on the pad
  kLiftoff = 1,         // lift-off seen (discrete edge, command, time trigger)
  kResumed = 2,         // restart record: lift-off time and alignment known
  kLiftoffUnknown = 3,  // discrete asserted at start-up, no valid record
};

enum class ExecStatus : std::uint8_t { kOk = 0, kNotWired = 1, kBadParams = 2, kNotStarted = 3 };

class Executive {
 public:
  static constexpr std::uint32_t kMaxSamplesPerTick = 64;

  Executive(const ExecutiveParams& params, const ExecutiveWiring& wiring);

  // Validates wiring/params and fixes the time origin (power-on reference,
  // `start_ns`, default clock.now()); the first deadline is start + period.
  ExecStatus start();
  ExecStatus start_at(hal::MonoNs start_ns);
  // One tick (the steps above). Blocks in the clock's sleep and the capture
  // window only; bounded work otherwise.
  ExecStatus tick();

  hal::MonoNs next_deadline() const { return next_deadline_; }
  bool phase_locked() const { return lock_.locked(); }
  hal::MonoNs start_ns() const { return start_ns_; }

  Mode mode() const { return mode_; }
  FlightEntry flight_entry() const { return entry_; }
  // The restart record's decode status at start() (kOk also when none was read).
  RecordStatus restart_record_status() const { return record_status_; }
  bool in_flight() const { return lifted_off_; }
  hal::MonoNs liftoff_ns() const { return liftoff_ns_; }
  std::uint32_t health() const { return health_; }
  const ExecutiveCounters& counters() const { return counters_; }
  const hal::EstimateMessage& last_published() const { return last_msg_; }
  std::int64_t period_ns() const { return period_ns_; }

 private:
  void capture(hal::MonoNs deadline);
  void run_cycle(hal::MonoNs deadline, hal::MonoNs wake);
  void drain_gyro(hal::MonoNs now);
  void check_transport(hal::MonoNs now);
  void coast(std::int64_t advance);
  void write_discretes();
  void end_cycle(hal::MonoNs begin);
  void read_commands(hal::MonoNs now);
  void read_discretes();
  void trigger_liftoff(hal::MonoNs t_ns);
  void process_sample(const hal::GyroSample& s);
  bool accept_sequence(const hal::GyroSample& s);
  FilterInput filter_input(const hal::GyroSample& s);
  void account_step(const hal::GyroSample& s, StepResult r);
  void update_mode();
  void publish(hal::MonoNs now);
  void warn(int cls, hal::MonoNs now, const char* fmt, ...) __attribute__((format(printf, 4, 5)));
  double filter_time_s(hal::MonoNs t) const;  // s since sensor_origin_ns_ (filter time above)
  // Restart (executive_restart.cpp): start-up only, and the one record write.
  void restore(hal::MonoNs now);
  void resume_from(const RestartRecord& r, hal::MonoNs now);
  void enter_flight_unknown(hal::MonoNs now);
  void write_record(hal::MonoNs now);

  ExecutiveParams p_;
  ExecutiveWiring w_;
  std::int64_t period_ns_ = 0;
  // From p_ once at start (the tick reads them every period): the capture
  // window's length, and the sample range capped to the largest finite
  // double (so |v| <= it is false for inf as for NaN: one compare checks both).
  std::int64_t sample_wait_ns_ = 0;
  double rate_limit_dps_ = 0.0;
  bool started_ = false;
  hal::MonoNs start_ns_ = 0;
  hal::MonoNs next_deadline_ = 0;
  PhaseLock lock_;

  Mode mode_ = Mode::kInit;
  bool lifted_off_ = false;       // lift-off applied to the filter
  bool liftoff_pending_ = false;  // lift-off known, waiting for the first sample at/after it
  hal::MonoNs liftoff_ns_ = 0;
  std::uint32_t liftoff_rises_seen_ = 0;
  FlightEntry entry_ = FlightEntry::kNone;
  RecordStatus record_status_ = RecordStatus::kOk;
  bool record_due_ = false;  // lift-off applied: write the record after this tick's publish
  bool have_boot_id_ = false;
  hal::BootId boot_id_{};

  bool have_origin_ = false;
  hal::MonoNs sensor_origin_ns_ = 0;  // the sensor's power-on: first sample - one period

  bool have_seq_ = false;
  std::uint32_t last_seq_ = 0;
  hal::MonoNs last_sample_ns_ = 0;
  std::uint32_t silent_run_ = 0;  // ticks in a row without any sample
  std::uint32_t reject_run_ = 0;  // rejections in a row
  std::uint32_t good_run_ = 0;    // accepted in a row
  bool degraded_ = false;
  bool heartbeat_ = false;

  std::uint32_t health_ = 0;        // this tick's bits
  std::uint32_t sticky_ = 0;        // bits carried into the next tick (tx error, overrun)
  std::uint32_t persistent_ = 0;    // bits set on every tick (restarted)
  bool sample_this_tick_ = false;   // an accepted sample was folded in
  bool stepped_this_tick_ = false;  // the filter was stepped (predicted) this tick
  hal::MonoNs newest_sample_ns_ = 0;
  std::uint32_t visibility_ = 0;

  static constexpr int kWarnClasses = 9;  // checked against the class enum in executive.cpp
  std::array<hal::MonoNs, kWarnClasses> last_warn_ns_{};
  std::array<bool, kWarnClasses> warned_once_{};

  std::uint64_t drain_start_frames_ = 0;  // gyro input frames read before this tick's drain
  hal::GyroInputCounters prev_gyro_{};
  std::uint64_t prev_repairs_ = 0;  // filter covariance repairs seen (health bit filter_fault)
  ExecutiveCounters counters_{};
  hal::EstimateMessage last_msg_{};
};

}  // namespace bins
