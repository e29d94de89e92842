#include "bins/sim/replay_candump.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>

#include "bins/core/mode.hpp"
#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/protocol/can_estimate_output.hpp"
#include "bins/protocol/can_gyro_input.hpp"
#include "bins/protocol/codec.hpp"
#include "bins/visibility/flag_source.hpp"

namespace bins::sim {

hal::Status ReplayClock::sleep_until(hal::MonoNs deadline) {
  ++c_.sleeps;
  const hal::MonoNs wake = deadline + late_ns_;
  late_ns_ = 0;
  if (wake <= now_) {
    ++c_.past_deadlines;
  } else {
    now_ = wake;
  }
  return hal::Status::kOk;
}

ReplayCanIface::ReplayCanIface(ReplayClock& clock, std::vector<hal::CanFrame> rx, std::int64_t period_ns,
                               std::size_t first)
    : clock_(clock), rx_(std::move(rx)), period_ns_(period_ns), i_(std::min(first, rx_.size())) {}

void ReplayCanIface::begin_tick(const TickScript& s) {
  s_ = s;
  limit_ = std::max(i_, std::min(s.drain_begin, rx_.size()));
  drain_ = false;
  sent_this_tick_ = 0;
}

void ReplayCanIface::enter_drain() {
  drain_ = true;
  limit_ = std::max(i_, std::min(s_.end, rx_.size()));
}

hal::Status ReplayCanIface::after_limit() const {
  return drain_ && s_.input_error ? hal::Status::kDown : hal::Status::kEmpty;
}

hal::Status ReplayCanIface::receive(hal::CanFrame& out) {
  if (i_ >= limit_) return after_limit();
  out = rx_[i_++];
  out.t_ns -= s_.time_step_ns;
  ++c_.rx_frames;
  if (out.error) ++c_.error_frames;
  return hal::Status::kOk;
}

hal::Status ReplayCanIface::wait_readable(hal::MonoNs) { return i_ < limit_ ? hal::Status::kOk : after_limit(); }

hal::Status ReplayCanIface::send(const hal::CanFrame& frame) {
  if (sent_this_tick_ == 0 && s_.overrun) clock_.advance(period_ns_ + 1);
  if (s_.refuse && sent_this_tick_ >= s_.accept_frames) {
    ++sent_this_tick_;
    ++c_.tx_full;
    return hal::Status::kTxFull;
  }
  ++sent_this_tick_;
  hal::CanFrame f = frame;
  f.t_ns = clock_.now();
  sent_.push_back(f);
  ++c_.tx_frames;
  return hal::Status::kOk;
}

std::vector<hal::CanFrame> ReplayCanIface::take_sent() {
  std::vector<hal::CanFrame> out;
  out.swap(sent_);
  return out;
}

namespace {

using protocol::CandumpRecord;
using protocol::CanParams;

// One tick's frames as bins-fw published them (log order).
struct LiveTick {
  std::uint64_t n = 0;
  std::vector<hal::CanFrame> frames;
  std::size_t first_index = 0;  // log index of the first frame
  bool has_record = false;
  protocol::TickPayload rec{};
};

struct Live {
  std::string iface;
  std::vector<LiveTick> ticks;                                           // increasing n
  std::vector<std::pair<std::uint64_t, protocol::StartPayload>> starts;  // (tick, record)
  std::vector<hal::CanFrame> rx;                                         // what the firmware read, logged times
  std::vector<std::size_t> rx_index;                                     // their log indices
};

bool is_rx(const hal::CanFrame& f, const CanParams& c) {
  return f.error || (!f.extended && (f.id == c.gyro_id || f.id == c.command_id));
}

bool is_tx(const hal::CanFrame& f, const CanParams& c) {
  if (f.error || f.extended) return false;
  for (std::uint32_t id : {c.rate_id, c.sigma_id, c.status_id, c.counters_id, c.tick_id, c.start_id}) {
    if (f.id == id) return true;
  }
  return false;
}

bool decode_start_frame(const hal::CanFrame& f, const CanParams& c, protocol::StartPayload& out) {
  return !f.error && !f.extended && f.id == c.start_id &&
         protocol::decode_start(f.data.data(), f.dlc, out) == protocol::DecodeStatus::kOk;
}

// Tick number of a group: its record's 12-bit counter after the last
// recorded tick, else the next number congruent to its 4-bit counter.
std::uint64_t tick_number(const LiveTick& t, std::uint64_t last_n, std::uint64_t last_rec_n, const CanParams& c) {
  if (t.has_record) {
    std::uint64_t d = (t.rec.tick - last_rec_n) & 0xFFFu;
    if (d == 0) d = 4096;
    return last_rec_n + d;
  }
  for (const hal::CanFrame& f : t.frames) {
    protocol::EstimatePayload e;
    if (f.id == c.rate_id && protocol::decode_rate(f.data.data(), f.dlc, e) == protocol::DecodeStatus::kOk) {
      return last_n + ((e.counter - last_n - 1) & 0xFu) + 1;
    }
  }
  return last_n + 1;
}

Live read_live(const std::vector<CandumpRecord>& log, const CanParams& c) {
  Live L;
  for (const CandumpRecord& r : log) {
    protocol::StartPayload sp;
    if (decode_start_frame(r.frame, c, sp)) {
      L.iface = r.iface.data();
      break;
    }
  }
  LiveTick cur;
  bool open = false;
  std::uint64_t last_n = 0, last_rec_n = 0;
  auto close = [&] {
    if (!open) return;
    cur.n = tick_number(cur, last_n, last_rec_n, c);
    last_n = cur.n;
    if (cur.has_record) last_rec_n = cur.n;
    for (const hal::CanFrame& f : cur.frames) {
      protocol::StartPayload sp;
      if (decode_start_frame(f, c, sp)) L.starts.emplace_back(cur.n, sp);
    }
    L.ticks.push_back(std::move(cur));
    cur = LiveTick{};
    open = false;
  };
  for (std::size_t i = 0; i < log.size(); ++i) {
    const CandumpRecord& r = log[i];
    if (L.iface != r.iface.data()) continue;
    const hal::CanFrame& f = r.frame;
    if (is_rx(f, c)) {
      L.rx.push_back(f);
      L.rx_index.push_back(i);
      continue;
    }
    if (!is_tx(f, c)) continue;
    const bool only_start = open && cur.frames.size() == 1 && cur.frames[0].id == c.start_id;
    if (f.id == c.start_id || (f.id == c.rate_id && !only_start)) close();
    if (!open) {
      open = true;
      cur.first_index = i;
    }
    cur.frames.push_back(f);
    if (f.id == c.tick_id) {
      cur.has_record = protocol::decode_tick(f.data.data(), f.dlc, cur.rec) == protocol::DecodeStatus::kOk;
      close();
    }
  }
  close();
  return L;
}

void note(ExactReplayReport& r, const std::string& s) {
  if (r.notes.size() < 20) r.notes.push_back(s);
}

std::string fmt(const char* f, unsigned long long a, unsigned long long b = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

// Frames logged before the first recorded tick that the firmware did not
// read (they came before its socket existed): the rx position of its frame 0.
std::int64_t stream_base(const Live& L, ExactReplayReport& rep) {
  const auto first = std::find_if(L.ticks.begin(), L.ticks.end(), [](const LiveTick& t) { return t.has_record; });
  if (first == L.ticks.end()) return 0;
  const auto pre = static_cast<std::int64_t>(
      std::lower_bound(L.rx_index.begin(), L.rx_index.end(), first->first_index) - L.rx_index.begin());
  const std::int64_t base = pre - static_cast<std::int64_t>(first->rec.frames_read);
  if (base > 0) note(rep, fmt("%llu frame(s) logged before bins-fw's socket received anything: not replayed", base));
  if (base < 0) note(rep, fmt("the log lacks %llu frame(s) bins-fw read before its first record", -base));
  return base;
}

// The per-tick script from the records (see the header). Cumulative
// counters are unwrapped record to record; a tick without a record reads
// nothing (its successor's record covers its frames) and is refused when its
// frames stop short of a BinsTick.
std::vector<TickScript> build_scripts(const Live& L, std::uint64_t n_ticks, std::int64_t period_ns, std::int64_t base,
                                      ExactReplayReport& rep) {
  std::vector<const LiveTick*> by_n(n_ticks + 2, nullptr);
  for (const LiveTick& t : L.ticks) by_n[t.n] = &t;
  auto pos = [&](std::uint64_t frames) {
    const std::int64_t p = base + static_cast<std::int64_t>(frames);
    return static_cast<std::size_t>(std::clamp<std::int64_t>(p, 0, static_cast<std::int64_t>(L.rx.size())));
  };
  std::vector<TickScript> out(n_ticks);
  std::uint64_t F = 0, SL = 0, OV = 0, last_rec = 0, missing = 0;
  std::size_t si = 0;
  for (std::uint64_t n = 1; n <= n_ticks; ++n) {
    TickScript& s = out[n - 1];
    s.tick = n;
    while (si + 1 < L.starts.size() && L.starts[si + 1].first <= n) ++si;
    s.generation = L.starts[si].second.time_base;
    s.time_step_ns = static_cast<std::int64_t>(L.starts[si].second.start_us - L.starts[0].second.start_us) * 1000;
    const LiveTick* t = by_n[n];
    s.accept_frames = t != nullptr ? t->frames.size() : 0;
    const LiveTick* next = by_n[n + 1];
    s.refuse = next != nullptr && next->has_record ? next->rec.tx_failed : (t == nullptr || !t->has_record);
    if (t == nullptr || !t->has_record) {
      s.end = s.drain_begin = pos(F);
      ++missing;
      continue;
    }
    const protocol::TickPayload& rc = t->rec;
    const std::uint64_t Fn = F + ((rc.frames_read - F) & 0xFFFu);
    const std::uint64_t SLn = SL + ((rc.slips - SL) & 0xFFFu);
    const std::uint64_t OVn = OV + ((rc.overruns - OV) & 0x3u);
    if (rc.drain_frames >= 255) note(rep, fmt("tick %llu: drain count saturated (255 frames)", n));
    s.end = pos(Fn);
    s.drain_begin = pos(Fn - std::min<std::uint64_t>(rc.drain_frames, Fn - F));
    s.slip_ns = static_cast<std::int64_t>(SLn - SL) * period_ns;
    s.input_error = rc.input_error;
    if (OVn != OV && n >= 2) {  // overruns are counted at the end of the cycle: the previous tick's
      if (last_rec + 1 != n) note(rep, fmt("overrun between ticks %llu and %llu: placed on the later", last_rec, n));
      out[n - 2].overrun = true;
    }
    F = Fn, SL = SLn, OV = OVn, last_rec = n;
  }
  if (missing > 0)
    note(rep, fmt("%llu tick(s) without a record (publish refused or not logged): approximated", missing));
  return out;
}

// Compares one tick's logged frames with the replay's, by id.
void compare_tick(const LiveTick* live, const std::vector<hal::CanFrame>& sent, ExactReplayReport& r) {
  if (live == nullptr && sent.empty()) return;
  if (live == nullptr || live->frames.empty()) {
    ++r.replay_only;
    r.frames_replay_only += sent.size();
    return;
  }
  if (sent.empty()) {
    ++r.live_only;
    r.frames_live_only += live->frames.size();
    return;
  }
  ++r.compared;
  bool differ = false;
  for (const hal::CanFrame& lf : live->frames) {
    auto it = std::find_if(sent.begin(), sent.end(), [&](const hal::CanFrame& f) { return f.id == lf.id; });
    if (it == sent.end()) {
      ++r.frames_live_only;
      differ = true;
    } else if (it->dlc != lf.dlc || !std::equal(lf.data.begin(), lf.data.begin() + lf.dlc, it->data.begin())) {
      ++r.frames_differing;
      differ = true;
    } else {
      ++r.frames_compared;
    }
  }
  for (const hal::CanFrame& f : sent) {
    if (std::none_of(live->frames.begin(), live->frames.end(),
                     [&](const hal::CanFrame& lf) { return lf.id == f.id; })) {
      ++r.frames_replay_only;
    }
  }
  if (differ) {
    ++r.mismatches;
    if (r.mismatch_ticks.size() < 10) r.mismatch_ticks.push_back(live->n);
  }
}

// The firmware's socket dropped frames (kernel receive queue overflow) that
// the log holds: the replay reads frames bins-fw never saw. Seen when the
// logged DroppedFrames runs ahead of the replay's (which counts only the
// drops it reproduces, the input ring's).
void check_dropped(const LiveTick* live, const std::vector<hal::CanFrame>& sent, std::uint32_t counters_id, bool& noted,
                   ExactReplayReport& r) {
  if (live == nullptr || noted) return;
  auto dropped = [&](const std::vector<hal::CanFrame>& fs, std::uint32_t& out) {
    for (const hal::CanFrame& f : fs) {
      protocol::CountersPayload c;
      if (f.id == counters_id && protocol::decode_counters(f.data.data(), f.dlc, c) == protocol::DecodeStatus::kOk) {
        out = c.dropped_frames;
        return true;
      }
    }
    return false;
  };
  std::uint32_t live_d = 0, rep_d = 0;
  if (dropped(live->frames, live_d) && dropped(sent, rep_d) && live_d > rep_d) {
    note(r, fmt("tick %llu: bins-fw's socket dropped %llu frame(s) the log holds (receive queue overflow): not "
                "exact from there",
                live->n, live_d - rep_d));
    noted = true;
  }
}

std::unique_ptr<visibility::VisibilityFlagSource> make_flags(const Params& p, hal::UtcNs utc, ExactReplayReport& r) {
  if (!p.visibility.enabled) return nullptr;
  std::vector<std::string> tles;
  std::string err;
  if (!visibility::read_tle_files(p.visibility, tles, err)) {
    r.error = "visibility: " + err;
    return nullptr;
  }
  auto flags = std::make_unique<visibility::VisibilityFlagSource>();
  const visibility::InitReport rep = flags->init(p.visibility, tles, utc);
  if (!rep.ok) {
    r.error = "visibility: " + rep.error;
    return nullptr;
  }
  note(r, "visibility flags recomputed from the TLE files at the replay's tick times");
  return flags;
}

// Lift-offs the log cannot show: the discrete input (GPIO, not on the bus)
// and the simulation's time trigger (evaluated at the replay's tick times).
void note_liftoff_source(const Live& L, const Params& p, ExactReplayReport& r) {
  bool command = false, navigate = false;
  for (const hal::CanFrame& f : L.rx) {
    hal::Command c = hal::Command::kNone;
    command = command || (!f.error && f.id == p.can.command_id &&
                          protocol::decode_command(f.data.data(), f.dlc, c) == protocol::DecodeStatus::kOk &&
                          c == hal::Command::kLiftoff);
  }
  for (const LiveTick& t : L.ticks) {
    for (const hal::CanFrame& f : t.frames) {
      protocol::StatusPayload st;
      navigate = navigate || (f.id == p.can.status_id &&
                              protocol::decode_status(f.data.data(), f.dlc, st) == protocol::DecodeStatus::kOk &&
                              st.mode == static_cast<std::uint8_t>(Mode::kNavigate));
    }
  }
  if (navigate && !command && p.executive.liftoff_time_s < 0.0) {
    note(r, "bins-fw lifted off without a lift-off command on the bus (the discrete input?): give --liftoff-s");
  }
  if (p.executive.liftoff_time_s >= 0.0) {
    note(r, "executive.liftoff_time_s (simulation) is applied at the replay's tick times");
  }
}

protocol::CandumpRecord record_of(const hal::CanFrame& f, const std::string& iface) {
  protocol::CandumpRecord c;
  c.t_ns = f.t_ns;
  c.frame = f;
  std::snprintf(c.iface.data(), c.iface.size(), "%s", iface.c_str());
  return c;
}

}  // namespace

bool has_replay_records(const std::vector<CandumpRecord>& log, const CanParams& can) {
  protocol::StartPayload sp;
  return std::any_of(log.begin(), log.end(),
                     [&](const CandumpRecord& r) { return decode_start_frame(r.frame, can, sp); });
}

namespace {

// The log read and checked, the per-tick scripts, the executive's parameters.
struct Plan {
  Live live;
  std::vector<TickScript> scripts;
  std::int64_t base = 0;
  std::int64_t period_ns = 0;
  ExecutiveParams ep{};
};

bool plan_replay(const std::vector<CandumpRecord>& log, const Params& params, const ExactReplayOptions& opt, Plan& plan,
                 ExactReplayReport& rep) {
  plan.live = read_live(log, params.can);
  const Live& L = plan.live;
  if (L.starts.empty() || L.ticks.empty()) {
    rep.error =
        "no BinsStart/BinsTick records in the log (recorded before the firmware sent them, or candump "
        "started after bins-fw)";
    return false;
  }
  const protocol::StartPayload& s0 = L.starts.front().second;
  if (!s0.exact) note(rep, "BinsStart: the firmware stamped frames with its clock (no kernel timestamps): not exact");
  if (L.starts.size() > 1)
    note(rep, fmt("the receive time base stepped %llu time(s) (realtime clock steps)", L.starts.size() - 1));
  rep.start_ns = static_cast<std::int64_t>(s0.start_us) * 1000;
  rep.live_ticks = L.ticks.back().n;
  rep.rx_frames = L.rx.size();
  plan.period_ns = std::llround(params.executive.period_s * 1e9);
  plan.base = stream_base(L, rep);
  plan.scripts = build_scripts(L, rep.live_ticks, plan.period_ns, plan.base, rep);
  note_liftoff_source(L, params, rep);
  plan.ep = params.executive;
  if (!std::isnan(opt.liftoff_unix_s)) {
    plan.ep.liftoff_time_s = opt.liftoff_unix_s - static_cast<double>(rep.start_ns) / 1e9;
    plan.ep.liftoff_from_command = false;
    if (!(plan.ep.liftoff_time_s >= 0.0)) {
      rep.error = "the lift-off override is before the firmware started";
      return false;
    }
    note(rep, "lift-off override: logged lift-off commands ignored, the replay departs from the log there");
  }
  return true;
}

// The firmware's composition on the replay bus and clock, tick by tick.
void run_replay(Plan& plan, const Params& params, ExactReplayReport& rep) {
  const CanParams& c = params.can;
  ReplayClock clock(rep.start_ns);
  ReplayCanIface bus(clock, std::move(plan.live.rx), plan.period_ns,
                     static_cast<std::size_t>(std::max<std::int64_t>(plan.base, 0)));
  protocol::CanGyroInput gyro(bus, c);
  protocol::CanEstimateOutput out(bus, c);
  DrainPhaseInput drain(gyro, bus);
  FilterBank bank(params);
  if (!bank.ok()) {
    rep.error = bank.error();
    return;
  }
  const auto flags = make_flags(params, rep.start_ns, rep);
  if (!rep.error.empty()) return;
  ExecutiveWiring w;
  w.clock = &clock;
  w.gyro = &drain;
  w.sample_wait = &gyro;
  w.output = &out;
  w.filter = &bank.get(params.filter.kind);
  w.commands = &gyro.commands();
  w.flags = flags.get();
  Executive ex(plan.ep, w);
  if (ex.start_at(rep.start_ns) != ExecStatus::kOk) {
    rep.error = "executive failed to start (bad parameters)";
    return;
  }
  std::vector<const LiveTick*> by_n(rep.live_ticks + 1, nullptr);
  for (const LiveTick& t : plan.live.ticks) by_n[t.n] = &t;
  rep.estimates.reserve(plan.scripts.size());
  bool dropped_noted = false;
  for (const TickScript& s : plan.scripts) {
    bus.begin_tick(s);
    drain.begin_tick();
    clock.arm_lateness(s.slip_ns);
    (void)ex.tick();
    if (bus.position() != s.end) note(rep, fmt("tick %llu: the replay read up to frame %llu", s.tick, bus.position()));
    const std::vector<hal::CanFrame> sent = bus.take_sent();
    compare_tick(by_n[s.tick], sent, rep);
    check_dropped(by_n[s.tick], sent, c.counters_id, dropped_noted, rep);
    rep.estimates.push_back(ex.last_published());
    for (const hal::CanFrame& f : sent) rep.frames.push_back(record_of(f, plan.live.iface));
  }
  rep.ok = true;
}

}  // namespace

ExactReplayReport replay_candump_exact(const std::vector<CandumpRecord>& log, const Params& params,
                                       const ExactReplayOptions& opt) {
  ExactReplayReport rep;
  Plan plan;
  if (plan_replay(log, params, opt, plan, rep)) run_replay(plan, params, rep);
  return rep;
}

std::string summary_line(const ExactReplayReport& r) {
  char b[320];
  std::snprintf(b, sizeof b,
                "%llu ticks compared (%llu frames byte for byte), %llu mismatches (%llu frames differ), unmatched: "
                "%llu live without replay, %llu replay without live (frames: %llu, %llu)",
                static_cast<unsigned long long>(r.compared), static_cast<unsigned long long>(r.frames_compared),
                static_cast<unsigned long long>(r.mismatches), static_cast<unsigned long long>(r.frames_differing),
                static_cast<unsigned long long>(r.live_only), static_cast<unsigned long long>(r.replay_only),
                static_cast<unsigned long long>(r.frames_live_only),
                static_cast<unsigned long long>(r.frames_replay_only));
  return b;
}

}  // namespace bins::sim
