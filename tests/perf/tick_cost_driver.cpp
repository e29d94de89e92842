// Callgrind driver for tick_cost.py: `tick_cost_driver KIND N` runs a fixed
// warm-up (past lift-off, filter settled) then N steady-state ticks of the
// TickRig, and checks that every tick published all its frames from a good
// sample in NAVIGATE (so the count is of the nominal path, not an error path).
// Exit 0 on success; 2 on a bad argument; 1 if a check fails.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "tick_rig.hpp"

int main(int argc, char** argv) {
  using namespace bins;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s paper|flight N\n", argv[0]);
    return 2;
  }
  FilterKind kind;
  if (!std::strcmp(argv[1], "paper")) kind = FilterKind::kPaper;
  else if (!std::strcmp(argv[1], "flight")) kind = FilterKind::kFlight;
  else {
    std::fprintf(stderr, "unknown filter '%s'\n", argv[1]);
    return 2;
  }
  const long n = std::strtol(argv[2], nullptr, 10);
  if (n < 0 || n > 10'000'000) return 2;
  perf::TickRig rig(kind);
  if (!rig.ok()) {
    std::fprintf(stderr, "rig init failed: %s\n", rig.error().c_str());
    return 1;
  }
  constexpr int kWarmup = 300;  // 12 s: lift-off at 2 s
  for (int k = 0; k < kWarmup; ++k) rig.step();
  const auto c0 = rig.executive().counters();
  const auto pub0 = rig.output().counters().published;
  for (long k = 0; k < n; ++k) rig.step();
  const auto& c = rig.executive().counters();
  const auto pub = rig.output().counters().published - pub0;
  const auto acc = c.samples_accepted - c0.samples_accepted;
  const bool nominal = rig.executive().mode() == Mode::kNavigate && pub == static_cast<std::uint64_t>(n) &&
                       acc == static_cast<std::uint64_t>(n) && c.rejected_total() == c0.rejected_total() &&
                       c.slips == c0.slips;
  std::printf("filter=%s ticks=%ld published=%llu accepted=%llu mode=%s nominal=%d\n", argv[1], n,
              static_cast<unsigned long long>(pub), static_cast<unsigned long long>(acc),
              to_string(rig.executive().mode()), nominal ? 1 : 0);
  if (!nominal)
    std::fprintf(stderr, "received=%llu rejected=%llu (inv %llu gate %llu seq %llu) silent=%llu slips=%llu\n",
                 static_cast<unsigned long long>(c.samples_received),
                 static_cast<unsigned long long>(c.rejected_total()),
                 static_cast<unsigned long long>(c.rejected_invalid), static_cast<unsigned long long>(c.rejected_gate),
                 static_cast<unsigned long long>(c.rejected_sequence), static_cast<unsigned long long>(c.silent_ticks),
                 static_cast<unsigned long long>(c.slips));
  return nominal ? 0 : 1;
}
