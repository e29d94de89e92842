#pragma once
// Debounce of one discrete input from timestamped raw edges (libgpiod line
// events, or scripted edges in the sim). Pure logic: no I/O, no heap, no
// clock reads. A new level is accepted once it has been stable for
// `debounce_ns`; an edge that arrives before the pending level was accepted
// undoes it: one filtered bounce per rejected pulse. `active_low`: asserted =
// raw level 0.
// The asserting edge is reported with the timestamp of the raw edge that
// started the stable period (the physical event time), not the acceptance.
#include <cstdint>

#include "bins/hal/discrete_io.hpp"

namespace bins::hal_linux {

class Debouncer {
 public:
  void configure(std::int64_t debounce_ns, bool active_low) {
    debounce_ns_ = debounce_ns < 0 ? 0 : debounce_ns;
    active_low_ = active_low;
  }
  // Initial raw level (read once when the line is requested) at time `now`.
  void reset(bool raw_level, std::int64_t now) {
    stable_ = candidate_ = asserted_of(raw_level);
    since_ = now;
  }
  // A raw edge: the line is at `raw_level` from `t` on. Edges must come in
  // time order. A pending level stable up to `t` is accepted first, so edges
  // read in a batch are judged as if each had been seen when it happened.
  void edge(bool raw_level, std::int64_t t) {
    (void)update(t);
    ++edges_;
    const bool a = asserted_of(raw_level);
    if (a == candidate_) return;            // repeated event of the same level
    if (candidate_ != stable_) ++bounces_;  // pending change undone before acceptance
    candidate_ = a;
    since_ = t;
  }
  // Accepts a pending level that has been stable for debounce_ns by `now`.
  // Returns true when an asserting transition was accepted (rise_ns() then valid).
  bool update(std::int64_t now) {
    if (candidate_ == stable_ || now - since_ < debounce_ns_) return false;
    stable_ = candidate_;
    if (stable_) {
      rise_ns_ = since_;
      ++rises_;
      return true;
    }
    return false;
  }
  // The debounced state as input `bit` of a DiscreteIo read.
  void publish(hal::DiscreteInputs& out, std::uint32_t bit) const {
    out.levels = stable_ ? (1u << bit) : 0u;
    out.rise_ns[bit] = rise_ns_;
    out.rises[bit] = rises_;
  }
  bool asserted() const { return stable_; }
  std::int64_t rise_ns() const { return rise_ns_; }
  std::uint32_t rises() const { return rises_; }
  std::uint64_t edges() const { return edges_; }
  std::uint64_t bounces_filtered() const { return bounces_; }

 private:
  bool asserted_of(bool raw) const { return active_low_ ? !raw : raw; }
  std::int64_t debounce_ns_ = 0;
  bool active_low_ = false;
  bool stable_ = false, candidate_ = false;
  std::int64_t since_ = 0, rise_ns_ = 0;
  std::uint32_t rises_ = 0;
  std::uint64_t edges_ = 0, bounces_ = 0;
};

}  // namespace bins::hal_linux
