#include "fw_app.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bins/core/duration_histogram.hpp"
#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/protocol/can_estimate_output.hpp"
#include "bins/protocol/can_gyro_input.hpp"
#include "bins/visibility/flag_source.hpp"

namespace bins::app {

namespace {

class StderrWarnings final : public WarningSink {
 public:
  void warn(const char* m) override { std::fprintf(stderr, "bins-fw: warning: %s\n", m); }
};

using ull = unsigned long long;

const char* entry_name(FlightEntry e) {
  switch (e) {
    case FlightEntry::kNone: return "none";
    case FlightEntry::kLiftoff: return "liftoff";
    case FlightEntry::kResumed: return "resumed";
    case FlightEntry::kLiftoffUnknown: return "liftoff-unknown";
  }
  return "?";
}

void print_counters(const char* tag, const Executive& ex, const protocol::CanGyroInput& gyro,
                    const protocol::CanEstimateOutput& out, const hal::CanCounters& can) {
  const ExecutiveCounters& c = ex.counters();
  const hal::GyroInputCounters& g = gyro.counters();
  std::fprintf(stderr,
               "bins-fw: %s ticks=%llu mode=%s samples=%llu accepted=%llu rejected=%llu "
               "(invalid=%llu gate=%llu sequence=%llu) gaps=%llu slips=%llu overruns=%llu "
               "bad_crc=%llu bad_dlc=%llu unknown_id=%llu bus_errors=%llu rx_dropped=%llu "
               "commands=%llu commands_rejected=%llu published=%llu tx_full=%llu tx_down=%llu "
               "down_events=%llu reopens=%llu max_cycle_ms=%.3f max_lateness_ms=%.3f visibility=0x%08x "
               "flight_entry=%s restart_records_rejected=%llu restart_writes=%llu restart_write_errors=%llu\n",
               tag, (ull)c.ticks, to_string(ex.mode()), (ull)c.samples_received, (ull)c.samples_accepted,
               (ull)c.rejected_total(), (ull)c.rejected_invalid, (ull)c.rejected_gate, (ull)c.rejected_sequence,
               (ull)c.sequence_gaps, (ull)c.slips, (ull)c.overruns, (ull)g.bad_crc, (ull)g.bad_length,
               (ull)g.unknown_id, (ull)g.bus_errors, (ull)g.dropped_overflow, (ull)gyro.command_counters().accepted,
               (ull)gyro.command_counters().rejected, (ull)out.counters().published, (ull)out.counters().tx_full,
               (ull)out.counters().tx_down, (ull)can.down_events, (ull)can.reopens,
               static_cast<double>(c.max_cycle_ns) / 1e6, static_cast<double>(c.max_lateness_ns) / 1e6,
               static_cast<unsigned>(ex.last_published().visibility), entry_name(ex.flight_entry()),
               (ull)c.restart_records_rejected, (ull)c.restart_writes, (ull)c.restart_write_errors);
}

// The loop's own timing, for comparison with the platform's (cyclictest):
// wake-up lateness at each deadline (the executive's measurement) and sample
// (receive stamp) to publish. 10 us bins up to one period; static, no heap.
struct LoopTiming {
  DurationHistogram<4000> lateness{10'000}, to_publish{10'000};
  void print() const {
    auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1e3; };
    std::fprintf(stderr,
                 "bins-fw: timing ticks=%llu wake_lateness_us p50=%.0f p99=%.0f max=%.0f "
                 "sample_to_publish_us n=%llu p50=%.0f p99=%.0f max=%.0f (10 us bins)\n",
                 (ull)lateness.count(), us(lateness.quantile_ns(0.5)), us(lateness.quantile_ns(0.99)),
                 us(lateness.max_ns()), (ull)to_publish.count(), us(to_publish.quantile_ns(0.5)),
                 us(to_publish.quantile_ns(0.99)), us(to_publish.max_ns()));
  }
};

// Visibility flags ([visibility], enabled = true): schedule built at init.
// The object is large (fixed capacity): allocated once, here. nullptr with
// an empty error when visibility is off.
std::unique_ptr<visibility::VisibilityFlagSource> make_flags(const Params& params, hal::Clock& clock,
                                                             WarningSink& warnings, std::string& error) {
  if (!params.visibility.enabled) return nullptr;
  std::vector<std::string> tles;
  if (!visibility::read_tle_files(params.visibility, tles, error)) return nullptr;
  auto flags = std::make_unique<visibility::VisibilityFlagSource>();
  const visibility::InitReport rep = flags->init(params.visibility, tles, clock.utc_now(), &warnings);
  for (const std::string& m : rep.warnings) std::fprintf(stderr, "bins-fw: warning: visibility: %s\n", m.c_str());
  if (!rep.ok) {
    error = "visibility: " + rep.error;
    return nullptr;
  }
  return flags;
}

bool stop_requested(const RunOptions& opt) { return opt.stop != nullptr && *opt.stop != 0; }

}  // namespace

void apply_runtime(const protocol::RuntimeParams& rt) {
  if (rt.rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = static_cast<int>(rt.rt_priority);
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      std::fprintf(stderr, "bins-fw: warning: SCHED_FIFO priority %u not permitted (%s); normal scheduling\n",
                   rt.rt_priority, std::strerror(errno));
    }
  }
  if (rt.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "bins-fw: warning: mlockall failed (%s); memory not locked\n", std::strerror(errno));
  }
}

int run_firmware(const Params& params, const Backends& b, const RunOptions& opt) {
  if (b.clock == nullptr || b.can == nullptr) return 1;
  hal::Clock& clock = *b.clock;
  protocol::CanGyroInput gyro(*b.can, params.can);
  protocol::CanEstimateOutput out(*b.can, params.can);
  FilterBank bank(params);
  if (!bank.ok()) {
    std::fprintf(stderr, "bins-fw: %s\n", bank.error().c_str());
    return 2;
  }
  StderrWarnings warnings;
  std::string ferr;
  const std::unique_ptr<visibility::VisibilityFlagSource> flags = make_flags(params, clock, warnings, ferr);
  if (!ferr.empty()) {
    std::fprintf(stderr, "bins-fw: %s\n", ferr.c_str());
    return 2;
  }
  ExecutiveWiring w;
  w.clock = &clock;
  w.gyro = &gyro;
  w.sample_wait = &gyro;
  w.output = &out;
  w.filter = &bank.get(params.filter.kind);
  w.commands = &gyro.commands();
  w.discretes = b.discretes;
  w.flags = flags.get();
  w.warnings = &warnings;
  w.restart = b.restart;
  Executive ex(params.executive, w);
  // Origin on a whole microsecond of the bus logger's time base: BinsStart
  // then carries it exactly, and a candump -l log replays bit for bit.
  if (ex.start_at(protocol::aligned_start(clock.now(), *b.can)) != ExecStatus::kOk) {
    std::fprintf(stderr, "bins-fw: executive failed to start (bad parameters)\n");
    return 2;
  }

  static LoopTiming timing;
  const std::int64_t stats_ns = std::llround(params.runtime.stats_interval_s * 1e9);
  hal::MonoNs next_stats = clock.now() + stats_ns;
  if (opt.hooks != nullptr) opt.hooks->ready();
  for (std::uint64_t k = 0; !stop_requested(opt) && (opt.once == 0 || k < opt.once); ++k) {
    if (opt.reload != nullptr && *opt.reload != 0 && flags) {
      *opt.reload = 0;
      flags->request_reload();
    }
    (void)ex.tick();
    const hal::MonoNs published = clock.now();
    if (opt.hooks != nullptr) opt.hooks->on_tick(published);
    timing.lateness.add(ex.counters().last_lateness_ns);
    const hal::EstimateMessage& m = ex.last_published();
    if (m.has_sample) timing.to_publish.add(published - m.t_ns);
    if (stats_ns > 0 && published >= next_stats) {
      next_stats += stats_ns;
      print_counters("stats", ex, gyro, out, b.can->counters());
    }
  }
  if (opt.hooks != nullptr) opt.hooks->stopping();
  // A clean end closes the flight: the next start must not resume it.
  if (b.restart != nullptr && b.restart->clear() != hal::Status::kOk) {
    std::fprintf(stderr, "bins-fw: warning: restart record not removed (%s)\n",
                 std::strerror(b.restart->counters().last_errno));
  }
  print_counters("final", ex, gyro, out, b.can->counters());
  timing.print();
  return 0;
}

}  // namespace bins::app
