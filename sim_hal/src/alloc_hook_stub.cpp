// Sanitizer builds: ASan interposes malloc itself, so no counting is possible.
#include "bins/sim/alloc_hook.hpp"

namespace bins::alloc {
void begin_counting() {}
void end_counting() {}
std::uint64_t counted() { return 0; }
void reset() {}
bool hook_linked() { return false; }
}  // namespace bins::alloc
