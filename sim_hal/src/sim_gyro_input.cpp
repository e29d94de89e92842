#include "bins/sim/sim_gyro_input.hpp"

namespace bins::sim {

SimGyroInput::SimGyroInput(hal::Clock& clock, GyroModel& model, std::int64_t period_ns, const SimFaults& faults)
    : clock_(clock), model_(model), period_ns_(period_ns), faults_(faults) {}

void SimGyroInput::start_run(std::uint64_t seed, std::uint32_t run) {
  model_.start_run(seed, run);
  // A separate stream: enabling faults does not change the sensor's own draws.
  std::seed_seq sq{static_cast<std::uint32_t>(seed), run, 0x46415554u};
  fault_rng_.seed(sq);
  k_ = 1;
  seq_ = 0;
  outliers_ = dropped_ = 0;
  c_ = {};
}

bool SimGyroInput::in_dropout(double t_s) const {
  for (int i = 0; i < faults_.num_dropouts; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (t_s >= faults_.dropout_start_s[u] && t_s < faults_.dropout_start_s[u] + faults_.dropout_len_s[u]) {
      return true;
    }
  }
  return false;
}

bool SimGyroInput::sample_waiting(hal::MonoNs t_min_ns) {
  const hal::MonoNs now = clock_.now();
  for (std::uint64_t k = k_;; ++k) {
    const hal::MonoNs t = static_cast<hal::MonoNs>(k) * period_ns_;
    if (t > now) return false;
    if (t >= t_min_ns && !in_dropout(static_cast<double>(t) / 1e9)) return true;
  }
}

void SimGyroInput::wait_input(hal::MonoNs until_ns) {
  const hal::MonoNs now = clock_.now();
  std::uint64_t k = k_;
  while (static_cast<hal::MonoNs>(k) * period_ns_ <= now) ++k;
  const hal::MonoNs t = static_cast<hal::MonoNs>(k) * period_ns_;
  const bool arrives = t < until_ns && !in_dropout(static_cast<double>(t) / 1e9);
  (void)clock_.sleep_until(arrives ? t : until_ns);
}

hal::Status SimGyroInput::poll(hal::GyroSample& out) {
  for (;;) {
    const std::int64_t t_ns = static_cast<std::int64_t>(k_) * period_ns_;
    if (t_ns > clock_.now()) return hal::Status::kEmpty;
    ++k_;
    const double t_s = static_cast<double>(t_ns) / 1e9;
    last_ = model_.sample(t_s);
    const std::uint32_t seq = seq_++;
    // Fault draws happen for every sample so the stream is independent of outcomes.
    const double u = static_cast<double>(fault_rng_() >> 11) * 0x1.0p-53;
    const std::uint64_t pick = fault_rng_();
    if (in_dropout(t_s)) {
      ++dropped_;
      continue;  // the sensor is silent: nothing on the bus
    }
    out.t_ns = t_ns;
    out.seq = seq;
    for (int i = 0; i < 3; ++i) out.rate_dps[static_cast<std::size_t>(i)] = last_.measured_dps[i];
    last_outlier_ = u < faults_.outlier_fraction;
    if (last_outlier_) {
      // The paper-style gross error: the whole sample replaced by +-outlier_dps
      // per axis (random signs).
      for (std::size_t i = 0; i < 3; ++i) {
        out.rate_dps[i] = ((pick >> i) & 1u) != 0 ? faults_.outlier_dps : -faults_.outlier_dps;
      }
      ++outliers_;
    }
    ++c_.frames_received;
    ++c_.samples_ok;
    return hal::Status::kOk;
  }
}

}  // namespace bins::sim
