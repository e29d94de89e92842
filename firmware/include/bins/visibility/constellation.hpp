#pragma once
// Satellite set with plane grouping, and the Walker-delta generator.
// Init-time only (fixed capacity, no heap).
//
// Grouping (for the fast schedule's plane shift): satellites with the same
// epoch, inclination, eccentricity and mean motion (within tolerances) form a
// shell; a shell's satellites with the same RAAN form a plane; a shell whose
// plane RAANs are evenly spaced (constant step, e.g. 360/P for Walker delta,
// 180/P for a star pattern) becomes one family whose reference plane's
// visibility intervals are shifted in time for the other planes. Satellites
// that fit no such family are handled one by one (a family of one).
#include <cstddef>
#include <cstdint>

#include "bins/visibility/sgp4.hpp"
#include "bins/visibility/tle.hpp"

namespace bins::visibility {

inline constexpr std::size_t kMaxSatellites = 256;

struct GroupingTolerances {
  double epoch_s = 1.0;
  double inclination_deg = 0.05;
  double eccentricity = 1e-3;
  double mean_motion_rel = 1e-4;
  double raan_deg = 0.05;  // same plane / even spacing
};

struct SatelliteInfo {
  Tle tle;
  Sgp4 sgp4;
  std::uint16_t family = 0;    // plane family (index into families)
  double raan_offset_rad = 0;  // RAAN minus the family reference plane's RAAN, [0, 2pi)
};

struct PlaneFamily {
  std::uint16_t reference_sat = 0;  // defines i, RAAN(t), e, a of the reference plane
  std::uint16_t planes = 0;
  std::uint16_t satellites = 0;
  bool shifted = false;  // more than one plane: shift applies
};

enum class AddStatus : std::uint8_t { kOk, kFull, kDuplicateName, kSgp4 };

class Constellation {
 public:
  // Initialises SGP4 for `t`; rejects full sets, duplicate names and SGP4
  // epoch errors (the entry is not added; `e` tells why for kSgp4).
  AddStatus add(const Tle& t, Sgp4Error& e);
  void group(const GroupingTolerances& tol = {});
  std::size_t size() const { return n_; }
  const SatelliteInfo& sat(std::size_t i) const { return sats_[i]; }
  std::size_t family_count() const { return nfam_; }
  const PlaneFamily& family(std::size_t f) const { return fam_[f]; }
  void clear() {
    n_ = 0;
    nfam_ = 0;
  }

 private:
  SatelliteInfo sats_[kMaxSatellites];
  PlaneFamily fam_[kMaxSatellites];
  std::size_t n_ = 0;
  std::size_t nfam_ = 0;
};

struct WalkerParams {
  std::uint32_t total = 24;     // T
  std::uint32_t planes = 3;     // P (divides T)
  std::uint32_t phasing = 1;    // F in [0, P-1]
  double altitude_km = 1414.0;  // circular, above the WGS-72 equatorial radius
  double inclination_deg = 52.0;
  double epoch_unix_s = 0.0;  // UTC
  std::uint32_t first_catalog = 80001;
  const char* name_prefix = "WALKER";
};

enum class WalkerError : std::uint8_t { kOk, kPlanes, kPhasing, kAltitude, kInclination, kEpoch, kCapacity };
const char* to_string(WalkerError e);

// Writes T TLEs (names PREFIX-PPP-SSS, plane/slot from 1) into out[0..T).
WalkerError walker_delta(const WalkerParams& p, Tle* out, std::size_t capacity);

// UTC seconds since 1970 <-> (year, day-of-year with fraction).
void unix_to_year_day(double unix_s, int& year, double& day);

}  // namespace bins::visibility
