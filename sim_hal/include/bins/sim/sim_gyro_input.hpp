#pragma once
// Simulated gyro: samples of GyroModel at t_k = k * period (k = 1, 2, ...)
// from power-on, each delivered once the clock reaches t_k, with optional
// injected faults (outliers, dropouts). Keeps the truth of every sample it
// delivered last, for recorders. No heap after construction.
#include <array>
#include <cstdint>
#include <random>

#include "bins/hal/clock.hpp"
#include "bins/hal/gyro_input.hpp"
#include "bins/sim/gyro_model.hpp"

namespace bins::sim {

struct SimFaults {
  double outlier_fraction = 0.0;  // probability a sample is replaced by an outlier
  double outlier_dps = 5.0;       // an outlier sample reads +-outlier_dps on every axis
  static constexpr int kMaxDropouts = 8;
  std::array<double, kMaxDropouts> dropout_start_s{};  // power-on time, s
  std::array<double, kMaxDropouts> dropout_len_s{};
  int num_dropouts = 0;
};

class SimGyroInput final : public hal::GyroInput, public hal::SampleWait {
 public:
  SimGyroInput(hal::Clock& clock, GyroModel& model, std::int64_t period_ns, const SimFaults& faults = {});
  void start_run(std::uint64_t seed, std::uint32_t run);
  hal::Status poll(hal::GyroSample& out) override;
  const hal::GyroInputCounters& counters() const override { return c_; }
  // SampleWait: arrival times are the sample times (dropped samples never arrive).
  bool sample_waiting(hal::MonoNs t_min_ns) override;
  void wait_input(hal::MonoNs until_ns) override;

  // The model sample behind the newest sample delivered (or dropped).
  const GyroTruthSample& last_truth() const { return last_; }
  bool last_was_outlier() const { return last_outlier_; }
  std::uint64_t outliers_injected() const { return outliers_; }
  std::uint64_t samples_dropped() const { return dropped_; }

 private:
  bool in_dropout(double t_s) const;
  hal::Clock& clock_;
  GyroModel& model_;
  std::int64_t period_ns_;
  SimFaults faults_;
  std::mt19937_64 fault_rng_;
  std::uint64_t k_ = 1;  // index of the next sample
  std::uint32_t seq_ = 0;
  GyroTruthSample last_{};
  bool last_outlier_ = false;
  std::uint64_t outliers_ = 0;
  std::uint64_t dropped_ = 0;
  hal::GyroInputCounters c_{};
};

// Replays a recorded sample sequence (bins-replay). The samples are owned by
// the caller and must outlive the input; each is delivered once the clock
// reaches its timestamp.
class ReplayGyroInput final : public hal::GyroInput, public hal::SampleWait {
 public:
  ReplayGyroInput(hal::Clock& clock, const hal::GyroSample* samples, std::size_t n)
      : clock_(clock), s_(samples), n_(n) {}
  hal::Status poll(hal::GyroSample& out) override {
    if (i_ >= n_ || s_[i_].t_ns > clock_.now()) return hal::Status::kEmpty;
    out = s_[i_++];
    ++c_.frames_received;
    ++c_.samples_ok;
    return hal::Status::kOk;
  }
  const hal::GyroInputCounters& counters() const override { return c_; }
  bool sample_waiting(hal::MonoNs t_min_ns) override {
    for (std::size_t j = i_; j < n_ && s_[j].t_ns <= clock_.now(); ++j) {
      if (s_[j].t_ns >= t_min_ns) return true;
    }
    return false;
  }
  void wait_input(hal::MonoNs until_ns) override {
    std::size_t j = i_;
    while (j < n_ && s_[j].t_ns <= clock_.now()) ++j;
    (void)clock_.sleep_until(j < n_ && s_[j].t_ns < until_ns ? s_[j].t_ns : until_ns);
  }
  bool done() const { return i_ >= n_; }

 private:
  hal::Clock& clock_;
  const hal::GyroSample* s_;
  std::size_t n_;
  std::size_t i_ = 0;
  hal::GyroInputCounters c_{};
};

}  // namespace bins::sim
