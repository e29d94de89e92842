// gtest main with floating-point traps: an invalid operation, a division by
// zero or an overflow anywhere in a test is a SIGFPE, not a silent NaN.
#include <gtest/gtest.h>
#include <cfenv>
#include <cstdlib>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
#if defined(__x86_64__) || defined(__aarch64__)
  if (std::getenv("BINS_NO_FP_TRAPS") == nullptr) { feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW); }
#endif
  return RUN_ALL_TESTS();
}
