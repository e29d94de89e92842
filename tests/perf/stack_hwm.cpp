// Stack high-water mark of the loop: runs N steady-state ticks of the TickRig
// (the executive loop body bins-fw runs: CAN decode, validation, filter step,
// flags, CAN encode) on a pthread whose stack is a buffer painted with a
// pattern, then finds the deepest overwritten byte. The rig is built on the
// main thread (init is not the loop). Prints one line per filter:
//   stack_hwm filter=<name> bytes=<n> of=<stack size>
// Exit 1 if the mark exceeds --limit bytes (default 32768) or nothing was
// painted over (measurement broken).
#include <pthread.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "tick_rig.hpp"

namespace {
constexpr std::size_t kStackBytes = 256 * 1024;
constexpr std::uint8_t kPaint = 0xA5;

struct Job {
  bins::perf::TickRig* rig;
  long ticks;
};

void* run(void* arg) {
  auto* j = static_cast<Job*>(arg);
  for (long k = 0; k < j->ticks; ++k) j->rig->step();
  return nullptr;
}

// Stack grows down: the mark is the distance from the top to the lowest
// byte that no longer holds the paint.
std::size_t measure(bins::FilterKind kind, long ticks) {
  bins::perf::TickRig rig(kind);
  if (!rig.ok()) {
    std::fprintf(stderr, "rig: %s\n", rig.error().c_str());
    std::exit(1);
  }
  for (int k = 0; k < 300; ++k) rig.step();  // lift-off, settled (on the main thread)
  static std::vector<std::uint8_t> stack(kStackBytes);
  std::memset(stack.data(), kPaint, stack.size());
  pthread_attr_t a;
  pthread_attr_init(&a);
  if (pthread_attr_setstack(&a, stack.data(), stack.size()) != 0) std::exit(1);
  Job j{&rig, ticks};
  pthread_t t;
  if (pthread_create(&t, &a, run, &j) != 0) std::exit(1);
  pthread_join(t, nullptr);
  pthread_attr_destroy(&a);
  std::size_t low = 0;
  while (low < stack.size() && stack[low] == kPaint) ++low;
  return stack.size() - low;
}
}  // namespace

int main(int argc, char** argv) {
  std::size_t limit = 32768;
  long ticks = 2000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--limit")) limit = std::strtoul(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--ticks")) ticks = std::strtol(argv[i + 1], nullptr, 10);
  }
  bool ok = true;
  for (auto kind : {bins::FilterKind::kPaper, bins::FilterKind::kFlight}) {
    const std::size_t hwm = measure(kind, ticks);
    std::printf("stack_hwm filter=%s bytes=%zu of=%zu ticks=%ld\n", bins::to_string(kind), hwm, kStackBytes, ticks);
    // glibc puts the thread descriptor/TLS at the top of a user stack, so a
    // working measurement is never 0; it must stay under the limit.
    if (hwm == 0 || hwm > limit) ok = false;
  }
  return ok ? 0 : 1;
}
