#pragma once
// Test doubles for executive tests: a scripted gyro input, a recording
// output, a scripted discrete/command input and a simple averaging filter.
#include <vector>

#include "bins/estimation/rate_filter.hpp"
#include "bins/hal/clock.hpp"
#include "bins/hal/command_input.hpp"
#include "bins/hal/discrete_io.hpp"
#include "bins/hal/estimate_output.hpp"
#include "bins/hal/gyro_input.hpp"

namespace bins::test {

// Delivers queued samples once the clock reaches their time.
class ScriptedGyro final : public hal::GyroInput {
 public:
  explicit ScriptedGyro(hal::Clock& c) : clock_(c) { q_.reserve(100000); }
  void push(std::int64_t t_ns, std::uint32_t seq, double x, double y, double z) {
    hal::GyroSample s;
    s.t_ns = t_ns;
    s.seq = seq;
    s.rate_dps = {x, y, z};
    q_.push_back(s);
  }
  hal::Status poll(hal::GyroSample& out) override {
    if (fail_ != hal::Status::kOk) return fail_;
    if (i_ >= q_.size() || q_[i_].t_ns > clock_.now()) return hal::Status::kEmpty;
    out = q_[i_++];
    ++c_.samples_ok;
    return hal::Status::kOk;
  }
  const hal::GyroInputCounters& counters() const override { return c_; }
  hal::GyroInputCounters& mutable_counters() { return c_; }
  void set_failure(hal::Status s) { fail_ = s; }

 private:
  hal::Clock& clock_;
  std::vector<hal::GyroSample> q_;
  std::size_t i_ = 0;
  hal::Status fail_ = hal::Status::kOk;
  hal::GyroInputCounters c_{};
};

class RecordingOutput final : public hal::EstimateOutput {
 public:
  RecordingOutput() { msgs.reserve(100000); }
  hal::Status publish(const hal::EstimateMessage& m) override {
    msgs.push_back(m);
    ++c_.published;
    return next_status;
  }
  const hal::EstimateOutputCounters& counters() const override { return c_; }
  std::vector<hal::EstimateMessage> msgs;
  hal::Status next_status = hal::Status::kOk;

 private:
  hal::EstimateOutputCounters c_{};
};

class ScriptedCommands final : public hal::CommandInput {
 public:
  hal::Status poll(hal::CommandEvent& out) override {
    if (pending.command == hal::Command::kNone) return hal::Status::kEmpty;
    out = pending;
    pending = {};
    ++c_.accepted;
    return hal::Status::kOk;
  }
  const hal::CommandInputCounters& counters() const override { return c_; }
  hal::CommandEvent pending{};

 private:
  hal::CommandInputCounters c_{};
};

class ScriptedDiscretes final : public hal::DiscreteIo {
 public:
  hal::Status read_inputs(hal::DiscreteInputs& out) override {
    out = in;
    return hal::Status::kOk;
  }
  hal::Status write_outputs(std::uint64_t word) override {
    last_word = word;
    ++c_.writes;
    return hal::Status::kOk;
  }
  const hal::DiscreteCounters& counters() const override { return c_; }
  void raise_liftoff(std::int64_t t_ns) {
    in.levels |= 1u << hal::kInLiftoff;
    in.rise_ns[hal::kInLiftoff] = t_ns;
    ++in.rises[hal::kInLiftoff];
  }
  hal::DiscreteInputs in{};
  std::uint64_t last_word = 0;

 private:
  hal::DiscreteCounters c_{};
};

// Running mean with a fixed gate: enough to exercise the executive.
class MeanFilter final : public RateFilter {
 public:
  FilterKind kind() const override { return FilterKind::kPaper; }
  void reset() override {
    n_ = 0;
    x_.setZero();
    ++resets;
  }
  void on_liftoff(double t_s) override {
    liftoff_t_s = t_s;
    reset();
  }
  StepResult step(const FilterInput& in) override {
    ++c_.steps;
    last_in = in;
    if (!in.has_measurement) {
      ++predicts;
      return StepResult::kPredictOnly;
    }
    if (n_ > 0 && (in.z_dps - x_).cwiseAbs().maxCoeff() > gate_dps) {
      ++c_.rejected_gate;
      return StepResult::kRejectedGate;
    }
    ++n_;
    x_ += (in.z_dps - x_) / static_cast<double>(n_);
    ++c_.accepted;
    return StepResult::kAccepted;
  }
  Vec3 rate_dps() const override { return x_; }
  Mat3 rate_covariance_dps2() const override { return Mat3::Identity() * (0.04 / (n_ + 1.0)); }
  bool aligned() const override { return n_ > 10; }
  bool reopened_last_step() const override { return false; }
  const FilterCounters& counters() const override { return c_; }

  double gate_dps = 1.0;
  double liftoff_t_s = -1.0;
  int resets = 0;
  int predicts = 0;
  FilterInput last_in{};

 private:
  Vec3 x_ = Vec3::Zero();
  int n_ = 0;
  FilterCounters c_{};
};

}  // namespace bins::test
