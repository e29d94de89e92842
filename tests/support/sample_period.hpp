#pragma once
// The paper's sample period, shared by the tests that step filters and models
// by hand (one definition: a unity build merges their files).
namespace bins::test_consts {
inline constexpr double kT = 0.04;  // s (25 Hz)
}  // namespace bins::test_consts
