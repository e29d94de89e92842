#pragma once
// Fixed-size numeric types used across the firmware. Nothing here allocates.
#include <Eigen/Core>
#include <cstdint>

namespace bins {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;

// Axis indices of instrument-frame vectors (ПСК): x roll, y yaw, z pitch.
enum Axis : int { kX = 0, kY = 1, kZ = 2 };
inline constexpr int kNumAxes = 3;

inline constexpr double kNsPerS = 1e9;
inline constexpr std::int64_t kNsPerSInt = 1'000'000'000;

}  // namespace bins
