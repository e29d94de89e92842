#pragma once
// The flight program: nominal angular rate versus time from lift-off, as a
// piecewise-constant table of stages (paper Table 1 by default). A known input
// of the flight filter's process model; also the truth profile of the sim.
#include <array>
#include <cstddef>

#include "bins/core/types.hpp"

namespace bins {

struct ProgramStage {
  double start_s = 0.0;          // time from lift-off, s (stage i ends where i+1 starts)
  Vec3 rate_dps = Vec3::Zero();  // nominal rate, instrument axes, deg/s
  bool operator==(const ProgramStage&) const = default;
};

struct FlightProgram {
  static constexpr std::size_t kMaxStages = 16;
  std::array<ProgramStage, kMaxStages> stages{};
  std::size_t num_stages = 0;
  double end_s = 0.0;  // end of the last stage (end of powered flight), s

  // Paper Table 1: three stages, pitch rate only.
  static FlightProgram paper2012() {
    FlightProgram p;
    p.stages[0] = {0.0, Vec3(0.0, 0.0, -0.59)};
    p.stages[1] = {110.0, Vec3(0.0, 0.0, -0.11)};
    p.stages[2] = {354.0, Vec3(0.0, 0.0, 0.1)};
    p.num_stages = 3;
    p.end_s = 1029.0;
    return p;
  }

  // Index of the stage active at flight time t (s); -1 before lift-off (t < 0
  // or t < first start). The last stage stays active after end_s.
  int stage_at(double flight_time_s) const {
    int idx = -1;
    for (std::size_t i = 0; i < num_stages; ++i) {
      if (flight_time_s >= stages[i].start_s) idx = static_cast<int>(i);
    }
    return idx;
  }

  // Nominal rate at flight time t; zero on the pad (pad rate is the Earth-rate
  // projection, supplied separately).
  Vec3 nominal_rate_dps(double flight_time_s) const {
    const int i = stage_at(flight_time_s);
    return i < 0 ? Vec3::Zero() : stages[static_cast<std::size_t>(i)].rate_dps;
  }

  double stage_end_s(std::size_t i) const { return i + 1 < num_stages ? stages[i + 1].start_s : end_s; }
  bool operator==(const FlightProgram&) const = default;
};

}  // namespace bins
