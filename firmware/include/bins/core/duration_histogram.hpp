#pragma once
// Fixed-range histogram of durations (ns) for timing statistics on the flight
// path: N bins of bin_ns from 0, plus an overflow count and the exact max.
// add() is O(1), never allocates, never fails; negative durations count in
// bin 0 (and in negatives()). quantile_ns(q) is the upper edge of the bin
// holding the ceil(q*n)-th smallest sample (so it overstates by < bin_ns),
// or max_ns() when that sample lies in the overflow. Not thread-safe.
#include <array>
#include <cstddef>
#include <cstdint>

namespace bins {

template <std::size_t N>
class DurationHistogram {
 public:
  explicit constexpr DurationHistogram(std::int64_t bin_ns) : bin_ns_(bin_ns > 0 ? bin_ns : 1) {}

  void add(std::int64_t ns) {
    ++n_;
    if (ns < 0) {
      ++negatives_;
      ns = 0;
    }
    if (ns > max_) max_ = ns;
    const std::int64_t b = ns / bin_ns_;
    if (b >= static_cast<std::int64_t>(N)) ++overflow_;
    else ++bins_[static_cast<std::size_t>(b)];
  }

  std::uint64_t count() const { return n_; }
  std::uint64_t overflow() const { return overflow_; }
  std::uint64_t negatives() const { return negatives_; }
  std::int64_t max_ns() const { return max_; }
  std::int64_t bin_ns() const { return bin_ns_; }
  std::int64_t range_ns() const { return bin_ns_ * static_cast<std::int64_t>(N); }

  // q in (0, 1]; 0 when empty.
  std::int64_t quantile_ns(double q) const {
    if (n_ == 0) return 0;
    const double want = q * static_cast<double>(n_);
    std::uint64_t rank = static_cast<std::uint64_t>(want);
    if (static_cast<double>(rank) < want) ++rank;
    if (rank == 0) rank = 1;
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < N; ++i) {
      seen += bins_[i];
      if (seen >= rank) {
        const std::int64_t edge = static_cast<std::int64_t>(i + 1) * bin_ns_;
        return edge < max_ ? edge : max_;
      }
    }
    return max_;
  }

 private:
  std::int64_t bin_ns_;
  std::array<std::uint32_t, N> bins_{};
  std::uint64_t n_ = 0, overflow_ = 0, negatives_ = 0;
  std::int64_t max_ = 0;
};

}  // namespace bins
