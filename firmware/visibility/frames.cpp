#include "bins/visibility/frames.hpp"

#include <cmath>
#include <cstring>

namespace bins::visibility {

double gmst82(double unix_s) {
  // Vallado's gstime with the Julian-century argument formed from Unix time
  // directly (J2000.0 = 946728000 s), which keeps full double precision.
  const double tut1 = (unix_s - 946728000.0) / (86400.0 * 36525.0);
  double temp =
      -6.2e-6 * tut1 * tut1 * tut1 + 0.093104 * tut1 * tut1 + (876600.0 * 3600 + 8640184.812866) * tut1 + 67310.54841;
  temp = std::fmod(temp * kRadPerDeg / 240.0, 2.0 * kPi);
  if (temp < 0.0) temp += 2.0 * kPi;
  return temp;
}

Vec3d teme_to_ecef(const Vec3d& r, double g) { return teme_to_ecef(r, std::cos(g), std::sin(g)); }

const char* to_string(StationError e) {
  switch (e) {
    case StationError::kOk: return "ok";
    case StationError::kName: return "name empty or longer than 32 characters";
    case StationError::kLatitude: return "latitude outside [-90, 90] deg";
    case StationError::kLongitude: return "longitude outside [-180, 360] deg";
    case StationError::kHeight: return "height outside [-500, 9000] m";
    case StationError::kMask: return "elevation mask outside [-5, 89] deg";
  }
  return "?";
}

StationError make_station(const char* name, double lat, double lon, double alt_m, double mask, Station& out) {
  const std::size_t n = name != nullptr ? std::strlen(name) : 0;
  if (n == 0 || n > kStationNameMax) return StationError::kName;
  if (!(lat >= -90.0 && lat <= 90.0)) return StationError::kLatitude;
  if (!(lon >= -180.0 && lon <= 360.0)) return StationError::kLongitude;
  if (!(alt_m >= -500.0 && alt_m <= 9000.0)) return StationError::kHeight;
  if (!(mask >= -5.0 && mask <= 89.0)) return StationError::kMask;
  Station s;
  std::memcpy(s.name, name, n);
  s.lat_deg = lat;
  s.lon_deg = lon;
  s.alt_m = alt_m;
  s.mask_deg = mask;
  const double phi = lat * kRadPerDeg, lam = lon * kRadPerDeg;
  const double e2 = kWgs84F * (2.0 - kWgs84F);
  const double sp = std::sin(phi), cp = std::cos(phi);
  const double nrad = kWgs84A_km / std::sqrt(1.0 - e2 * sp * sp);
  const double h = alt_m / 1000.0;
  s.ecef_km = Vec3d{(nrad + h) * cp * std::cos(lam), (nrad + h) * cp * std::sin(lam), (nrad * (1.0 - e2) + h) * sp};
  s.up = Vec3d{cp * std::cos(lam), cp * std::sin(lam), sp};
  s.radius_km = std::sqrt(s.ecef_km.x * s.ecef_km.x + s.ecef_km.y * s.ecef_km.y + s.ecef_km.z * s.ecef_km.z);
  s.radial = Vec3d{s.ecef_km.x / s.radius_km, s.ecef_km.y / s.radius_km, s.ecef_km.z / s.radius_km};
  const double c = s.up.x * s.radial.x + s.up.y * s.radial.y + s.up.z * s.radial.z;
  s.vertical_deflection_rad = std::acos(std::fmin(1.0, c));
  s.sin_mask = std::sin(mask * kRadPerDeg);
  out = s;
  return StationError::kOk;
}

double elevation_rad(const Station& s, const Vec3d& r) {
  const double dx = r.x - s.ecef_km.x, dy = r.y - s.ecef_km.y, dz = r.z - s.ecef_km.z;
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double sn = (dx * s.up.x + dy * s.up.y + dz * s.up.z) / d;
  return std::asin(std::fmax(-1.0, std::fmin(1.0, sn)));
}

Vec3d teme_to_ecef_velocity(const Vec3d& v_teme, const Vec3d& r_ecef_km, double gmst_rad) {
  return teme_to_ecef_velocity(v_teme, r_ecef_km, std::cos(gmst_rad), std::sin(gmst_rad));
}

Vec3d teme_to_ecef_velocity(const Vec3d& v_teme, const Vec3d& r_ecef_km, double cos_g, double sin_g) {
  const Vec3d vr = teme_to_ecef(v_teme, cos_g, sin_g);
  return Vec3d{vr.x + kEarthRateRadS * r_ecef_km.y, vr.y - kEarthRateRadS * r_ecef_km.x, vr.z};
}

double elevation_rad(const Station& s, const Vec3d& r, const Vec3d& v, double& rate) {
  const double dx = r.x - s.ecef_km.x, dy = r.y - s.ecef_km.y, dz = r.z - s.ecef_km.z;
  const double d2 = dx * dx + dy * dy + dz * dz;
  const double d = std::sqrt(d2);
  const double un = dx * s.up.x + dy * s.up.y + dz * s.up.z;
  const double vn = v.x * s.up.x + v.y * s.up.y + v.z * s.up.z;
  const double dd = (dx * v.x + dy * v.y + dz * v.z) / d;  // range rate
  const double sn = std::fmax(-1.0, std::fmin(1.0, un / d));
  const double ce = std::sqrt(std::fmax(1e-30, 1.0 - sn * sn));
  rate = (vn * d - un * dd) / (d2 * ce);
  return std::asin(sn);
}

}  // namespace bins::visibility
