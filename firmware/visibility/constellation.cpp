#include "bins/visibility/constellation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "bins/visibility/frames.hpp"

namespace bins::visibility {

AddStatus Constellation::add(const Tle& t, Sgp4Error& e) {
  e = Sgp4Error::kNone;
  if (n_ >= kMaxSatellites) return AddStatus::kFull;
  for (std::size_t i = 0; i < n_; ++i)
    if (std::strcmp(sats_[i].tle.name, t.name) == 0) return AddStatus::kDuplicateName;
  SatelliteInfo& s = sats_[n_];
  s.tle = t;
  e = s.sgp4.init(t);
  if (e != Sgp4Error::kNone) return AddStatus::kSgp4;
  s.family = static_cast<std::uint16_t>(n_);
  s.raan_offset_rad = 0.0;
  ++n_;
  return AddStatus::kOk;
}

namespace {
double wrap2pi(double a) {
  a = std::fmod(a, 2.0 * kPi);
  return a < 0.0 ? a + 2.0 * kPi : a;
}
double ang_diff_deg(double a, double b) {  // |a-b| on the circle, degrees
  double d = std::fmod(std::fabs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}
}  // namespace

void Constellation::group(const GroupingTolerances& tol) {
  nfam_ = 0;
  bool done[kMaxSatellites] = {};
  std::uint16_t shell[kMaxSatellites];
  for (std::size_t i = 0; i < n_; ++i) {
    if (done[i]) continue;
    const Tle& r = sats_[i].tle;
    const double ep = sats_[i].sgp4.epoch_unix_s();
    std::size_t ns = 0;
    for (std::size_t j = i; j < n_; ++j) {
      if (done[j]) continue;
      const Tle& c = sats_[j].tle;
      if (std::fabs(sats_[j].sgp4.epoch_unix_s() - ep) <= tol.epoch_s &&
          std::fabs(c.inclination_deg - r.inclination_deg) <= tol.inclination_deg &&
          std::fabs(c.eccentricity - r.eccentricity) <= tol.eccentricity &&
          std::fabs(c.mean_motion_rev_per_day - r.mean_motion_rev_per_day) <=
              tol.mean_motion_rel * r.mean_motion_rev_per_day) {
        shell[ns++] = static_cast<std::uint16_t>(j);
      }
    }
    // Distinct plane RAANs of the shell.
    double raan[kMaxSatellites];
    std::size_t np = 0;
    for (std::size_t k = 0; k < ns; ++k) {
      const double a = sats_[shell[k]].tle.raan_deg;
      bool found = false;
      for (std::size_t q = 0; q < np && !found; ++q) found = ang_diff_deg(raan[q], a) <= tol.raan_deg;
      if (!found) raan[np++] = a;
    }
    std::sort(raan, raan + np);
    bool even = np >= 2;
    if (even) {
      const double step = raan[1] - raan[0];
      for (std::size_t q = 2; q < np && even; ++q) even = std::fabs((raan[q] - raan[q - 1]) - step) <= tol.raan_deg;
    }
    if (even || np == 1) {
      PlaneFamily& f = fam_[nfam_];
      f = PlaneFamily{};
      f.reference_sat = static_cast<std::uint16_t>(i);
      f.planes = static_cast<std::uint16_t>(np);
      f.satellites = static_cast<std::uint16_t>(ns);
      f.shifted = np > 1;
      for (std::size_t k = 0; k < ns; ++k) {
        SatelliteInfo& s = sats_[shell[k]];
        s.family = static_cast<std::uint16_t>(nfam_);
        s.raan_offset_rad = wrap2pi((s.tle.raan_deg - r.raan_deg) * kRadPerDeg);
        done[shell[k]] = true;
      }
      ++nfam_;
    } else {
      // Uneven planes: each satellite of the shell alone.
      for (std::size_t k = 0; k < ns; ++k) {
        PlaneFamily& f = fam_[nfam_];
        f = PlaneFamily{};
        f.reference_sat = shell[k];
        f.planes = 1;
        f.satellites = 1;
        sats_[shell[k]].family = static_cast<std::uint16_t>(nfam_);
        sats_[shell[k]].raan_offset_rad = 0.0;
        done[shell[k]] = true;
        ++nfam_;
      }
    }
  }
}

const char* to_string(WalkerError e) {
  switch (e) {
    case WalkerError::kOk: return "ok";
    case WalkerError::kPlanes: return "planes must be >= 1 and divide the total";
    case WalkerError::kPhasing: return "phasing must be in [0, planes-1]";
    case WalkerError::kAltitude: return "altitude must be in [150, 50000] km";
    case WalkerError::kInclination: return "inclination must be in [0, 180] deg";
    case WalkerError::kEpoch: return "epoch outside 1957..2056";
    case WalkerError::kCapacity: return "more satellites than the output can hold";
  }
  return "?";
}

void unix_to_year_day(double unix_s, int& year, double& day) {
  const double days = std::floor(unix_s / 86400.0);
  // Civil-from-days (Howard Hinnant), proleptic Gregorian.
  long z = static_cast<long>(days) + 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  long y = yoe + era * 400;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  const long m = mp < 10 ? mp + 3 : mp - 9;
  if (m <= 2) ++y;
  year = static_cast<int>(y);
  Tle t;
  t.epoch_year = year;
  t.epoch_day = 1.0;
  day = 1.0 + (unix_s - tle_epoch_unix_s(t)) / 86400.0;
}

WalkerError walker_delta(const WalkerParams& p, Tle* out, std::size_t capacity) {
  if (p.planes == 0 || p.total == 0 || p.total % p.planes != 0) return WalkerError::kPlanes;
  if (p.phasing >= p.planes) return WalkerError::kPhasing;
  if (!(p.altitude_km >= 150.0 && p.altitude_km <= 50000.0)) return WalkerError::kAltitude;
  if (!(p.inclination_deg >= 0.0 && p.inclination_deg <= 180.0)) return WalkerError::kInclination;
  if (p.total > capacity || p.first_catalog + p.total > 99999) return WalkerError::kCapacity;
  int year = 0;
  double day = 0;
  unix_to_year_day(p.epoch_unix_s, year, day);
  if (year < 1957 || year > 2056) return WalkerError::kEpoch;
  const double a = Sgp4Constants::kRadiusKm + p.altitude_km;
  const double n_rad_s = std::sqrt(Sgp4Constants::kMu / (a * a * a));
  const double n_rev_day = n_rad_s * 86400.0 / (2.0 * kPi);
  const std::uint32_t s = p.total / p.planes;
  for (std::uint32_t k = 0; k < p.total; ++k) {
    const std::uint32_t plane = k / s, slot = k % s;
    Tle t;
    std::snprintf(t.name, sizeof t.name, "%s-%03u-%03u", p.name_prefix, plane + 1, slot + 1);
    t.has_name = true;
    t.satnum = p.first_catalog + k;
    std::snprintf(t.catalog, sizeof t.catalog, "%05u", t.satnum % 100000);
    std::snprintf(t.intl_designator, sizeof t.intl_designator, "%02d%03uA", year % 100, (plane + 1) % 1000u);
    t.epoch_year = year;
    // Round to the TLE's 1e-8 day so the written and the in-memory sets agree.
    t.epoch_day = std::round(day * 1e8) / 1e8;
    t.inclination_deg = std::round(p.inclination_deg * 1e4) / 1e4;
    t.raan_deg = std::round(std::fmod(360.0 * plane / p.planes, 360.0) * 1e4) / 1e4;
    t.eccentricity = 0.0;
    t.arg_perigee_deg = 0.0;
    double m = 360.0 * slot / s + 360.0 * p.phasing * plane / p.total;
    m = std::fmod(m, 360.0);
    t.mean_anomaly_deg = std::round(m * 1e4) / 1e4;
    if (t.mean_anomaly_deg >= 360.0) t.mean_anomaly_deg = 0.0;
    t.mean_motion_rev_per_day = std::round(n_rev_day * 1e8) / 1e8;
    t.element_number = 999;
    out[k] = t;
  }
  return WalkerError::kOk;
}

}  // namespace bins::visibility
