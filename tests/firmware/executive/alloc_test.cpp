// No heap after init: thousands of ticks of the whole flight loop (the
// executive's tick driver with its capture window and phase lock, every
// filter, the visibility flags with a sliced refresh, faults) on both paths
// bins-fw runs: the direct sim input and the CAN path (CanGyroInput ->
// executive -> CanEstimateOutput over the sim bus), under an
// allocation-counting hook (global operator new/malloc interposition) and
// Eigen's EIGEN_RUNTIME_NO_MALLOC.
// Two builds of this file: bins_alloc_test links the flight libraries exactly
// as shipped (build type's optimisation, NDEBUG); bins_alloc_eigen_test
// recompiles them at the same optimisation without NDEBUG so Eigen's
// assertion is live (BINS_ALLOC_EIGEN_LIVE; host tree only, CMakeLists.txt
// says why). The negative controls prove that each net does catch an
// allocation.
#include <gtest/gtest.h>
#include <unistd.h>
#include <Eigen/Dense>

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <type_traits>

#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/sim/alloc_hook.hpp"
#include "bins/sim/sim_clock.hpp"
#include "bins/sim/sim_gyro_input.hpp"
#include "bins/sim/sim_restart_store.hpp"
#include "bins/sim/sim_rig.hpp"
#include "bins/visibility/constellation.hpp"
#include "bins/visibility/flag_source.hpp"
#include "bins/visibility/schedule.hpp"

#if defined(BINS_ALLOC_EIGEN_LIVE) && defined(NDEBUG)
#error "the Eigen variant must be compiled without NDEBUG so eigen_assert is live"
#endif

namespace bins {
namespace {

// Fixed ring of the last published messages: what a static recorder looks like.
class RingOutput final : public hal::EstimateOutput {
 public:
  hal::Status publish(const hal::EstimateMessage& m) override {
    ring_[n_++ % ring_.size()] = m;
    ++c_.published;
    return hal::Status::kOk;
  }
  const hal::EstimateOutputCounters& counters() const override { return c_; }

 private:
  std::array<hal::EstimateMessage, 64> ring_{};
  std::size_t n_ = 0;
  hal::EstimateOutputCounters c_{};
};

class BufferWarnings final : public WarningSink {
 public:
  void warn(const char* m) override {
    std::strncpy(last_, m, sizeof last_ - 1);
    ++n;
  }
  int n = 0;

 private:
  char last_[256] = {};
};

int* volatile g_sink = nullptr;

// Wraps a filter; with `allocate` set, its step() allocates (the test-only path).
class AllocatingFilter final : public RateFilter {
 public:
  explicit AllocatingFilter(RateFilter& f) : f_(f) {}
  FilterKind kind() const override { return f_.kind(); }
  void reset() override { f_.reset(); }
  void on_liftoff(double t) override { f_.on_liftoff(t); }
  StepResult step(const FilterInput& in) override {
    if (allocate) {
      // Kept in a global so the compiler cannot elide the new/delete pair.
      g_sink = new int(1);
      delete g_sink;
    }
    return f_.step(in);
  }
  Vec3 rate_dps() const override { return f_.rate_dps(); }
  Mat3 rate_covariance_dps2() const override { return f_.rate_covariance_dps2(); }
  bool aligned() const override { return f_.aligned(); }
  bool reopened_last_step() const override { return f_.reopened_last_step(); }
  const FilterCounters& counters() const override { return f_.counters(); }
  bool liftoff_alignment(AlignmentState& out) const override { return f_.liftoff_alignment(out); }
  void resume_in_flight(const FlightResume& r) override { f_.resume_in_flight(r); }
  bool allocate = false;

 private:
  RateFilter& f_;
};

namespace bv = bins::visibility;

// Visibility flags in the loop: a Walker 24/3/1 constellation seen from two
// stations, a schedule that is refreshed (sliced) during the run because its
// horizon is short, and a TLE update (file replaced, then request_reload():
// read, parsed, scheduled in slices and swapped in during the run). Large
// object: static storage, built at init.
bv::VisibilityFlagSource g_flags;
double g_epoch_s = 0.0;
bv::Tle g_tl[bv::kMaxSatellites];
// One file per process: ctest runs the cases (and both builds of this file) in parallel.
const std::string g_tle_path = ::testing::TempDir() + "/bins_alloc_test." + std::to_string(::getpid()) + ".tle";

std::string walker_text(double epoch_s) {
  bv::WalkerParams w;
  w.total = 24;
  w.planes = 3;
  w.phasing = 1;
  w.altitude_km = 1414;
  w.inclination_deg = 52;
  w.epoch_unix_s = epoch_s;
  if (bv::walker_delta(w, g_tl, bv::kMaxSatellites) != bv::WalkerError::kOk) return {};
  std::string text;
  for (unsigned i = 0; i < w.total; ++i) {
    char a[70], b[70];
    if (!bv::format_tle(g_tl[i], a, b)) return {};
    text += std::string(g_tl[i].name) + "\n" + a + "\n" + b + "\n";
  }
  return text;
}

bool write_tle(const std::string& text) {
  const std::string tmp = g_tle_path + ".new";
  std::ofstream(tmp, std::ios::binary) << text;
  return std::rename(tmp.c_str(), g_tle_path.c_str()) == 0;  // atomic replacement
}

bool init_flags() {
  bv::parse_iso8601("2026-12-14T00:00:00Z", g_epoch_s);
  const std::string text = walker_text(g_epoch_s - 600.0);
  if (text.empty() || !write_tle(text)) return false;
  bv::VisibilityParams p;
  p.enabled = true;
  p.tle_files = {g_tle_path};
  p.stations = {{"EQ", 0.0, -40.0, 0.0, 5.0}, {"NORTH", 60.0, 15.0, 100.0, 5.0}};
  for (unsigned i = 0; i < 8; ++i) p.flags.push_back({g_tl[i].name, i % 2 ? "EQ" : "NORTH", i});
  p.horizon_h = 1.0;  // short horizon: a refresh runs inside the 150 s test span
  p.refresh_lead_h = 0.99;
  const bv::InitReport r = g_flags.init(p, {text}, static_cast<hal::UtcNs>(std::llround(g_epoch_s * 1e9)));
  return r.ok;
}

struct LoopResult {
  std::uint64_t allocations = 0;
  std::uint64_t ticks = 0;
  std::uint64_t accepted = 0, rejected = 0, degraded = 0;
  bool in_flight = false;
  std::uint64_t flag_refreshes = 0;  // schedule-refresh slices run inside the loop
  std::uint64_t flags_seen = 0;
  std::uint32_t health_seen = 0;
  std::uint64_t reloads_accepted = 0, invalid_lookups = 0;
  double epoch_after_s = 0;  // first satellite's TLE epoch in service at the end
};

enum class Path { kDirect, kCan };

Params loop_params() {
  Params p;
  p.sim.pad_s = 20.0;
  return p;
}

template <class Rig>
LoopResult count_loop(Rig& rig, std::uint64_t ticks) {
  std::uint32_t seen = 0, health = 0;
  const std::uint64_t slices0 = g_flags.counters().slices;
  // ---- init done: from here on, nothing may allocate ----
  alloc::reset();
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::begin_counting();
  for (std::uint64_t k = 0; k < ticks; ++k) {
    if (k == 1500) g_flags.request_reload();  // what bins-fw does after SIGHUP
    if constexpr (std::is_same_v<Rig, sim::CanRig>) {
      rig.step();
    } else {
      rig.tick();
    }
    seen |= rig.executive().last_published().visibility;
    health |= rig.executive().last_published().health;
  }
  alloc::end_counting();
  Eigen::internal::set_is_malloc_allowed(true);
  const ExecutiveCounters& c = rig.executive().counters();
  LoopResult r;
  r.allocations = alloc::counted();
  r.ticks = c.ticks;
  r.accepted = c.samples_accepted;
  r.rejected = c.rejected_total();
  r.degraded = c.degraded_entries;
  r.in_flight = rig.executive().in_flight();
  r.flag_refreshes = g_flags.counters().slices - slices0;
  r.flags_seen = seen;
  r.health_seen = health;
  r.reloads_accepted = g_flags.counters().reloads_accepted;
  r.invalid_lookups = g_flags.counters().invalid_lookups;
  r.epoch_after_s = bv::tle_epoch_unix_s(g_flags.constellation().sat(0).tle);
  return r;
}

LoopResult run_loop(FilterKind kind, bool allocate_in_filter, std::uint64_t ticks, Path path = Path::kDirect) {
  const Params p = loop_params();
  EXPECT_TRUE(init_flags());  // fresh schedule from the epoch for every run
  // The TLE update the loop takes at tick 1500 (written now: file I/O allocates).
  EXPECT_TRUE(write_tle(walker_text(g_epoch_s - 300.0)));
  const auto utc0 = static_cast<hal::UtcNs>(std::llround(g_epoch_s * 1e9));
  BufferWarnings warnings;
  sim::RigExtras x;
  x.warnings = &warnings;
  x.flags = &g_flags;
  if (path == Path::kCan) {
    sim::CanRig rig(p, kind, utc0);
    EXPECT_TRUE(rig.bank().ok()) << rig.bank().error();
    AllocatingFilter filter(rig.bank().get(kind));
    filter.allocate = allocate_in_filter;
    x.filter = &filter;
    EXPECT_EQ(rig.start(1, 0, x), ExecStatus::kOk);
    return count_loop(rig, ticks);
  }
  sim::SimFaults faults;
  faults.outlier_fraction = 0.01;  // exercise the gate and warning paths too
  faults.num_dropouts = 1;
  faults.dropout_start_s[0] = 40.0;
  faults.dropout_len_s[0] = 0.5;  // and DEGRADED / recovery
  sim::DirectRig rig(p, kind, faults, utc0);
  EXPECT_TRUE(rig.bank().ok()) << rig.bank().error();
  AllocatingFilter filter(rig.bank().get(kind));
  filter.allocate = allocate_in_filter;
  x.filter = &filter;
  RingOutput out;
  EXPECT_EQ(rig.start(1, 0, out, x), ExecStatus::kOk);
  return count_loop(rig, ticks);
}

class NoHeapAfterInit : public ::testing::TestWithParam<FilterKind> {};

TEST_P(NoHeapAfterInit, ThousandsOfTicksThroughPadLiftoffStagingFaults) {
  ASSERT_TRUE(alloc::hook_linked());
  // 20 s pad + 130 s of flight: lift-off, first staging at 110 s, outliers, a dropout.
  const LoopResult r = run_loop(GetParam(), false, 3750);
  EXPECT_EQ(r.ticks, 3750u);
  EXPECT_TRUE(r.in_flight);
  EXPECT_GT(r.accepted, 3500u);
  if (GetParam() != FilterKind::kPaper) {  // the paper's filter has no gate
    EXPECT_GT(r.rejected, 10u) << "the gate path ran";
  }
  EXPECT_GE(r.degraded, 1u) << "the DEGRADED path ran";
  EXPECT_NE(r.flags_seen, 0u) << "visibility flags were looked up and some were set";
  EXPECT_GT(r.flag_refreshes, 0u) << "a sliced schedule refresh ran inside the loop";
  EXPECT_EQ(r.reloads_accepted, 1u) << "the TLE update was taken inside the loop: " << g_flags.last_reload_error();
  EXPECT_NEAR(r.epoch_after_s, g_epoch_s - 300.0, 1e-3) << "the new set is in service";
  EXPECT_EQ(r.invalid_lookups, 0u) << "a tick without a valid schedule";
  EXPECT_EQ(r.health_seen & health_mask(kHealthScheduleStale), 0u);
  EXPECT_EQ(r.allocations, 0u) << "heap allocations in the flight loop";
}

// The CAN path bins-fw runs: frames decoded, estimates encoded, every tick.
TEST_P(NoHeapAfterInit, CanPathThroughPadLiftoffStaging) {
  ASSERT_TRUE(alloc::hook_linked());
  const LoopResult r = run_loop(GetParam(), false, 3750, Path::kCan);
  EXPECT_EQ(r.ticks, 3750u);
  EXPECT_TRUE(r.in_flight);
  EXPECT_GT(r.accepted, 3700u);
  EXPECT_NE(r.flags_seen, 0u);
  EXPECT_EQ(r.allocations, 0u) << "heap allocations in the flight loop (CAN path)";
}

// The lift-off discrete, asserted since before start-up (no edge).
class AssertedDiscretes final : public hal::DiscreteIo {
 public:
  hal::Status read_inputs(hal::DiscreteInputs& out) override {
    out = hal::DiscreteInputs{};
    out.levels = 1u << hal::kInLiftoff;
    return hal::Status::kOk;
  }
  hal::Status write_outputs(std::uint64_t) override { return hal::Status::kOk; }
  const hal::DiscreteCounters& counters() const override { return c_; }

 private:
  hal::DiscreteCounters c_{};
};

std::uint64_t count_ticks(Executive& ex, int ticks) {
  alloc::reset();
  Eigen::internal::set_is_malloc_allowed(false);
  alloc::begin_counting();
  for (int k = 0; k < ticks; ++k) (void)ex.tick();
  alloc::end_counting();
  Eigen::internal::set_is_malloc_allowed(true);
  return alloc::counted();
}

// The restart path: the record written in the loop at lift-off, then a
// restarted executive (new filter, same clock, input and store) resumed
// from it, and one started with the record gone and the discrete asserted.
TEST_P(NoHeapAfterInit, RestartRecordWriteResumeAndLiftoffUnknown) {
  ASSERT_TRUE(alloc::hook_linked());
  const Params p = loop_params();
  sim::SimRestartStore store;
  sim::DirectRig rig(p, GetParam());
  RingOutput out;
  sim::RigExtras x;
  x.restart = &store;
  ASSERT_EQ(rig.start(1, 0, out, x), ExecStatus::kOk);
  EXPECT_EQ(count_ticks(rig.executive(), 1000), 0u) << "heap allocations through lift-off and the record write";
  EXPECT_EQ(store.counters().writes, 1u);
  for (const bool record : {true, false}) {
    if (!record) (void)store.clear();
    FilterBank bank(p);
    AssertedDiscretes disc;
    ExecutiveWiring w;
    w.clock = &rig.clock();
    w.gyro = &rig.gyro();
    w.sample_wait = &rig.gyro();
    w.output = &out;
    w.filter = &bank.get(GetParam());
    w.restart = &store;
    w.discretes = &disc;
    Executive ex(p.executive, w);
    ASSERT_EQ(ex.start(), ExecStatus::kOk);
    EXPECT_EQ(ex.flight_entry(), record ? FlightEntry::kResumed : FlightEntry::kLiftoffUnknown);
    EXPECT_EQ(count_ticks(ex, 500), 0u) << "heap allocations in a restarted flight (record " << record << ")";
    EXPECT_EQ(ex.mode(), Mode::kNavigate);
  }
}

INSTANTIATE_TEST_SUITE_P(AllFilters, NoHeapAfterInit, ::testing::Values(FilterKind::kPaper, FilterKind::kFlight),
                         [](const auto& param_info) {
                           return std::string(param_info.param == FilterKind::kPaper ? "paper" : "flight");
                         });

// Negative control 1: the hook sees an allocation added on the flight path.
TEST(NoHeapAfterInitControl, HookCatchesAnAllocationInTheLoop) {
  const LoopResult r = run_loop(FilterKind::kFlight, true, 200);
  EXPECT_GE(r.allocations, 200u);
}

TEST(NoHeapAfterInitControl, HookCatchesAnAllocationOnTheCanPath) {
  const LoopResult r = run_loop(FilterKind::kFlight, true, 200, Path::kCan);
  EXPECT_GE(r.allocations, 200u);
}

#ifdef BINS_ALLOC_EIGEN_LIVE
// Negative control 2: Eigen refuses a dynamic allocation while forbidden.
TEST(NoHeapAfterInitControl, EigenRuntimeNoMallocAsserts) {
  // "fast" forks without re-exec, which also works under qemu-user.
  GTEST_FLAG_SET(death_test_style, "fast");
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixXd m(8, 8);
        m.setZero();
        std::printf("%f\n", m.sum());
      },
      "heap allocation is forbidden");
}
#endif

}  // namespace
}  // namespace bins
