#include "bins/sim/sim_discrete.hpp"

#include <new>

#include "gpio_debounce.hpp"

namespace bins::sim {

struct SimDiscrete::Impl {
  hal_linux::Debouncer deb;
};
static_assert(sizeof(hal_linux::Debouncer) <= 128, "impl buffer too small");

SimDiscrete::Impl& SimDiscrete::impl() { return *std::launder(reinterpret_cast<Impl*>(impl_)); }

SimDiscrete::SimDiscrete(hal::Clock& clock, double debounce_ms, bool active_low, bool initial_raw) : clock_(clock) {
  Impl* p = new (impl_) Impl{};
  p->deb.configure(static_cast<std::int64_t>(debounce_ms * 1e6), active_low);
  p->deb.reset(initial_raw, clock.now());
}

SimDiscrete::~SimDiscrete() { impl().~Impl(); }

bool SimDiscrete::script(hal::MonoNs t, bool raw_level) {
  if (nscript_ >= kMaxScript || (nscript_ > 0 && t < script_[nscript_ - 1].t)) return false;
  script_[nscript_++] = Edge{t, raw_level};
  return true;
}

bool SimDiscrete::script_bouncy(hal::MonoNs t, bool level, int bounces, hal::MonoNs period_ns) {
  bool ok = true;
  for (int i = 0; i < bounces; ++i) {
    ok = ok && script(t + 2 * i * period_ns, level);
    ok = ok && script(t + (2 * i + 1) * period_ns, !level);
  }
  return ok && script(t + 2 * bounces * period_ns, level);
}

hal::Status SimDiscrete::read_inputs(hal::DiscreteInputs& out) {
  const hal::MonoNs now = clock_.now();
  auto& d = impl().deb;
  while (next_ < nscript_ && script_[next_].t <= now) {
    d.edge(script_[next_].raw_level, script_[next_].t);
    ++next_;
  }
  d.update(now);
  c_.edges = d.edges();
  c_.bounces_filtered = d.bounces_filtered();
  d.publish(out, hal::kInLiftoff);
  return hal::Status::kOk;
}

hal::Status SimDiscrete::write_outputs(std::uint64_t word) {
  ++c_.writes;
  if (write_error_) {
    ++c_.write_errors;
    return hal::Status::kError;
  }
  if (!have_last_ || word != last_) {
    if (nrec_ < kMaxRecord) rec_[nrec_++] = Record{clock_.now(), word};
    else ++rec_overflow_;
  }
  last_ = word;
  have_last_ = true;
  return hal::Status::kOk;
}

}  // namespace bins::sim
