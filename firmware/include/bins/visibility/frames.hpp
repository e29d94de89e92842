#pragma once
// Frames, time and stations for visibility (the usual SGP4 conventions):
//  - SGP4 output is TEME. TEME -> Earth-fixed (PEF, used as ECEF) by a
//    rotation about z by GMST (IAU 1982, Vallado's gstime) with UT1 = UTC
//    and no polar motion.
//  - Time: UTC seconds since 1970-01-01T00:00:00Z as double (resolution
//    better than 1 us over this century), leap seconds ignored as in TLEs.
//  - Stations: WGS-84 geodetic latitude, longitude (east positive), height
//    above the ellipsoid.
//  - Elevation: geometric (no refraction, no light time, no aberration),
//    above the plane normal to the geodetic vertical. Visible when
//    elevation >= the station's mask.
#include <cstddef>
#include <numbers>

#include "bins/visibility/sgp4.hpp"

namespace bins::visibility {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;
// Mean sidereal rate of GMST 1982 (rad/s).
inline constexpr double kEarthRateRadS = 7.29211585530e-5;
inline constexpr double kWgs84A_km = 6378.137;
inline constexpr double kWgs84F = 1.0 / 298.257223563;
inline constexpr std::size_t kStationNameMax = 32;

// GMST 1982 (rad, [0, 2pi)) at UTC `unix_s`, taking UT1 = UTC.
double gmst82(double unix_s);
// Rotation TEME -> Earth-fixed by `gmst_rad`.
Vec3d teme_to_ecef(const Vec3d& r_teme, double gmst_rad);
// Same with cos/sin(gmst) given (one sincos for several vectors of one time).
inline Vec3d teme_to_ecef(const Vec3d& r, double cos_g, double sin_g) {
  return Vec3d{cos_g * r.x + sin_g * r.y, -sin_g * r.x + cos_g * r.y, r.z};
}

enum class StationError : unsigned char {
  kOk = 0,
  kName,       // empty or longer than kStationNameMax
  kLatitude,   // outside [-90, 90] deg
  kLongitude,  // outside [-180, 360] deg
  kHeight,     // outside [-500, 9000] m
  kMask,       // outside [-5, 89] deg
};
const char* to_string(StationError e);

struct Station {
  char name[kStationNameMax + 1] = {};
  double lat_deg = 0, lon_deg = 0, alt_m = 0, mask_deg = 0;
  // Derived by make_station.
  Vec3d ecef_km;                       // position
  Vec3d up;                            // geodetic vertical (unit)
  Vec3d radial;                        // geocentric direction (unit)
  double radius_km = 0;                // |ecef_km|
  double vertical_deflection_rad = 0;  // angle(up, radial) >= |geodetic - geocentric elevation|
  double sin_mask = 0;
};

StationError make_station(const char* name, double lat_deg, double lon_deg, double alt_m, double mask_deg,
                          Station& out);

// Geodetic elevation (rad) of an Earth-fixed position seen from `s`.
double elevation_rad(const Station& s, const Vec3d& r_ecef_km);
// Same, with its time derivative (rad/s) from the Earth-fixed velocity.
double elevation_rad(const Station& s, const Vec3d& r_ecef_km, const Vec3d& v_ecef_km_s, double& rate_rad_s);
// Earth-fixed velocity from TEME r, v (rotation by GMST minus Earth rotation).
Vec3d teme_to_ecef_velocity(const Vec3d& v_teme, const Vec3d& r_ecef_km, double gmst_rad);
Vec3d teme_to_ecef_velocity(const Vec3d& v_teme, const Vec3d& r_ecef_km, double cos_g, double sin_g);

}  // namespace bins::visibility
