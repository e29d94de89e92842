#pragma once
// Exact replay of a bins-fw flight from its candump -l log (bins-replay).
//
// The log holds everything the firmware read (gyro, command and error frames
// on its interface), everything it published, and per tick the replay record
// BinsTick (plus BinsStart, its time origin): which frames the tick read
// before its gyro drain and in it, the deadlines it skipped, whether the
// previous cycle overran or its publish was refused, whether the drain met
// an input error (bins.dbc, firmware/protocol/README.md). The replay drives
// the firmware's own Executive::tick() over the firmware's own CanGyroInput
// and CanEstimateOutput on a scripted bus (ReplayCanIface) and a scripted
// clock (ReplayClock), tick by tick from those records, and compares the
// frames it encodes with the logged ones byte for byte.
//
// Time: the replay runs on the log's time base (CLOCK_REALTIME, ns): its
// clock starts at BinsStart's origin, a frame's receive time is its logged
// time, so every filter time (t - origin) is the live integer.
// Reads: tick n sees, before its drain, the frames live read before its drain
// (capture window and command poll; their commands are applied in this tick)
// and in its drain the rest (a command read there waits for the next tick's
// poll, as live). Waits return at once (the frames are all there).
// Slips: the tick's deadline sleep wakes as many periods late as live skipped.
// Overruns: a tick whose live cycle overran takes period + 1 ns (the clock
// steps at its first send). Refused publishes are refused again after as many
// frames as the log holds for that tick.
//
// Exact when the log holds every frame the firmware read and every record
// (candump started before bins-fw, error frames recorded if the bus makes
// any, no frames lost by candump) and BinsStart says exact (kernel receive
// stamps). Not reproduced, and reported as notes: frames the firmware's
// socket dropped (DroppedFrames rising: the log has them, the firmware never
// saw them), a step of the realtime clock (BinsStart re-sent), a lost record.
// Visibility flags are recomputed from the configured TLE files at the
// replay's tick times (the live evaluation instant is not logged): exact
// unless a visibility edge falls between the two (sub-millisecond).
// Tool code: allocates freely; not for the flight computer.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "bins/config/params.hpp"
#include "bins/hal/can_iface.hpp"
#include "bins/hal/clock.hpp"
#include "bins/hal/estimate_output.hpp"
#include "bins/hal/gyro_input.hpp"
#include "bins/protocol/candump_log.hpp"

namespace bins::sim {

// The replay's clock: now() moves only in sleep_until() (to the deadline plus
// the lateness armed for that sleep) and advance(); UTC is now() (the log's
// time base is UTC).
class ReplayClock final : public hal::Clock {
 public:
  explicit ReplayClock(hal::MonoNs start_ns) : now_(start_ns) {}
  hal::MonoNs now() override { return now_; }
  hal::UtcNs utc_now() override { return now_; }
  hal::Status sleep_until(hal::MonoNs deadline) override;
  const hal::ClockCounters& counters() const override { return c_; }
  // The next sleep_until() wakes this long after its deadline.
  void arm_lateness(std::int64_t ns) { late_ns_ = ns; }
  void advance(std::int64_t ns) { now_ += ns; }

 private:
  hal::MonoNs now_;
  std::int64_t late_ns_ = 0;
  hal::ClockCounters c_{};
};

// What one tick of the replay is allowed to read and send (from the records).
struct TickScript {
  std::uint64_t tick = 0;         // executive tick number (1 = first)
  std::size_t drain_begin = 0;    // rx frames [.., drain_begin) readable before the drain
  std::size_t end = 0;            // [drain_begin, end) readable in the drain
  bool input_error = false;       // the drain ends on kDown instead of kEmpty
  std::int64_t slip_ns = 0;       // lateness of the deadline wake-up (deadlines skipped x period)
  bool overrun = false;           // the cycle takes longer than the period
  bool refuse = false;            // the publish is refused ...
  std::size_t accept_frames = 0;  // ... after this many frames
  std::int64_t time_step_ns = 0;  // receive time base correction (realtime steps so far)
  std::uint32_t generation = 0;   // receive time base generation
};

// A hal::CanIface over the frames the firmware read (log order, logged
// times), released per tick and phase as scripted; what is sent is kept.
class ReplayCanIface final : public hal::CanIface {
 public:
  // rx[first..] is what the firmware read (earlier frames came before its socket).
  ReplayCanIface(ReplayClock& clock, std::vector<hal::CanFrame> rx, std::int64_t period_ns, std::size_t first = 0);
  void begin_tick(const TickScript& s);
  void enter_drain();
  hal::Status receive(hal::CanFrame& out) override;
  hal::Status wait_readable(hal::MonoNs until_ns) override;
  hal::Status send(const hal::CanFrame& frame) override;
  const hal::CanCounters& counters() const override { return c_; }
  hal::RxTimeBase rx_time_base() const override { return hal::RxTimeBase{s_.time_step_ns, s_.generation, true}; }
  std::size_t position() const { return i_; }
  // Frames sent since the last call (this tick's publish), stamped with the clock.
  std::vector<hal::CanFrame> take_sent();

 private:
  hal::Status after_limit() const;
  ReplayClock& clock_;
  std::vector<hal::CanFrame> rx_;
  std::int64_t period_ns_;
  TickScript s_{};
  std::size_t i_ = 0, limit_ = 0, sent_this_tick_ = 0;
  bool drain_ = false;
  std::vector<hal::CanFrame> sent_;
  hal::CanCounters c_{};
};

// The executive's gyro input for the replay: the firmware's CanGyroInput,
// which tells the bus when the tick's drain begins (its first poll).
class DrainPhaseInput final : public hal::GyroInput {
 public:
  DrainPhaseInput(hal::GyroInput& inner, ReplayCanIface& bus) : inner_(inner), bus_(bus) {}
  void begin_tick() { draining_ = false; }
  hal::Status poll(hal::GyroSample& out) override {
    if (!draining_) {
      draining_ = true;
      bus_.enter_drain();
    }
    return inner_.poll(out);
  }
  const hal::GyroInputCounters& counters() const override { return inner_.counters(); }

 private:
  hal::GyroInput& inner_;
  ReplayCanIface& bus_;
  bool draining_ = false;
};

struct ExactReplayOptions {
  double liftoff_unix_s = NAN;  // override: lift-off at this log time; logged lift-off commands ignored
};

struct ExactReplayReport {
  bool ok = false;                // the log has the records and the replay ran
  std::string error;              // when !ok
  std::uint64_t live_ticks = 0;   // ticks bins-fw ran (last tick number in the log)
  std::uint64_t compared = 0;     // ticks with frames both in the log and from the replay
  std::uint64_t mismatches = 0;   // compared ticks with a differing frame
  std::uint64_t live_only = 0;    // ticks with logged frames and none from the replay
  std::uint64_t replay_only = 0;  // ticks the replay published and the log does not hold
  std::uint64_t frames_compared = 0, frames_differing = 0;
  std::uint64_t frames_live_only = 0, frames_replay_only = 0;
  std::vector<std::uint64_t> mismatch_ticks;    // the first few
  std::vector<std::string> notes;               // why the replay may not be exact
  std::int64_t start_ns = 0;                    // the executive's origin (log time base)
  std::size_t rx_frames = 0;                    // frames the firmware read, as logged
  std::vector<hal::EstimateMessage> estimates;  // one per replay tick
  std::vector<protocol::CandumpRecord> frames;  // the replay's own frames (candump records)
  bool exact() const { return ok && mismatches == 0 && live_only == 0 && replay_only == 0; }
};

// True when the log holds a BinsStart record of the [can] ids (the exact
// replay applies); logs without records replay on a fixed grid (inexact).
bool has_replay_records(const std::vector<protocol::CandumpRecord>& log, const protocol::CanParams& can);

ExactReplayReport replay_candump_exact(const std::vector<protocol::CandumpRecord>& log, const Params& params,
                                       const ExactReplayOptions& opt = {});

// "N ticks compared, M mismatches, unmatched: L live without replay, R replay without live".
std::string summary_line(const ExactReplayReport& r);

}  // namespace bins::sim
