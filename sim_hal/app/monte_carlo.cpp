#include "bins/sim/monte_carlo.hpp"

#include <Eigen/Cholesky>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "bins/executive/executive.hpp"
#include "bins/executive/filter_bank.hpp"
#include "bins/sim/alloc_hook.hpp"
#include "bins/sim/sim_clock.hpp"
#include "bins/sim/sim_rig.hpp"

namespace bins::sim {

void AbsErrorHistogram::add(double v) {
  ++n;
  if (v > max) max = v;
  const double b = v / kBin;
  const std::size_t i = b >= static_cast<double>(kBins) ? kBins : static_cast<std::size_t>(b);
  ++counts[i];
}

void AbsErrorHistogram::merge(const AbsErrorHistogram& o) {
  for (std::size_t i = 0; i <= kBins; ++i) counts[i] += o.counts[i];
  n += o.n;
  if (o.max > max) max = o.max;
}

double AbsErrorHistogram::percentile(double p) const {
  if (n == 0) return 0.0;
  const auto need = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(n)));
  std::uint64_t acc = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    acc += counts[i];
    if (acc >= need) return std::min(max, static_cast<double>(i + 1) * kBin);
  }
  return max;
}

double FlightStats::rms_dps() const {
  return n > 0 ? std::sqrt((sq_sum[0] + sq_sum[1] + sq_sum[2]) / (3.0 * static_cast<double>(n))) : kNan;
}
double FlightStats::rms_axis_dps(int a) const {
  return n > 0 ? std::sqrt(sq_sum[static_cast<std::size_t>(a)] / static_cast<double>(n)) : kNan;
}
double FlightStats::nees_mean() const { return nees_n > 0 ? nees_sum / static_cast<double>(nees_n) : kNan; }
double FlightStats::nees_axis_mean(int a) const {
  return nees_n > 0 ? nees_axis_sum[static_cast<std::size_t>(a)] / static_cast<double>(nees_n) : kNan;
}

std::array<double, 2> nees_band95(int dof, std::uint32_t runs) {
  // Wilson-Hilferty approximation of the chi-square quantiles with k = dof * runs.
  const double k = static_cast<double>(dof) * static_cast<double>(runs);
  auto q = [k](double z) {
    const double a = 2.0 / (9.0 * k);
    const double c = 1.0 - a + z * std::sqrt(a);
    return k * c * c * c;
  };
  return {q(-1.959963984540054) / static_cast<double>(runs), q(1.959963984540054) / static_cast<double>(runs)};
}

namespace {

struct RunAccumulator {  // per worker: histograms (order-free merges)
  std::vector<StageStats> stages;
  AbsErrorHistogram flight_abs;
};

struct PerRun {  // per run: sums merged in run order (determinism)
  std::vector<double> nees_sum;
  std::vector<std::uint64_t> nees_n;
  std::vector<double> delay_s;  // per event (stage >= 1); NaN if no reaction
  FlightStats flight;           // sums only (its histogram lives in the accumulator)
  bool degraded_in_flight = false;
};

// Records every published estimate against the truth of the sample behind it.
class Recorder final : public hal::EstimateOutput {
 public:
  Recorder(const Params& p, const SimGyroInput& gyro, const RateFilter& filter, RunAccumulator& acc, PerRun& pr,
           double settle_s, std::vector<Run0Row>* rows)
      : p_(p), gyro_(gyro), filter_(filter), acc_(acc), pr_(pr), settle_s_(settle_s), rows_(rows) {
    pr_.nees_sum.assign(p.program.num_stages, 0.0);
    pr_.nees_n.assign(p.program.num_stages, 0);
    pr_.delay_s.assign(p.program.num_stages > 0 ? p.program.num_stages - 1 : 0, kNan);
  }

  hal::Status publish(const hal::EstimateMessage& m) override {
    ++c_.published;
    const GyroTruthSample& tr = gyro_.last_truth();
    Vec3 est(m.rate_dps[0], m.rate_dps[1], m.rate_dps[2]);
    Vec3 sig(m.sigma_dps[0], m.sigma_dps[1], m.sigma_dps[2]);
    const double ft = tr.flight_time_s;
    const bool flight = ft >= 0.0 && ft <= p_.program.end_s;
    if (rows_ == nullptr && !flight) return hal::Status::kOk;
    const Vec3 e = est - tr.truth_dps;
    const Mat3 P = filter_.rate_covariance_dps2();
    Eigen::LDLT<Mat3> ldlt(P);
    const bool pd = ldlt.info() == Eigen::Success && ldlt.isPositive() && P.diagonal().minCoeff() > 0.0;
    const double nees = pd ? e.dot(ldlt.solve(e)) : kNan;
    if (rows_ != nullptr) {
      rows_->push_back(Run0Row{tr.t_s, tr.flight_time_s, tr.truth_dps, est, sig, m.mode, m.health, nees});
    }
    if (!flight) return hal::Status::kOk;
    FlightStats& fs = pr_.flight;
    ++fs.n;
    for (int a = 0; a < 3; ++a) {
      fs.sq_sum[static_cast<std::size_t>(a)] += e[a] * e[a];
      acc_.flight_abs.add(std::abs(e[a]));
    }
    if (pd) {
      fs.nees_sum += nees;
      ++fs.nees_n;
      for (int a = 0; a < 3; ++a) fs.nees_axis_sum[static_cast<std::size_t>(a)] += e[a] * e[a] / P(a, a);
    }
    if (m.mode == static_cast<std::uint8_t>(Mode::kDegraded)) pr_.degraded_in_flight = true;
    const int si = p_.program.stage_at(ft);
    if (si < 0) return hal::Status::kOk;
    const auto su = static_cast<std::size_t>(si);
    StageStats& st = acc_.stages[su];
    const bool settled = ft - p_.program.stages[su].start_s >= settle_s_;
    for (int a = 0; a < 3; ++a) {
      const double v = std::abs(e[a]);
      st.axis[static_cast<std::size_t>(a)].all.add(v);
      if (settled) st.axis[static_cast<std::size_t>(a)].settled.add(v);
    }
    if (settled && pd) {
      pr_.nees_sum[su] += nees;
      ++pr_.nees_n[su];
    }
    // Detection: first re-opening at or after each program event (stage >= 1).
    if (si >= 1 && std::isnan(pr_.delay_s[su - 1]) && (m.health & health_mask(kHealthFilterReopened)) != 0) {
      pr_.delay_s[su - 1] = ft - p_.program.stages[su].start_s;
    }
    return hal::Status::kOk;
  }
  const hal::EstimateOutputCounters& counters() const override { return c_; }

 private:
  const Params& p_;
  const SimGyroInput& gyro_;
  const RateFilter& filter_;
  RunAccumulator& acc_;
  PerRun& pr_;
  double settle_s_;
  std::vector<Run0Row>* rows_;
  hal::EstimateOutputCounters c_{};
};

// Sees every sample right after the executive polled it, so the sim input's
// "last sample was an injected outlier" refers to this very sample.
class SampleRecorder final : public SampleObserver {
 public:
  SampleRecorder(std::vector<hal::GyroSample>* out, std::vector<GyroTruthSample>* truth, const SimGyroInput& gyro)
      : out_(out), truth_(truth), gyro_(gyro) {}
  void on_sample(const hal::GyroSample& s, StepResult r) override {
    if (out_ != nullptr) out_->push_back(s);
    if (truth_ != nullptr) truth_->push_back(gyro_.last_truth());
    const bool rejected = r == StepResult::kRejectedGate || r == StepResult::kRejectedInvalid;
    if (gyro_.last_was_outlier() && !rejected) ++outliers_accepted;
    if (!gyro_.last_was_outlier() && rejected) ++good_rejected;
  }
  std::uint64_t outliers_accepted = 0, good_rejected = 0;

 private:
  std::vector<hal::GyroSample>* out_;
  std::vector<GyroTruthSample>* truth_;
  const SimGyroInput& gyro_;
};

struct RunTotals {
  std::uint64_t ticks = 0, overruns = 0, slips = 0, rejected = 0, rejected_gate = 0;
  std::uint64_t outliers = 0, dropped = 0, degraded = 0, outliers_accepted = 0, good_rejected = 0;
  FilterCounters filter{};
  double first_degraded_s = kNan, first_recovered_s = kNan;
};

RunTotals run_one(const McOptions& opt, std::uint32_t run, RunAccumulator& acc, PerRun& pr, std::vector<Run0Row>* rows,
                  std::vector<hal::GyroSample>* samples, std::vector<GyroTruthSample>* truth) {
  Params p = opt.params;
  if (opt.true_calibration) {
    GyroModel drawn(p.sim, p.program);  // the same draws the rig's sensor makes
    drawn.start_run(opt.seed, run);
    p.calibration.matrix = Mat3::Identity() + drawn.h0();
  }
  DirectRig rig(p, opt.kind, opt.faults);
  Recorder rec(p, rig.gyro(), rig.filter(), acc, pr, opt.settle_s, rows);
  SampleRecorder srec(samples, truth, rig.gyro());
  RigExtras x;
  x.observer = &srec;
  rig.start(opt.seed, run, rec, x);
  Executive& ex = rig.executive();
  SimClock& clock = rig.clock();
  const SimGyroInput& gyro = rig.gyro();
  const double total_s = p.sim.duration_s > 0.0 ? p.sim.duration_s : p.sim.pad_s + p.program.end_s;
  const auto ticks = static_cast<std::uint64_t>(std::llround(total_s / p.executive.period_s));
  if (rows != nullptr) rows->reserve(static_cast<std::size_t>(ticks + 1));
  if (samples != nullptr) samples->reserve(static_cast<std::size_t>(ticks + 1));
  if (truth != nullptr) truth->reserve(static_cast<std::size_t>(ticks + 1));
  RunTotals t;
  Mode prev = ex.mode();
  alloc::begin_counting();
  for (std::uint64_t k = 0; k < ticks; ++k) {
    ex.tick();
    const Mode m = ex.mode();
    if (m != prev) {
      const double ts = static_cast<double>(clock.now()) / 1e9;
      if (m == Mode::kDegraded && std::isnan(t.first_degraded_s)) t.first_degraded_s = ts;
      if (prev == Mode::kDegraded && !std::isnan(t.first_degraded_s) && std::isnan(t.first_recovered_s)) {
        t.first_recovered_s = ts;
      }
      prev = m;
    }
  }
  alloc::end_counting();
  const ExecutiveCounters& c = ex.counters();
  t.ticks = c.ticks;
  t.overruns = c.overruns;
  t.slips = c.slips;
  t.rejected = c.rejected_total();
  t.rejected_gate = c.rejected_gate;
  t.outliers = gyro.outliers_injected();
  t.dropped = gyro.samples_dropped();
  t.degraded = c.degraded_entries;
  t.outliers_accepted = srec.outliers_accepted;
  t.good_rejected = srec.good_rejected;
  t.filter = rig.filter().counters();
  return t;
}

RunAccumulator make_acc(const Params& p) {
  RunAccumulator a;
  for (std::size_t i = 0; i < p.program.num_stages; ++i) {
    StageStats s;
    s.stage = static_cast<int>(i) + 1;
    s.t_start_s = p.program.stages[i].start_s;
    s.t_end_s = p.program.stage_end_s(i);
    a.stages.push_back(std::move(s));
  }
  return a;
}

}  // namespace

McResult run_monte_carlo(const McOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  McResult res;
  const unsigned jobs = std::max(1u, std::min(opt.jobs, opt.runs));
  std::vector<RunAccumulator> accs;
  for (unsigned j = 0; j < jobs; ++j) accs.push_back(make_acc(opt.params));
  std::vector<RunTotals> totals(opt.runs);
  std::vector<PerRun> per_run(opt.runs);
  std::atomic<std::uint32_t> next{0}, done{0};
  std::mutex progress_mu;
  alloc::reset();
  auto worker = [&](unsigned j) {
    for (;;) {
      const std::uint32_t run = next.fetch_add(1);
      if (run >= opt.runs) return;
      const bool rec = opt.record_run0 && run == 0;
      totals[run] = run_one(opt, run, accs[j], per_run[run], rec ? &res.run0 : nullptr,
                            rec ? &res.run0_samples : nullptr, rec ? &res.run0_truth : nullptr);
      const std::uint32_t d = ++done;
      if (opt.progress) {
        std::lock_guard<std::mutex> lk(progress_mu);
        opt.progress(d, opt.runs);
      }
    }
  };
  std::vector<std::thread> th;
  for (unsigned j = 1; j < jobs; ++j) th.emplace_back(worker, j);
  worker(0);
  for (auto& t : th) t.join();

  res.stages = std::move(accs[0].stages);
  for (unsigned j = 1; j < jobs; ++j) {
    for (std::size_t s = 0; s < res.stages.size(); ++s) {
      for (std::size_t a = 0; a < 3; ++a) {
        res.stages[s].axis[a].all.merge(accs[j].stages[s].axis[a].all);
        res.stages[s].axis[a].settled.merge(accs[j].stages[s].axis[a].settled);
      }
    }
  }
  res.flight.abs_all = std::move(accs[0].flight_abs);
  for (unsigned j = 1; j < jobs; ++j) res.flight.abs_all.merge(accs[j].flight_abs);
  for (std::size_t e = 1; e < res.stages.size(); ++e) {
    DetectionStats d;
    d.event = static_cast<int>(e);
    res.detection.push_back(d);
  }
  double nees_sum = 0.0;
  std::uint64_t nees_n = 0;
  for (std::uint32_t r = 0; r < opt.runs; ++r) {
    const PerRun& pr = per_run[r];
    for (std::size_t s = 0; s < res.stages.size(); ++s) {
      res.stages[s].nees_sum += pr.nees_sum[s];
      res.stages[s].nees_n += pr.nees_n[s];
      nees_sum += pr.nees_sum[s];
      nees_n += pr.nees_n[s];
    }
    for (std::size_t e = 0; e < res.detection.size(); ++e) {
      if (std::isnan(pr.delay_s[e])) ++res.detection[e].missed;
      else res.detection[e].delays_s.push_back(pr.delay_s[e]);
    }
    FlightStats& f = res.flight;
    f.n += pr.flight.n;
    f.nees_sum += pr.flight.nees_sum;
    f.nees_n += pr.flight.nees_n;
    for (std::size_t a = 0; a < 3; ++a) {
      f.sq_sum[a] += pr.flight.sq_sum[a];
      f.nees_axis_sum[a] += pr.flight.nees_axis_sum[a];
    }
    if (pr.degraded_in_flight) ++res.runs_degraded_in_flight;
    const RunTotals& t = totals[r];
    res.manoeuvre_entries += t.filter.manoeuvre_entries;
    res.reopenings += t.filter.reopenings;
    res.covariance_repairs += t.filter.covariance_repairs;
    res.ticks += t.ticks;
    res.overruns += t.overruns;
    res.slips += t.slips;
    res.rejected += t.rejected;
    res.rejected_gate += t.rejected_gate;
    res.outliers_injected += t.outliers;
    res.samples_dropped += t.dropped;
    res.degraded_entries += t.degraded;
    res.outliers_accepted += t.outliers_accepted;
    res.good_samples_rejected += t.good_rejected;
    res.first_degraded_s.push_back(t.first_degraded_s);
    res.first_recovered_s.push_back(t.first_recovered_s);
  }
  res.heap_allocations_after_init = alloc::counted();
  res.nees_mean = nees_n > 0 ? nees_sum / static_cast<double>(nees_n) : kNan;
  res.nees_band95 = nees_band95(3, opt.runs);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace bins::sim
