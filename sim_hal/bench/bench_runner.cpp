#include "bench_runner.hpp"

#include <time.h>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>

#include "bench_io.hpp"
#include "bins/protocol/codec.hpp"
#include "bins/sim/gyro_model.hpp"
#include "posix_clock.hpp"
#include "socketcan_iface.hpp"

namespace bins::bench {
namespace {

using protocol::DecodeStatus;

void nap_ns(std::int64_t ns) {
  timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
}

class Player {
 public:
  Player(const Scenario& sc, const Params& fw, const RunOptions& opt)
      : sc_(sc), fw_(fw), opt_(opt), period_ns_(static_cast<std::int64_t>(std::llround(fw.executive.period_s * 1e9))) {}

  Record run() {
    if (std::string p = interface_problem(opt_.iface); !p.empty()) return abort(p);
    hal_linux::SocketCanConfig cc;
    cc.interface = opt_.iface.c_str();
    cc.num_rx_ids = 0;  // everything: other senders are worth reporting
    cc.error_frames = true;
    bus_ = std::make_unique<hal_linux::SocketCanIface>(clock_, cc);
    if (bus_->open() != hal::Status::kOk)
      return abort("cannot open a raw CAN socket on '" + opt_.iface + "' (errno " +
                   std::to_string(bus_->counters().last_errno) + ": " + std::strerror(bus_->counters().last_errno) +
                   ")");
    std::string err;
    if (sc_.flags != FlagSenseMethod::kNone && !(flags_ = make_flag_sensor(sc_, err))) return abort(err);
    if (sc_.liftoff == LiftoffMethod::kExec || sc_.liftoff == LiftoffMethod::kGpio) {
      if (!(liftoff_ = make_liftoff_driver(sc_, err))) return abort(err);
    }
    // The model's time starts one period before the bench's t = 0 (its drift
    // term is singular at 0): its lift-off at pad_s + period is bench t = pad_s.
    SimParams sim = fw_.sim;
    sim.pad_s = sc_.pad_s + fw_.executive.period_s;
    model_ = std::make_unique<sim::GyroModel>(sim, fw_.program);
    model_->start_run(sc_.seed, 0);
    play();
    return std::move(rec_);
  }

 private:
  Record abort(const std::string& why) {
    rec_.abort_reason = why;
    std::fprintf(opt_.log, "bins-bench: %s\n", why.c_str());
    return std::move(rec_);
  }

  double now_s() { return static_cast<double>(clock_.now() - t0_ns_) * 1e-9; }

  void play() {
    const double end_s = sc_.pad_s + sc_.flight_s;
    const auto n = static_cast<std::int64_t>(std::floor(end_s / fw_.executive.period_s));
    t0_ns_ = clock_.now() + period_ns_;  // first sample at t = 0 one period from now
    rec_.utc_at_t0_s = static_cast<double>(clock_.utc_now() - clock_.now() + t0_ns_) * 1e-9;
    last_fw_s_ = 0;
    for (std::int64_t k = 0; k <= n && rec_.abort_reason.empty(); ++k) {
      wait_until(t0_ns_ + k * period_ns_);
      if (!rec_.abort_reason.empty()) break;
      const double t = static_cast<double>(k * period_ns_) * 1e-9;
      if (!std::isfinite(rec_.liftoff_request_t_s) && t >= sc_.pad_s) request_liftoff();
      send_sample(k, t);
      if (flags_) rec_.flags.push_back(flags_->read(now_s()));
      if (liftoff_) liftoff_->poll(t);
      watchdogs(t);
      if (opt_.progress && k % 25 == 0 && k > 0) progress(t);
    }
    if (rec_.abort_reason.empty()) wait_until(clock_.now() + 500'000'000);  // drain the last ticks
    rec_.end_t_s = now_s();
  }

  void progress(double t) {
    const FwTick* last = rec_.ticks.empty() ? nullptr : &rec_.ticks.back();
    std::fprintf(opt_.log, "bins-bench: t=%6.1f s  sent %zu  ticks %zu  mode %d  health 0x%05x  err-frames %llu\n", t,
                 rec_.sent.size(), rec_.ticks.size(), last ? last->mode : -1, last ? last->health : 0,
                 static_cast<unsigned long long>(rec_.bus.error_frames));
  }

  void watchdogs(double t) {
    const Limits& l = sc_.limits;
    if (rec_.bus.fw_frames == 0) {
      if (rec_.bus.error_frames > 0 && t >= l.error_frame_abort_s) {
        char b[400];
        std::snprintf(b, sizeof b,
                      "%llu CAN error frames on '%s' (bus-off %llu, error-passive %llu, controller/protocol %llu) and "
                      "no firmware frame in %.1f s: bitrate mismatch with the firmware's bus, or a wiring/termination "
                      "fault",
                      static_cast<unsigned long long>(rec_.bus.error_frames), opt_.iface.c_str(),
                      static_cast<unsigned long long>(rec_.bus.bus_off),
                      static_cast<unsigned long long>(rec_.bus.error_passive),
                      static_cast<unsigned long long>(rec_.bus.controller_problems), t);
        rec_.abort_reason = b;
      } else if (t >= l.startup_timeout_s) {
        char b[400];
        std::snprintf(b, sizeof b,
                      "no firmware answering: no frame with ids 0x%03X/0x%03X/0x%03X/0x%03X on '%s' within %.1f s "
                      "(%zu gyro samples sent, tx-full %llu; other frames seen %llu, error frames %llu)",
                      fw_.can.rate_id, fw_.can.sigma_id, fw_.can.status_id, fw_.can.counters_id, opt_.iface.c_str(), t,
                      rec_.sent.size(), static_cast<unsigned long long>(rec_.bus.tx_full),
                      static_cast<unsigned long long>(rec_.bus.other_frames),
                      static_cast<unsigned long long>(rec_.bus.error_frames));
        rec_.abort_reason = b;
      }
    } else if (t - last_fw_s_ > 2.0) {
      char b[200];
      std::snprintf(b, sizeof b, "firmware stopped answering: last frame at t=%.2f s, now t=%.2f s", last_fw_s_, t);
      rec_.abort_reason = b;
    }
    if (!rec_.abort_reason.empty()) std::fprintf(opt_.log, "bins-bench: %s\n", rec_.abort_reason.c_str());
  }

  void request_liftoff() {
    rec_.liftoff_request_t_s = now_s();
    std::string err;
    if (sc_.liftoff == LiftoffMethod::kCanCommand) {
      hal::CanFrame f;
      f.id = fw_.can.command_id;
      f.dlc = static_cast<std::uint8_t>(protocol::encode_command(hal::Command::kLiftoff, f.data.data(), f.data.size()));
      send(f);
    } else if (liftoff_ && !liftoff_->trigger(err)) {
      rec_.abort_reason = err;
    }
    if (opt_.progress) std::fprintf(opt_.log, "bins-bench: lift-off requested at t=%.3f s\n", rec_.liftoff_request_t_s);
  }

  // Which fault, if any, applies to the sample at flight time ft.
  const FaultSpec* fault_at(double ft) const {
    const double p = fw_.executive.period_s;
    for (const auto& f : sc_.faults) {
      const double span = (f.kind == FaultKind::kSeqGap || f.kind == FaultKind::kDuplicate) ? 1 : f.count;
      if (ft >= f.at_flight_s - 1e-9 && ft < f.at_flight_s + span * p - 1e-9) return &f;
    }
    return nullptr;
  }

  void send_sample(std::int64_t k, double t) {
    const sim::GyroTruthSample g = model_->sample(t + fw_.executive.period_s);  // power-on time > 0
    SentSample s;
    s.flight_time_s = g.flight_time_s;  // the truth lifts off at the request time
    for (std::size_t a = 0; a < 3; ++a) {
      s.truth_dps[a] = g.truth_dps[static_cast<Eigen::Index>(a)];
      s.measured_dps[a] = g.measured_dps[static_cast<Eigen::Index>(a)];
    }
    const FaultSpec* f = std::isfinite(rec_.liftoff_request_t_s) ? fault_at(s.flight_time_s) : nullptr;
    protocol::GyroPayload p;
    p.rate_dps = s.measured_dps;
    if (f != nullptr) {
      s.fault = f->kind;
      if (f->kind == FaultKind::kSeqGap && !gap_done_[f]) {
        seq_ = static_cast<std::uint8_t>(seq_ + f->count);
        gap_done_[f] = true;
      }
    }
    p.seq = seq_;
    s.seq = seq_;
    hal::CanFrame fr;
    fr.id = fw_.can.gyro_id;
    switch (s.fault) {
      case FaultKind::kNan: p.rate_dps[0] = std::numeric_limits<double>::quiet_NaN(); break;
      case FaultKind::kOutlier:
        for (double& r : p.rate_dps) r += f->magnitude_dps;
        break;
      case FaultKind::kBadCrc:
        for (double& r : p.rate_dps) r = 100.0;  // a wild value: visible if ever used
        break;
      default: break;
    }
    fr.dlc = static_cast<std::uint8_t>(protocol::encode_gyro(p, fr.data.data(), fr.data.size()));
    if (s.fault == FaultKind::kBadCrc) fr.data[7] ^= 0x5A;
    if (s.fault == FaultKind::kWrongDlc) fr.dlc = 7;
    s.sent = s.fault != FaultKind::kSilence;
    // Taken just before the write: on a one-CPU machine the firmware may run
    // (and answer) before this process resumes after it.
    s.t_s = now_s();
    if (s.sent) {
      send(fr);
      if (s.fault == FaultKind::kDuplicate) send(fr);
      ++seq_;
    }
    (void)k;
    rec_.sent.push_back(s);
  }

  void send(const hal::CanFrame& f) {
    const hal::Status st = bus_->send(f);
    if (st == hal::Status::kTxFull) ++rec_.bus.tx_full;
    else if (st != hal::Status::kOk) ++rec_.bus.tx_errors;
  }

  // Drains the bus until the absolute deadline, napping 1 ms between polls
  // (frame times come from kernel timestamps, not from when we read them).
  void wait_until(std::int64_t deadline_ns) {
    for (;;) {
      drain();
      const std::int64_t left = deadline_ns - clock_.now();
      if (left <= 0) return;
      if (left > 1'500'000) nap_ns(1'000'000);
      else {
        clock_.sleep_until(deadline_ns);
        drain();
        return;
      }
    }
  }

  void drain() {
    hal::CanFrame f;
    for (int i = 0; i < 256; ++i) {
      const hal::Status st = bus_->receive(f);
      if (st == hal::Status::kEmpty) break;
      if (st == hal::Status::kDown || st == hal::Status::kNoDevice) {
        if (rec_.abort_reason.empty())
          rec_.abort_reason =
              "interface '" + opt_.iface + "' went " + (st == hal::Status::kDown ? "down" : "away") + " during the run";
        break;
      }
      if (st != hal::Status::kOk) break;
      on_frame(f);
    }
    const auto& c = bus_->counters();
    rec_.bus.error_frames = c.error_frames;
    rec_.bus.bus_off = c.bus_off;
    rec_.bus.error_passive = c.error_passive;
    rec_.bus.controller_problems = c.controller_problems;
  }

  FwTick& tick_for(std::uint8_t counter, double t, bool first_frame_of_tick, bool FwTick::*has) {
    if (rec_.ticks.empty() || first_frame_of_tick || rec_.ticks.back().counter != counter || rec_.ticks.back().*has) {
      FwTick nt;
      nt.t_s = t;
      nt.t_read_s = t_read_;
      nt.counter = counter;
      rec_.ticks.push_back(nt);
    }
    return rec_.ticks.back();
  }

  void on_frame(const hal::CanFrame& f) {
    if (f.error) return;  // counted by the backend
    const double t = static_cast<double>(f.t_ns - t0_ns_) * 1e-9;
    const double t_read = now_s();
    const auto& ids = fw_.can;
    if (f.id == ids.gyro_id || f.id == ids.command_id) {
      ++rec_.bus.own_echo;
      return;
    }
    const bool record = f.id == ids.tick_id || f.id == ids.start_id;  // replay records: not judged here
    const bool ours = f.id == ids.rate_id || f.id == ids.sigma_id || f.id == ids.status_id || f.id == ids.counters_id;
    if (record && !f.extended) {
      ++rec_.bus.fw_frames;
      return;
    }
    if (!ours || f.extended) {
      ++rec_.bus.other_frames;
      return;
    }
    ++rec_.bus.fw_frames;
    last_fw_s_ = std::max(last_fw_s_, t_read);
    t_read_ = t_read;
    if (f.id == ids.rate_id) {
      protocol::EstimatePayload e;
      if (protocol::decode_rate(f.data.data(), f.dlc, e) != DecodeStatus::kOk) return bad();
      FwTick& tk = tick_for(e.counter, t, true, &FwTick::has_rate);
      tk.has_rate = true;
      tk.rate_dps = e.rate_dps;
    } else if (f.id == ids.sigma_id) {
      protocol::EstimatePayload e;
      if (protocol::decode_sigma(f.data.data(), f.dlc, e) != DecodeStatus::kOk) return bad();
      FwTick& tk = tick_for(e.counter, t, false, &FwTick::has_sigma);
      tk.has_sigma = true;
      tk.sigma_dps = e.sigma_dps;
      tk.valid = e.valid;
    } else if (f.id == ids.status_id) {
      protocol::StatusPayload s;
      if (protocol::decode_status(f.data.data(), f.dlc, s) != DecodeStatus::kOk) return bad();
      FwTick& tk = tick_for(s.counter, t, false, &FwTick::has_status);
      tk.has_status = true;
      tk.mode = s.mode;
      tk.health = s.health;
      tk.visibility = s.visibility;
    } else {
      protocol::CountersPayload c;
      if (protocol::decode_counters(f.data.data(), f.dlc, c) != DecodeStatus::kOk) return bad();
      if (rec_.ticks.empty()) return;  // no counter in this frame: belongs to the current tick
      FwTick& tk = rec_.ticks.back();
      tk.has_counters = true;
      tk.slips = c.slips;
      tk.overruns = c.overruns;
      tk.rejected = c.rejected_samples;
      tk.dropped = c.dropped_frames;
    }
  }
  void bad() { ++rec_.bus.decode_errors; }

  const Scenario& sc_;
  const Params& fw_;
  const RunOptions& opt_;
  const std::int64_t period_ns_;
  hal_linux::PosixClock clock_;
  std::unique_ptr<hal_linux::SocketCanIface> bus_;
  std::unique_ptr<FlagSensor> flags_;
  std::unique_ptr<LiftoffDriver> liftoff_;
  std::unique_ptr<sim::GyroModel> model_;
  std::map<const FaultSpec*, bool> gap_done_;
  std::int64_t t0_ns_ = 0;
  double last_fw_s_ = 0;
  double t_read_ = 0;
  std::uint8_t seq_ = 0;
  Record rec_;
};

}  // namespace

Record run_scenario(const Scenario& sc, const Params& fw, const RunOptions& opt) {
  Player p(sc, fw, opt);
  return p.run();
}

}  // namespace bins::bench
