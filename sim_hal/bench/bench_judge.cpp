#include "bench_judge.hpp"

#include <bit>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bins/core/mode.hpp"

namespace bins::bench {
namespace {

constexpr const char* kAxis[3] = {"x", "y", "z"};

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}
std::string hexs(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%x", v);
  return buf;
}

struct Acc {
  std::vector<Check>& out;
  void le(std::string name, double fig, double lim, std::string unit, std::string what) {
    out.push_back(
        {std::move(name), std::move(what), fig, lim, std::move(unit), "<=", std::isfinite(fig) && fig <= lim});
  }
  void ge(std::string name, double fig, double lim, std::string unit, std::string what) {
    out.push_back(
        {std::move(name), std::move(what), fig, lim, std::move(unit), ">=", std::isfinite(fig) && fig >= lim});
  }
  void flag(std::string name, bool pass, std::string what) {
    out.push_back({std::move(name), std::move(what), pass ? 1.0 : 0.0, 1.0, "", "==", pass});
  }
};

bool in_windows(const Windows& w, double t) {
  for (const auto& x : w.fault)
    if (t >= x[0] && t < x[1]) return true;
  return false;
}

std::uint32_t health_bit_of(FaultKind k) {
  switch (k) {
    case FaultKind::kSilence: return kHealthSensorSilent;
    case FaultKind::kBadCrc:
    case FaultKind::kWrongDlc: return kHealthTransportError;
    case FaultKind::kNan: return kHealthInvalidSample;
    case FaultKind::kOutlier: return kHealthOutlierRejected;
    case FaultKind::kSeqGap:
    case FaultKind::kDuplicate: return kHealthSequenceError;
    case FaultKind::kNone: break;
  }
  return kNumHealthBits;
}

// Visibility flags against the bench-side schedule (scan of the firmware's own
// TLEs, stations and pair map): CAN VisibilityFlags per tick, the sensed flag
// lines per read, and the delay of every scheduled edge inside the run. Bits
// within schedule_tolerance_ms of one of their edges are not judged there.
void judge_schedule(Acc& a, const JudgeInput& in, const FlagSchedule& fs) {
  const Record& rec = in.record;
  const Limits& lim = in.scenario.limits;
  const double tol = lim.schedule_tolerance_ms * 1e-3;
  a.ge("visibility.mapped_bits", std::popcount(fs.mask), 1.0, "bits",
       "flag bits driven by a loaded (satellite, station) pair of the firmware's [visibility] map");
  if (fs.mask == 0 || !std::isfinite(rec.utc_at_t0_s)) return;
  auto utc = [&](double t_s) { return rec.utc_at_t0_s + t_s; };
  auto mismatch = [&](std::uint32_t got, std::uint32_t bits, double u) {
    const std::uint32_t diff = (got ^ fs.word_at(u)) & bits;
    for (std::uint32_t b = 0; b < 32; ++b)
      if ((diff >> b & 1u) && fs.edge_distance(b, u) > tol) return true;
    return false;
  };
  std::vector<const FwTick*> ticks;
  for (const FwTick& t : rec.ticks)
    if (t.has_status && std::isfinite(t.t_s)) ticks.push_back(&t);
  if (ticks.empty()) return;
  int can_bad = 0;
  for (const FwTick* t : ticks) can_bad += mismatch(t->visibility, fs.mask, utc(t->t_s));
  a.le("visibility.can_vs_schedule", can_bad, 0.0, "ticks",
       "CAN VisibilityFlags differ from the bench's schedule (more than " + fmt("%.0f", lim.schedule_tolerance_ms) +
           " ms from an edge)");

  std::uint32_t sensed = 0;
  for (const auto& l : in.scenario.flag_lines)
    if (l.bit < 32) sensed |= 1u << l.bit;
  sensed &= fs.mask;
  if (sensed != 0 && in.scenario.flags != FlagSenseMethod::kNone) {
    int gpio_bad = 0, n = 0;
    for (const FlagSample& f : rec.flags) {
      if (!f.ok) continue;
      ++n;
      gpio_bad +=
          mismatch(static_cast<std::uint32_t>(f.word), sensed & static_cast<std::uint32_t>(f.known), utc(f.t_s));
    }
    a.le("gpio.flags_vs_schedule", n > 0 ? gpio_bad : kNaN, 0.0, "reads",
         "flag lines differ from the bench's schedule (" + std::to_string(n) + " reads, lines of bits mask 0x" +
             hexs(sensed) + ")");
  }

  const auto edges = fs.edges(utc(ticks.front()->t_s) + tol, utc(ticks.back()->t_s) - tol);
  std::string list;
  double worst = edges.empty() ? kNaN : -kInf;
  for (const auto& e : edges) {
    double d = kInf;
    for (const FwTick* t : ticks) {
      const double u = utc(t->t_s);
      if (u < e.utc_s - tol) continue;
      if (((t->visibility >> e.bit) & 1u) == (e.rising ? 1u : 0u)) {
        d = u - e.utc_s;
        break;
      }
    }
    worst = std::max(worst, d);
    if (list.size() < 200)
      list += (list.empty() ? "" : ", ") + std::string("bit ") + std::to_string(e.bit) + (e.rising ? " on" : " off") +
              " at t=" + fmt("%.1f", e.utc_s - rec.utc_at_t0_s) + " s";
  }
  a.ge("visibility.schedule_edges", static_cast<double>(edges.size()), lim.min_schedule_edges, "edges",
       "scheduled flag edges inside the run" + (list.empty() ? std::string() : ": " + list));
  if (!edges.empty())
    a.le("visibility.edge_delay_max_ms", worst * 1e3, lim.flag_edge_delay_ms, "ms",
         "scheduled AOS/LOS -> first tick whose CAN VisibilityFlags show it");
}

}  // namespace

int Verdict::failed() const {
  return static_cast<int>(std::count_if(checks.begin(), checks.end(), [](const Check& c) { return !c.pass; }));
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

int sample_before(const Record& rec, double t_s) {
  // sent[] is in time order; binary search then walk back over silenced ones.
  auto it =
      std::upper_bound(rec.sent.begin(), rec.sent.end(), t_s, [](double t, const SentSample& s) { return t < s.t_s; });
  int i = static_cast<int>(it - rec.sent.begin()) - 1;
  while (i >= 0 && !rec.sent[static_cast<std::size_t>(i)].sent) --i;
  return i;
}

Windows fault_windows(const Scenario& sc, const Record& rec, double period_s) {
  Windows w;
  if (!std::isfinite(rec.liftoff_request_t_s)) return w;
  for (const auto& f : sc.faults) {
    const double t0 = rec.liftoff_request_t_s + f.at_flight_s;
    const double n = f.kind == FaultKind::kSilence ? f.count : std::max(1, f.count);
    w.fault.push_back({t0, t0 + n * period_s + sc.limits.settle_s});
  }
  return w;
}

Verdict judge(const JudgeInput& in) {
  const Scenario& sc = in.scenario;
  const Record& rec = in.record;
  const Limits& lim = sc.limits;
  const double period = in.executive.period_s;
  Verdict v;
  Acc a{v.checks};

  // --- run and link -----------------------------------------------------------------
  a.flag("run.completed", rec.abort_reason.empty(),
         rec.abort_reason.empty() ? "scenario played to the end" : rec.abort_reason);
  a.ge("link.firmware_frames", static_cast<double>(rec.bus.fw_frames), 1, "frames",
       "frames received with the firmware's identifiers");
  a.le("link.decode_errors", static_cast<double>(rec.bus.decode_errors), 0, "frames",
       "firmware frames with a bad CRC or DLC");
  a.le("link.error_frames", static_cast<double>(rec.bus.error_frames), 0, "frames",
       fmt("CAN error frames on the bench interface (bus-off %.0f, error-passive %.0f, controller %.0f)",
           static_cast<double>(rec.bus.bus_off), static_cast<double>(rec.bus.error_passive),
           static_cast<double>(rec.bus.controller_problems)));
  if (rec.ticks.size() < 2) return v;  // nothing else can be judged

  const Windows win = fault_windows(sc, rec, period);

  // --- cadence ------------------------------------------------------------------------
  // A stall of the machine delays a tick and the next one follows early: that
  // is cadence jitter (judged by the period percentiles), not a lost tick. So
  // missed ticks are deadlines with no tick over the whole run (elapsed
  // periods + 1 - ticks received), and counter jumps are ticks the firmware
  // published (its counter counts every tick it runs) that never arrived.
  std::vector<double> periods;
  int incomplete = 0, counter_jumps = 0;
  for (std::size_t i = 0; i < rec.ticks.size(); ++i) {
    const FwTick& t = rec.ticks[i];
    if (!(t.has_rate && t.has_sigma && t.has_status && t.has_counters)) ++incomplete;
    if (i == 0) continue;
    const FwTick& p = rec.ticks[i - 1];
    const double d = t.t_s - p.t_s;
    periods.push_back(d * 1e3);
    // The 4-bit counter wraps: the step is the one of its residues nearest the
    // elapsed periods (a long outage can lose 16 ticks and more).
    const int dc = (t.counter - p.counter + 16) % 16;
    const long k = dc + 16 * std::lround((d / period - dc) / 16.0);
    counter_jumps += static_cast<int>(std::labs(k - 1));
  }
  const double span_periods = std::round((rec.ticks.back().t_s - rec.ticks.front().t_s) / period);
  const double missed = std::max(0.0, span_periods + 1 - static_cast<double>(rec.ticks.size()));
  const double nominal_ms = period * 1e3;
  const double med = percentile(periods, 0.5);
  a.le("cadence.period_median_ms_error", std::fabs(med - nominal_ms), lim.period_tolerance_ms, "ms",
       fmt("median tick period %.3f ms (nominal %.1f ms)", med, nominal_ms));
  double p99_lim = lim.period_p99_ms;
  if (p99_lim <= 0) p99_lim = nominal_ms + (in.floor.measured ? in.floor.p99_us / 1e3 : 0.0) + 5.0;
  const double p99 = percentile(periods, 0.99);
  a.le("cadence.period_p99_ms", p99, p99_lim, "ms",
       fmt("p99 tick period; min %.2f ms, max %.2f ms", percentile(periods, 0), percentile(periods, 1)));
  const double n_ticks = static_cast<double>(rec.ticks.size());
  double allowed = lim.extra_missed_ticks;
  if (in.floor.measured && in.floor.n > 0)
    allowed += std::ceil(static_cast<double>(in.floor.missed) / in.floor.n * n_ticks);
  a.le("cadence.missed_ticks", missed, allowed, "ticks",
       fmt("deadlines without a tick: %.0f periods elapsed, %.0f ticks received (allowed: platform floor "
           "rate x ticks + %.0f)",
           span_periods + 1, n_ticks, lim.extra_missed_ticks));
  a.le("cadence.counter_jumps", counter_jumps, 0, "ticks",
       "ticks the firmware counted but the bench never received (tick counter steps over 1)");
  a.le("cadence.incomplete_ticks", incomplete, 0, "ticks", "ticks missing one of rate/sigma/status/counters");
  const double slips = static_cast<double>(rec.ticks.back().slips) - static_cast<double>(rec.ticks.front().slips);
  a.le("cadence.firmware_slips", slips, allowed, "ticks", "firmware's own slip counter over the run");

  // --- latency, accuracy -------------------------------------------------------------
  std::vector<double> lat_ms;
  const std::size_t n_stages = in.program.num_stages;
  std::vector<std::array<double, 3>> stage_max(n_stages, {0, 0, 0});
  std::vector<int> stage_n(n_stages, 0);
  int covered = 0, judged = 0;
  for (const FwTick& t : rec.ticks) {
    if (!t.valid || !t.has_rate) continue;
    const int si = sample_before(rec, t.t_s);
    if (si < 0) continue;
    const SentSample& s = rec.sent[static_cast<std::size_t>(si)];
    const bool perturbed = in_windows(win, t.t_s) || s.fault != FaultKind::kNone;
    if (!perturbed) lat_ms.push_back((t.t_s - s.t_s) * 1e3);
    const int st = in.program.stage_at(s.flight_time_s);
    if (st < 0 || perturbed) continue;
    const auto ust = static_cast<std::size_t>(st);
    if (s.flight_time_s - in.program.stages[ust].start_s < lim.settle_s) continue;
    if (s.flight_time_s > in.program.end_s) continue;
    ++stage_n[ust];
    for (int ax = 0; ax < 3; ++ax) {
      const double e = std::fabs(t.rate_dps[static_cast<std::size_t>(ax)] - s.truth_dps[static_cast<std::size_t>(ax)]);
      const double sg = t.sigma_dps[static_cast<std::size_t>(ax)];
      stage_max[ust][static_cast<std::size_t>(ax)] =
          std::isfinite(e) ? std::max(stage_max[ust][static_cast<std::size_t>(ax)], e) : kInf;
      ++judged;
      if (std::isfinite(e) && std::isfinite(sg) &&
          e <= 3.0 * std::max(sg, lim.sigma_resolution_dps) + 0.5 * lim.rate_resolution_dps)
        ++covered;
    }
  }
  a.le("latency.p99_ms", percentile(lat_ms, 0.99), lim.latency_p99_ms, "ms",
       fmt("gyro sample sent -> estimate received, n=%.0f, median %.2f ms", static_cast<double>(lat_ms.size()),
           percentile(lat_ms, 0.5)));
  a.le("latency.max_ms", percentile(lat_ms, 1.0), lim.latency_max_ms, "ms", "worst sample-to-estimate latency");
  for (std::size_t st = 0; st < n_stages; ++st) {
    if (st >= lim.band_dps.size()) break;
    for (int ax = 0; ax < 3; ++ax) {
      const std::string name = "accuracy.stage" + std::to_string(st) + "." + kAxis[ax] + ".settled_max";
      a.le(name, stage_n[st] > 0 ? stage_max[st][static_cast<std::size_t>(ax)] : kNaN, lim.band_dps[st], "deg/s",
           fmt("max |estimate - truth| over %.0f settled ticks of stage %.0f", stage_n[st], static_cast<double>(st)));
    }
  }
  a.ge("accuracy.sigma_coverage", judged > 0 ? static_cast<double>(covered) / judged : kNaN, lim.sigma_coverage_min,
       "fraction",
       fmt("settled errors within the published 3 sigma (sigma floored at %.4g, plus half the rate resolution %.4g "
           "deg/s)",
           lim.sigma_resolution_dps, lim.rate_resolution_dps));

  // --- modes and lift-off -----------------------------------------------------------
  const double treq = rec.liftoff_request_t_s;
  bool align_before = false, nav_before = false;
  double first_nav = kNaN;
  int off_nominal = 0;
  // After the bench stops sending, the firmware rightly degrades: judge modes
  // only while samples flow.
  double last_sent = 0;
  for (const auto& s : rec.sent)
    if (s.sent) last_sent = s.t_s;
  const double modes_until = last_sent + in.executive.silence_limit_samples * period;
  for (const FwTick& t : rec.ticks) {
    if (t.t_s > modes_until) break;
    if (!t.has_status) continue;
    const auto m = static_cast<Mode>(t.mode);
    if (!std::isfinite(treq) || t.t_s < treq) {
      if (m == Mode::kAlign) align_before = true;
      if (m == Mode::kNavigate) nav_before = true;
    } else {
      if (m == Mode::kNavigate && !std::isfinite(first_nav)) first_nav = t.t_s;
      if (std::isfinite(first_nav) && m != Mode::kNavigate && !in_windows(win, t.t_s)) ++off_nominal;
    }
  }
  a.flag("modes.align_on_pad", align_before, "ALIGN reported before the lift-off request");
  a.flag("modes.no_navigate_on_pad", !nav_before, "no NAVIGATE before the lift-off request");
  if (sc.liftoff != LiftoffMethod::kNone) {
    a.le("liftoff.latency_ms", std::isfinite(first_nav) ? (first_nav - treq) * 1e3 : kNaN, lim.liftoff_max_s * 1e3,
         "ms", "lift-off request -> first NAVIGATE status");
  }
  a.le("modes.navigate_held", off_nominal, 0, "ticks", "ticks not in NAVIGATE after lift-off, outside fault windows");

  // --- faults ------------------------------------------------------------------------
  for (std::size_t fi = 0; fi < sc.faults.size() && std::isfinite(treq); ++fi) {
    const FaultSpec& f = sc.faults[fi];
    const double t0 = treq + f.at_flight_s;
    const double dur = (f.kind == FaultKind::kSilence ? f.count : std::max(1, f.count)) * period;
    const std::string base = "fault" + std::to_string(fi) + "." + to_string(f.kind);
    const std::uint32_t bit = health_bit_of(f.kind);
    const bool degrade =
        f.kind == FaultKind::kSilence && f.count >= static_cast<int>(in.executive.silence_limit_samples);
    double first_bit = kNaN, first_deg = kNaN, recovered = kNaN, worst = 0;
    std::uint32_t rej0 = 0, rej1 = 0;
    bool have_rej0 = false;
    for (const FwTick& t : rec.ticks) {
      if (t.t_s < t0 - period) {
        rej0 = t.rejected;
        have_rej0 = true;
        continue;
      }
      if (t.t_s > t0 + dur + lim.settle_s + 1.0) break;
      rej1 = t.rejected;
      if (t.has_status && (t.health >> bit & 1u) && !std::isfinite(first_bit)) first_bit = t.t_s;
      if (t.has_status && t.mode == static_cast<std::uint8_t>(Mode::kDegraded) && !std::isfinite(first_deg))
        first_deg = t.t_s;
      if (std::isfinite(first_deg) && !std::isfinite(recovered) && t.t_s >= t0 + dur &&
          t.mode == static_cast<std::uint8_t>(Mode::kNavigate))
        recovered = t.t_s;
      const int si = sample_before(rec, t.t_s);
      if (t.valid && si >= 0) {
        const SentSample& s = rec.sent[static_cast<std::size_t>(si)];
        for (int ax = 0; ax < 3; ++ax)
          worst = std::max(
              worst, std::fabs(t.rate_dps[static_cast<std::size_t>(ax)] - s.truth_dps[static_cast<std::size_t>(ax)]));
      }
    }
    const double react_lim_ms = (dur + 3 * period) * 1e3;
    if (f.kind == FaultKind::kSilence) {
      const double lim_ms = (in.executive.silence_limit_samples + 2) * period * 1e3;
      if (degrade) {
        a.le(base + ".degraded_after_ms", std::isfinite(first_deg) ? (first_deg - t0) * 1e3 : kNaN, lim_ms, "ms",
             fmt("silence of %.0f samples -> DEGRADED (silence limit %.0f samples)", f.count,
                 in.executive.silence_limit_samples));
        a.le(base + ".sensor_silent_bit_ms", std::isfinite(first_bit) ? (first_bit - t0) * 1e3 : kNaN, lim_ms, "ms",
             "health bit sensor_silent raised");
        a.le(base + ".recovered_after_ms", std::isfinite(recovered) ? (recovered - (t0 + dur)) * 1e3 : kNaN,
             (in.executive.recover_good_samples + 3) * period * 1e3, "ms", "samples resume -> back to NAVIGATE");
      } else {
        a.flag(base + ".no_degrade", !std::isfinite(first_deg),
               fmt("silence of %.0f samples (< limit %.0f) must not degrade", f.count,
                   in.executive.silence_limit_samples));
      }
    } else {
      a.le(base + ".health_bit_ms", std::isfinite(first_bit) ? (first_bit - t0) * 1e3 : kNaN, react_lim_ms, "ms",
           std::string("health bit ") + health_bit_name(bit) + " raised after the fault");
      if (f.kind == FaultKind::kNan || f.kind == FaultKind::kOutlier) {
        a.ge(base + ".rejected_count", have_rej0 ? static_cast<double>(rej1) - rej0 : kNaN, f.count, "samples",
             "firmware's rejected-samples counter advanced by the faulty samples");
      }
      const std::size_t st = static_cast<std::size_t>(std::max(0, in.program.stage_at(f.at_flight_s)));
      const double band = st < lim.band_dps.size() ? lim.band_dps[st] : lim.band_dps.back();
      a.le(base + ".estimate_unaffected", worst, 3.0 * band, "deg/s",
           "max |estimate - truth| around the fault (no estimate from a bad sample)");
    }
  }

  // --- discrete outputs sensed from the bench side ------------------------------------
  if (sc.flags != FlagSenseMethod::kNone) {
    int bad_reads = 0, bad_consumer = 0, mism_flags = 0, mism_nav = 0, mism_healthy = 0, hb_changes = 0, hb_n = 0;
    std::string seen_consumer;
    const FlagSample* prev = nullptr;
    std::size_t ti = 0;
    for (const FlagSample& fs : rec.flags) {
      if (!fs.ok) {
        ++bad_reads;
        continue;
      }
      if (sc.flags == FlagSenseMethod::kDebugfs && fs.consumer != sc.expect_consumer) {
        ++bad_consumer;
        seen_consumer = fs.consumer;
      }
      while (ti + 1 < rec.ticks.size() && rec.ticks[ti + 1].t_s <= fs.t_s) ++ti;
      const FwTick& t = rec.ticks[ti];
      const FwTick& tn = rec.ticks[std::min(ti + 1, rec.ticks.size() - 1)];
      const FwTick& tp = rec.ticks[ti > 0 ? ti - 1 : 0];
      auto word_of = [&](const FwTick& x) {
        std::uint64_t w = x.visibility;
        if (x.mode == static_cast<std::uint8_t>(Mode::kNavigate)) w |= 1ull << 33;
        if ((x.health & kHealthFaultMask) == 0) w |= 1ull << 34;
        return w;
      };
      // Lines change when the firmware writes them, just before it publishes:
      // a sample may see the previous or next tick's word.
      const std::uint64_t known = fs.known & ~(1ull << 32);
      auto mism = [&](std::uint64_t mask) {
        const std::uint64_t m = known & mask;
        return (fs.word & m) != (word_of(t) & m) && (fs.word & m) != (word_of(tn) & m) &&
               (fs.word & m) != (word_of(tp) & m);
      };
      mism_flags += mism(0xFFFFFFFFull);
      mism_nav += mism(1ull << 33);
      mism_healthy += mism(1ull << 34);
      if (prev != nullptr && (fs.known >> 32 & 1u)) {
        ++hb_n;
        hb_changes += ((fs.word ^ prev->word) >> 32 & 1u) != 0;
      }
      prev = &fs;
    }
    const double n = static_cast<double>(rec.flags.size());
    a.ge("gpio.samples", n, 10, "reads", "bench-side reads of the firmware's output lines");
    a.le("gpio.read_errors", bad_reads, 0, "reads", "reads where a sensed line was not held as an output");
    a.le(
        "gpio.consumer_mismatch", bad_consumer, 0, "reads",
        "line holder is '" + sc.expect_consumer + "'" + (seen_consumer.empty() ? "" : ", saw '" + seen_consumer + "'"));
    a.le("gpio.visibility_vs_can", mism_flags, lim.flag_mismatch_max, "reads",
         "flag lines disagree with the CAN VisibilityFlags of the same tick");
    bool hb_sensed = false, nav_sensed = false, healthy_sensed = false;
    for (const auto& l : sc.flag_lines) {
      hb_sensed |= l.bit == 32;
      nav_sensed |= l.bit == 33;
      healthy_sensed |= l.bit == 34;
    }
    // Only lines the scenario maps are judged: an unmapped line is not a pass.
    if (nav_sensed) a.le("gpio.navigate_vs_mode", mism_nav, 0, "reads", "navigate line vs CAN Mode == NAVIGATE");
    if (healthy_sensed)
      a.le("gpio.healthy_vs_health", mism_healthy, 0, "reads", "healthy line vs CAN Health fault bits");
    if (hb_sensed)
      a.ge("gpio.heartbeat_toggle_fraction", hb_n > 0 ? static_cast<double>(hb_changes) / hb_n : kNaN, 0.5, "fraction",
           "heartbeat line changed between consecutive reads (toggles every tick)");
  }
  if (in.schedule != nullptr) judge_schedule(a, in, *in.schedule);
  return v;
}

}  // namespace bins::bench
