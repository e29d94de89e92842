#include "bins/executive/executive.hpp"

#include "executive_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>

namespace bins {

namespace {
using namespace exec_detail;  // the warning classes
// The capture window is bounded by its deadline; this bounds the wake-ups in it.
constexpr int kMaxCaptureWaits = 8;

std::uint32_t sat32(std::uint64_t v) { return v > 0xFFFFFFFFull ? 0xFFFFFFFFu : static_cast<std::uint32_t>(v); }
}  // namespace

Executive::Executive(const ExecutiveParams& params, const ExecutiveWiring& wiring)
    : p_(params), w_(wiring), lock_(0, 0, 1.0) {}

ExecStatus Executive::start() {
  if (w_.clock == nullptr) return ExecStatus::kNotWired;
  return start_at(w_.clock->now());
}

ExecStatus Executive::start_at(hal::MonoNs start_ns) {
  if (w_.clock == nullptr || w_.gyro == nullptr || w_.output == nullptr || w_.filter == nullptr) {
    return ExecStatus::kNotWired;
  }
  if (!(p_.period_s > 0.0) || p_.max_samples_per_tick < 1 || p_.max_samples_per_tick > kMaxSamplesPerTick ||
      !(p_.sample_wait_s >= 0.0) || !(p_.sample_wait_s < p_.period_s)) {
    return ExecStatus::kBadParams;
  }
  period_ns_ = std::llround(p_.period_s * kNsPerS);
  sample_wait_ns_ = std::llround(p_.sample_wait_s * kNsPerS);
  rate_limit_dps_ = std::min(p_.max_abs_rate_dps, std::numeric_limits<double>::max());
  lock_ = PhaseLock(period_ns_, std::llround(p_.phase_margin_s * kNsPerS), p_.phase_gain);
  start_ns_ = start_ns;
  next_deadline_ = start_ns + period_ns_;
  started_ = true;
  prev_gyro_ = w_.gyro->counters();
  restore(start_ns);
  return ExecStatus::kOk;
}

double Executive::filter_time_s(hal::MonoNs t) const { return static_cast<double>(t - sensor_origin_ns_) / kNsPerS; }

void Executive::warn(int cls, hal::MonoNs now, const char* fmt, ...) {
  static_assert(kNumWarnClasses == kWarnClasses, "one throttle slot per warning class");
  if (w_.warnings == nullptr) return;
  const std::int64_t interval = std::llround(p_.warn_interval_s * kNsPerS);
  const std::size_t i = static_cast<std::size_t>(cls);
  if (warned_once_[i] && now - last_warn_ns_[i] < interval) {
    ++counters_.warnings_suppressed;
    return;
  }
  warned_once_[i] = true;
  last_warn_ns_[i] = now;
  char buf[192];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  w_.warnings->warn(buf);
}

ExecStatus Executive::tick() {
  if (!started_) return ExecStatus::kNotStarted;
  const hal::MonoNs deadline = next_deadline_;
  (void)w_.clock->sleep_until(deadline);
  const hal::MonoNs wake = w_.clock->now();
  capture(deadline);
  run_cycle(deadline, wake);
  if (w_.sample_wait != nullptr && p_.phase_lock && last_msg_.has_sample) {
    next_deadline_ += lock_.update(deadline, last_msg_.t_ns);
  }
  return ExecStatus::kOk;
}

void Executive::capture(hal::MonoNs deadline) {
  counters_.last_capture_wait_ns = 0;
  if (w_.sample_wait == nullptr || !p_.phase_lock || p_.sample_wait_s <= 0.0) return;
  hal::Clock& clock = *w_.clock;
  const hal::MonoNs begin = clock.now();
  const hal::MonoNs until = deadline + sample_wait_ns_;
  // Only a sample of this period ends the wait: one left over from the
  // previous period (it missed that window) would otherwise lock the loop
  // one sample behind.
  const hal::MonoNs fresh = deadline - period_ns_ / 2;
  for (int i = 0; i < kMaxCaptureWaits && !w_.sample_wait->sample_waiting(fresh) && clock.now() < until; ++i) {
    w_.sample_wait->wait_input(until);
  }
  counters_.last_capture_wait_ns = clock.now() - begin;
}

void Executive::run_cycle(hal::MonoNs deadline, hal::MonoNs wake) {
  hal::Clock& clock = *w_.clock;
  const hal::MonoNs begin = clock.now();
  const std::int64_t lateness = wake - deadline;
  counters_.last_lateness_ns = lateness;
  if (lateness > counters_.max_lateness_ns) counters_.max_lateness_ns = lateness;
  ++counters_.ticks;
  health_ = sticky_ | persistent_;
  sticky_ = 0;
  // Missed deadlines are skipped, not replayed: the grid keeps its phase.
  std::int64_t advance = 1;
  if (lateness >= period_ns_) {
    const std::int64_t missed = lateness / period_ns_;
    counters_.slips += static_cast<std::uint64_t>(missed);
    advance += missed;
    health_ |= health_mask(kHealthSlip);
    warn(kWarnSlip, wake, "slip: woke %.3f ms late, %lld deadline(s) skipped", static_cast<double>(lateness) / 1e6,
         static_cast<long long>(missed));
  }
  next_deadline_ += advance * period_ns_;

  read_commands(begin);
  read_discretes();
  if (!lifted_off_ && !liftoff_pending_ && p_.liftoff_time_s >= 0.0) {
    const hal::MonoNs trig = start_ns_ + std::llround(p_.liftoff_time_s * kNsPerS);
    if (begin >= trig) trigger_liftoff(trig);
  }
  drain_gyro(begin);
  check_transport(begin);
  if (!stepped_this_tick_ && mode_ != Mode::kInit) coast(advance);
  update_mode();

  if (w_.flags != nullptr) {
    bool valid = false;
    visibility_ = w_.flags->flags(clock.utc_now(), valid);
    if (!valid) {
      visibility_ = 0;
      health_ |= health_mask(kHealthScheduleStale);
    }
    health_ |= w_.flags->health();
  }
  if (!w_.filter->aligned()) health_ |= health_mask(kHealthNotAligned);
  if (w_.filter->manoeuvre()) health_ |= health_mask(kHealthManoeuvre);
  const std::uint64_t repairs = w_.filter->counters().covariance_repairs;
  if (repairs != prev_repairs_) health_ |= health_mask(kHealthFilterFault);
  prev_repairs_ = repairs;
  publish(begin);
  write_discretes();
  if (record_due_) write_record(begin);
  if (w_.flags != nullptr) w_.flags->service(clock.utc_now(), period_ns_ / 8);
  end_cycle(begin);
}

void Executive::drain_gyro(hal::MonoNs now) {
  sample_this_tick_ = false;
  stepped_this_tick_ = false;
  drain_start_frames_ = w_.gyro->counters().frames_received;
  hal::GyroSample s;
  std::uint32_t n = 0;
  bool more = true;
  for (; n < p_.max_samples_per_tick; ++n) {
    const hal::Status st = w_.gyro->poll(s);
    if (st == hal::Status::kEmpty) {
      more = false;
      break;
    }
    if (st != hal::Status::kOk) {
      more = false;
      ++counters_.input_errors;
      health_ |= health_mask(kHealthBusDown);
      warn(kWarnInput, now, "gyro input: %s", hal::to_string(st));
      break;
    }
    ++counters_.samples_received;
    process_sample(s);
  }
  if (more && n == p_.max_samples_per_tick) ++counters_.drain_limited;
  if (n == 0) {
    ++counters_.silent_ticks;
    ++silent_run_;
    good_run_ = 0;
  }
}

void Executive::check_transport(hal::MonoNs now) {
  const hal::GyroInputCounters& g = w_.gyro->counters();
  if (g.bad_crc != prev_gyro_.bad_crc || g.bad_length != prev_gyro_.bad_length ||
      g.bus_errors != prev_gyro_.bus_errors) {
    health_ |= health_mask(kHealthTransportError);
    warn(kWarnInput, now, "gyro transport errors: crc %llu, dlc %llu, bus %llu (total)",
         static_cast<unsigned long long>(g.bad_crc), static_cast<unsigned long long>(g.bad_length),
         static_cast<unsigned long long>(g.bus_errors));
  }
  if (g.dropped_overflow != prev_gyro_.dropped_overflow) health_ |= health_mask(kHealthDroppedFrames);
  prev_gyro_ = g;
}

void Executive::coast(std::int64_t advance) {
  // No data this tick: predict only, so the covariance stays honest.
  const hal::MonoNs t = next_deadline_ - advance * period_ns_;
  FilterInput in;
  in.t_s = filter_time_s(t);
  in.in_flight = lifted_off_;
  in.flight_time_s = lifted_off_ ? static_cast<double>(t - liftoff_ns_) / kNsPerS : 0.0;
  in.has_measurement = false;
  (void)w_.filter->step(in);
}

void Executive::write_discretes() {
  if (w_.discretes == nullptr) return;
  heartbeat_ = !heartbeat_;
  std::uint64_t word = visibility_;
  if (heartbeat_) word |= 1ull << hal::kOutHeartbeat;
  if (mode_ == Mode::kNavigate) word |= 1ull << hal::kOutNavigate;
  if ((health_ & kHealthFaultMask) == 0) word |= 1ull << hal::kOutHealthy;
  if (w_.discretes->write_outputs(word) != hal::Status::kOk) ++counters_.output_errors;
}

void Executive::end_cycle(hal::MonoNs begin) {
  const std::int64_t cycle = w_.clock->now() - begin;
  counters_.last_cycle_ns = cycle;
  if (cycle > counters_.max_cycle_ns) counters_.max_cycle_ns = cycle;
  if (cycle > period_ns_) {
    ++counters_.overruns;
    sticky_ |= health_mask(kHealthOverrun);
    warn(kWarnOverrun, begin, "overrun: cycle took %.3f ms", static_cast<double>(cycle) / 1e6);
  }
}

void Executive::read_commands(hal::MonoNs now) {
  if (w_.commands == nullptr) return;
  hal::CommandEvent ev;
  for (std::uint32_t i = 0; i < p_.max_commands_per_tick; ++i) {
    const hal::Status st = w_.commands->poll(ev);
    if (st != hal::Status::kOk) break;
    switch (ev.command) {
      case hal::Command::kLiftoff:
        if (p_.liftoff_from_command && !lifted_off_ && !liftoff_pending_) {
          ++counters_.commands_accepted;
          trigger_liftoff(ev.t_ns);
        } else {
          ++counters_.commands_ignored;
        }
        break;
      case hal::Command::kResetToAlign:
        if (!lifted_off_ && !liftoff_pending_) {
          ++counters_.commands_accepted;
          w_.filter->reset();
          have_seq_ = false;
          if (mode_ != Mode::kInit) mode_ = Mode::kAlign;
        } else {
          ++counters_.commands_ignored;
          warn(kWarnCommand, now, "reset-to-align ignored: in flight");
        }
        break;
      case hal::Command::kNone: ++counters_.commands_ignored; break;
    }
  }
}

void Executive::read_discretes() {
  if (w_.discretes == nullptr) return;
  hal::DiscreteInputs in;
  if (w_.discretes->read_inputs(in) != hal::Status::kOk) {
    ++counters_.input_errors;
    return;
  }
  const std::uint32_t rises = in.rises[hal::kInLiftoff];
  if (rises != liftoff_rises_seen_) {
    liftoff_rises_seen_ = rises;
    if (p_.liftoff_from_discrete && !lifted_off_ && !liftoff_pending_) { trigger_liftoff(in.rise_ns[hal::kInLiftoff]); }
  }
}

void Executive::trigger_liftoff(hal::MonoNs t_ns) {
  liftoff_pending_ = true;
  liftoff_ns_ = t_ns;
}

// Sequence: widened by the input (hal::GyroSample::seq), compared as a signed
// 32-bit difference (wraps); the warning shows the wire's 8 bits. False: the
// sample is rejected (duplicate, out of order or not newer) and counted.
bool Executive::accept_sequence(const hal::GyroSample& s) {
  if (have_seq_) {
    const auto d = static_cast<std::int32_t>(s.seq - last_seq_);
    if (d <= 0 || s.t_ns <= last_sample_ns_) {
      ++counters_.rejected_sequence;
      ++reject_run_;
      good_run_ = 0;
      health_ |= health_mask(kHealthSequenceError);
      warn(kWarnSequence, s.t_ns, "sample seq %u rejected (%s after %u)", s.seq & 0xFFu,
           d == 0 ? "duplicate" : "out of order", last_seq_ & 0xFFu);
      return false;
    }
    if (d > 1) {
      counters_.sequence_gaps += static_cast<std::uint64_t>(d - 1);
      health_ |= health_mask(kHealthSequenceError);
    }
  }
  if (!have_origin_) {
    have_origin_ = true;
    sensor_origin_ns_ = s.t_ns - period_ns_;
  }
  have_seq_ = true;
  last_seq_ = s.seq;
  last_sample_ns_ = s.t_ns;
  return true;
}

// The filter's input for sample s, applying a pending lift-off first.
FilterInput Executive::filter_input(const hal::GyroSample& s) {
  if (liftoff_pending_ && s.t_ns >= liftoff_ns_) {
    liftoff_pending_ = false;
    lifted_off_ = true;
    entry_ = FlightEntry::kLiftoff;
    record_due_ = w_.restart != nullptr;
    w_.filter->on_liftoff(filter_time_s(liftoff_ns_));
  }
  FilterInput in;
  in.t_s = filter_time_s(s.t_ns);
  in.in_flight = lifted_off_;
  in.flight_time_s = lifted_off_ ? static_cast<double>(s.t_ns - liftoff_ns_) / kNsPerS : 0.0;
  return in;
}

void Executive::process_sample(const hal::GyroSample& s) {
  if (!accept_sequence(s)) {
    if (w_.observer != nullptr) w_.observer->on_sample(s, StepResult::kRejectedInvalid);
    return;
  }
  // Finite and within the sensor's range: one quiet compare per axis (false
  // for NaN without raising FE_INVALID; inf is beyond rate_limit_dps_).
  const bool valid = std::islessequal(std::abs(s.rate_dps[0]), rate_limit_dps_) &&
                     std::islessequal(std::abs(s.rate_dps[1]), rate_limit_dps_) &&
                     std::islessequal(std::abs(s.rate_dps[2]), rate_limit_dps_);
  FilterInput in = filter_input(s);
  StepResult r = StepResult::kRejectedInvalid;
  silent_run_ = 0;
  if (valid) {
    in.z_dps = Vec3(s.rate_dps[0], s.rate_dps[1], s.rate_dps[2]);
    r = w_.filter->step(in);
    stepped_this_tick_ = true;
  }
  if (w_.filter->reopened_last_step()) health_ |= health_mask(kHealthFilterReopened);
  account_step(s, r);
  if (!valid) {
    // The filter never saw it: still advance the prediction by one step.
    in.has_measurement = false;
    (void)w_.filter->step(in);
    stepped_this_tick_ = true;
  }
  if (w_.observer != nullptr) w_.observer->on_sample(s, r);
}

// Counters, runs, health and the first mode change for one filter step's result.
void Executive::account_step(const hal::GyroSample& s, StepResult r) {
  switch (r) {
    case StepResult::kAccepted:
      ++counters_.samples_accepted;
      sample_this_tick_ = true;
      newest_sample_ns_ = s.t_ns;
      reject_run_ = 0;
      ++good_run_;
      if (mode_ == Mode::kInit) mode_ = lifted_off_ ? Mode::kNavigate : Mode::kAlign;
      break;
    case StepResult::kRejectedGate:
      ++counters_.rejected_gate;
      ++reject_run_;
      good_run_ = 0;
      health_ |= health_mask(kHealthOutlierRejected);
      warn(kWarnReject, s.t_ns, "sample seq %u rejected by the innovation gate", s.seq & 0xFFu);
      break;
    case StepResult::kRejectedInvalid:
    case StepResult::kPredictOnly:
      ++counters_.rejected_invalid;
      ++reject_run_;
      good_run_ = 0;
      health_ |= health_mask(kHealthInvalidSample);
      warn(kWarnReject, s.t_ns, "sample seq %u invalid (non-finite or beyond %.0f deg/s)", s.seq & 0xFFu,
           p_.max_abs_rate_dps);
      break;
  }
}

void Executive::update_mode() {
  if (mode_ == Mode::kInit) return;
  const bool silent = silent_run_ >= p_.silence_limit_samples;
  const bool rejecting = reject_run_ >= p_.reject_limit_samples;
  if (silent) health_ |= health_mask(kHealthSensorSilent);
  if (rejecting) health_ |= health_mask(kHealthRejecting);
  if (!degraded_ && (silent || rejecting)) {
    degraded_ = true;
    ++counters_.degraded_entries;
    warn(kWarnSilence, w_.clock->now(), "DEGRADED: %s", silent ? "sensor silent" : "persistent rejections");
  } else if (degraded_ && !silent && !rejecting && good_run_ >= p_.recover_good_samples) {
    degraded_ = false;
  }
  const Mode base = lifted_off_ ? Mode::kNavigate : Mode::kAlign;
  mode_ = degraded_ ? Mode::kDegraded : base;
}

void Executive::publish(hal::MonoNs now) {
  hal::EstimateMessage& m = last_msg_;
  m.t_ns = sample_this_tick_ ? newest_sample_ns_ : now;
  m.tick = static_cast<std::uint32_t>(counters_.ticks);
  m.flight_time_s =
      lifted_off_ ? static_cast<double>(m.t_ns - liftoff_ns_) / kNsPerS : std::numeric_limits<double>::quiet_NaN();
  const Vec3 x = w_.filter->rate_dps();
  const Vec3 sg = w_.filter->sigma_dps();
  for (int i = 0; i < 3; ++i) {
    m.rate_dps[static_cast<std::size_t>(i)] = x[i];
    m.sigma_dps[static_cast<std::size_t>(i)] = sg[i];
  }
  m.mode = static_cast<std::uint8_t>(mode_);
  m.health = health_;
  m.visibility = visibility_;
  m.slips = sat32(counters_.slips);
  m.overruns = sat32(counters_.overruns);
  m.rejected_samples = sat32(counters_.rejected_total());
  const hal::GyroInputCounters& g = w_.gyro->counters();
  m.dropped_frames = sat32(g.dropped_overflow);
  m.has_sample = sample_this_tick_;
  m.start_ns = start_ns_;
  m.frames_read = static_cast<std::uint32_t>(g.frames_received);
  m.drain_frames = static_cast<std::uint32_t>(g.frames_received - drain_start_frames_);
  m.samples_polled = static_cast<std::uint32_t>(counters_.samples_received);
  const hal::Status st = w_.output->publish(m);
  if (st != hal::Status::kOk) {
    ++counters_.publish_errors;
    sticky_ |= health_mask(kHealthTxError);
    warn(kWarnTx, now, "publish failed: %s", hal::to_string(st));
  }
}

}  // namespace bins
