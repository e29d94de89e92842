// The paper's truth and error model must stay bit for bit what it was before
// the vehicle-motion and in-run bias models were added (dynamics "paper", the
// default, and every new error term off): a hash of every truth and measured
// bit of whole flights, for several seeds and paper settings, against the
// values the original model produced (captured from it on amd64). bins-sim's
// files are compared the same way in tests/apps/sim_cli_test.sh.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "bins/sim/gyro_model.hpp"

namespace bins::sim {
namespace {

std::uint64_t fnv1a(std::uint64_t h, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    const double d = v[i];
    unsigned char b[sizeof d];
    std::memcpy(b, &d, sizeof d);
    for (unsigned char c : b) h = (h ^ c) * 0x100000001b3ull;
  }
  return h;
}

// Pad 60 s + the 1029 s programme at 25 Hz, as bins-sim samples it.
std::uint64_t flight_hash(const SimParams& s, std::uint64_t seed, std::uint32_t run) {
  GyroModel m(s, FlightProgram::paper2012());
  m.start_run(seed, run);
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::int64_t k = 1; k <= 27225; ++k) {
    const GyroTruthSample g = m.sample(static_cast<double>(k * 40000000) / 1e9);
    h = fnv1a(fnv1a(h, g.truth_dps), g.measured_dps);
  }
  return h;
}

// Expected bits per platform class. The models use only IEEE arithmetic
// (no fused multiply-add: -ffp-contract=off) and glibc's log, exp, expm1,
// sin, cos. Those are the same bits on amd64 (every CPU with FMA, which
// glibc's x86-64 dispatch then uses) and on aarch64: one set of hashes.
// armhf's glibc takes its non-FMA code path, whose results differ in the last
// bit in rare cases (5 of 81,675 values in a paper flight): its own set.
#if defined(__arm__)
constexpr bool kArmhf = true;
#else
constexpr bool kArmhf = false;
#endif

struct Case {
  const char* name;
  std::uint64_t seed;
  std::uint32_t run;
  std::uint64_t expect;      // amd64, aarch64
  std::uint64_t expect_arm;  // armhf
};

SimParams variant(const char* name) {
  SimParams s;
  SimErrorModelParams& e = s.error_model;
  if (std::strcmp(name, "dispersion") == 0) e.stage_rate_dispersion_dps = 0.02;
  if (std::strcmp(name, "power-on") == 0) e.drift_time_origin = DriftTimeOrigin::kPowerOn;
  if (std::strcmp(name, "stage-start") == 0) e.drift_time_origin = DriftTimeOrigin::kStageStart;
  if (std::strcmp(name, "untruncated-degrees") == 0) {
    e.truncate_at_3sigma = false;
    e.misalignment_units = AngleUnits::kDegreesAsNumber;
  }
  return s;
}

TEST(PaperBitIdentity, WholeFlightsHashAsBefore) {
  const Case cases[] = {
      {"default", 1, 0, 0x87f3e5236ecfe131ull, 0xad680dfd764d00a0ull},
      {"default", 7, 3, 0xfd607591e5ba8b98ull, 0xbe5c92651fb1de81ull},
      {"dispersion", 3, 1, 0x4699384b587f84a9ull, 0xae5963073ca090f8ull},
      {"power-on", 2, 0, 0x21a15814872ad169ull, 0x27768195ca5c39d1ull},
      {"stage-start", 2, 5, 0x809ffe49bcd18f2cull, 0xc5a524482c07311bull},
      {"untruncated-degrees", 9, 2, 0xe85e92bb9f27ec4dull, 0xa055586a382486c0ull},
  };
  for (const Case& c : cases) {
    const std::uint64_t h = flight_hash(variant(c.name), c.seed, c.run);
    char got[32];
    std::snprintf(got, sizeof got, "0x%016llxull", static_cast<unsigned long long>(h));
    EXPECT_EQ(h, kArmhf ? c.expect_arm : c.expect)
        << c.name << " seed " << c.seed << " run " << c.run << ": got " << got;
  }
}

// The new models on the same footing: whole-flight hashes captured on amd64
// and armhf; cross builds run this under qemu (aarch64 must match amd64), so
// a platform-dependent bit anywhere in the dynamics or the in-run terms fails.
TEST(PlatformIdentity, EveryDynamicsModelAndThePresetHashAsOnAmd64) {
  const std::uint64_t amd64[] = {0x4bab377296166576ull, 0xe6f458755cd943d3ull, 0x09763c3c4a342320ull,
                                 0x78c72c2844836272ull, 0xbff6a7101f659f0full, 0xd8a3d93f475b6086ull,
                                 0x2cde1e85ba6e310bull, 0x348574dfcd141dcfull};
  const std::uint64_t armhf[] = {0x84486b3f31f57111ull, 0xe6f458755cd943d3ull, 0xf5fc10790af9a23bull,
                                 0xb7d91d538deccdc5ull, 0xa883e4cfd21ca1f5ull, 0xd8a3d93f475b6086ull,
                                 0x73d0cb54ce3bedecull, 0x802f575c7d91d789ull};
  const std::uint64_t* expect = kArmhf ? armhf : amd64;
  for (std::size_t i = 0; i < kDynamicsModelNames.size(); ++i) {
    SimParams s;
    s.dynamics.model = static_cast<DynamicsModel>(i);
    if (i % 2 == 1) s.error_model = SimErrorModelParams::adis16350();  // half of them with the realistic gyro
    const std::uint64_t h = flight_hash(s, 3, 1);
    char got[32];
    std::snprintf(got, sizeof got, "0x%016llxull", static_cast<unsigned long long>(h));
    EXPECT_EQ(h, expect[i]) << kDynamicsModelNames[i] << ": got " << got;
  }
}

}  // namespace
}  // namespace bins::sim
