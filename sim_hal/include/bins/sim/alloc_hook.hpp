#pragma once
// Allocation counter for proving "no heap after init". Linking the object
// library bins_alloc_hook replaces the global operator new/delete family and
// interposes malloc/calloc/realloc/posix_memalign/aligned_alloc (glibc
// __libc_* underneath). Counting is per thread: only allocations made by a
// thread between begin_counting() and end_counting() are counted, so a
// multi-threaded harness can count its loop threads only.
#include <cstdint>

namespace bins::alloc {

void begin_counting();
void end_counting();
std::uint64_t counted();  // all threads, since the last reset()
void reset();
bool hook_linked();  // true when the interposer is in the binary

}  // namespace bins::alloc
