#pragma once
// SGP4/SDP4 orbit propagator: Vallado, Crawford, Hujsak, Kelso (2006),
// "Revisiting Spacetrack Report #3", with WGS-72 constants and opsmode 'i'
// (improved). Near-Earth (SGP4) and deep-space (SDP4: lunar-solar
// perturbations, 12 h and 24 h resonances) in one fixed-size record.
//
// Output frame: TEME (true equator, mean equinox of date), km and km/s.
// propagate() is const and reentrant: the deep-space resonance integrator is
// restarted from epoch on every call (same numbers as Vallado's cached
// integrator, which also steps from epoch in fixed 720 min steps).
// No heap, no exceptions. Verified against Vallado's SGP4-VER.TLE/tcppver.out
// (tests/firmware/visibility/sgp4_vallado_test.cpp).
#include <cstdint>

#include "bins/visibility/tle.hpp"

namespace bins::visibility {

// Vallado's error codes (satrec.error).
enum class Sgp4Error : std::uint8_t {
  kNone = 0,
  kMeanEccentricity = 1,  // mean eccentricity outside [0, 1) (also -0.001 bound)
  kMeanMotion = 2,        // mean motion <= 0
  kPerturbedEcc = 3,      // perturbed eccentricity outside [0, 1]
  kSemiLatusRectum = 4,   // semi-latus rectum < 0
  kSubOrbital = 5,        // (unused in this revision)
  kDecayed = 6,           // radius < 1 earth radius: satellite has decayed
};
const char* to_string(Sgp4Error e);

struct Vec3d {
  double x = 0.0, y = 0.0, z = 0.0;
};

// WGS-72 constants used by SGP4.
struct Sgp4Constants {
  static constexpr double kMu = 398600.8;  // km^3/s^2
  static constexpr double kRadiusKm = 6378.135;
  static constexpr double kJ2 = 0.001082616;
  static constexpr double kJ3 = -0.00000253881;
  static constexpr double kJ4 = -0.00000165597;
};

class Sgp4 {
 public:
  // Initialises from a parsed TLE. Returns the error of the epoch evaluation
  // (Vallado's sgp4init runs sgp4 at t = 0); on error the record is unusable.
  Sgp4Error init(const Tle& tle);
  // Raw sgp4init arguments (units as Vallado: rad, rad/min, days from 1950-01-00).
  Sgp4Error init_elements(double epoch_days_1950, double bstar, double ndot, double nddot, double ecco, double argpo,
                          double inclo, double mo, double no_kozai, double nodeo);

  // Position r_out (km) and velocity v_out (km/s) in TEME at `t` minutes
  // from epoch (Vallado's tsince). On an error code other than kDecayed,
  // r_out and v_out are not written. kDecayed is returned together with the
  // (sub-surface) state, as Vallado does.
  Sgp4Error propagate(double t, Vec3d& r_out, Vec3d& v_out) const;

  bool valid() const { return init_error_ == Sgp4Error::kNone; }
  bool deep_space() const { return method_deep_; }
  double epoch_jd() const { return jdsatepoch_; }  // integer-ish part (…5)
  double epoch_jd_frac() const { return jdsatepoch_f_; }
  double epoch_unix_s() const { return epoch_unix_s_; }       // UTC seconds since 1970
  double mean_motion_rad_min() const { return no_unkozai_; }  // un-Kozai'd
  double semi_major_axis_er() const { return a_; }
  double ecc() const { return ecco_; }
  double incl_rad() const { return inclo_; }
  double raan_rad() const { return nodeo_; }
  double raan_rate_rad_min() const { return nodedot_ + (method_deep_ ? dnodt_ : 0.0); }
  double argp_rad() const { return argpo_; }
  double mean_anomaly_rad() const { return mo_; }

  // GMST (IAU 1982, Vallado's gstime), radians in [0, 2pi), from a UT1 Julian date.
  static double gstime(double jdut1);

 private:
  struct Dpper {
    double ep, inclp, nodep, argpp, mp;
  };
  void dpper(double t, bool init, Dpper& d) const;

  // Elements (after init, deep-space epoch corrections applied).
  double bstar_ = 0, ecco_ = 0, argpo_ = 0, inclo_ = 0, mo_ = 0, no_kozai_ = 0, nodeo_ = 0;
  double no_unkozai_ = 0, a_ = 0;
  double jdsatepoch_ = 0, jdsatepoch_f_ = 0, epoch_unix_s_ = 0;
  bool method_deep_ = false;
  bool isimp_ = false;
  Sgp4Error init_error_ = Sgp4Error::kMeanMotion;
  // Near-Earth.
  double aycof_ = 0, con41_ = 0, cc1_ = 0, cc4_ = 0, cc5_ = 0, d2_ = 0, d3_ = 0, d4_ = 0;
  double delmo_ = 0, eta_ = 0, argpdot_ = 0, omgcof_ = 0, sinmao_ = 0, t2cof_ = 0, t3cof_ = 0;
  double t4cof_ = 0, t5cof_ = 0, x1mth2_ = 0, x7thm1_ = 0, mdot_ = 0, nodedot_ = 0, xlcof_ = 0;
  double xmcof_ = 0, nodecf_ = 0;
  // Deep space.
  int irez_ = 0;
  double d2201_ = 0, d2211_ = 0, d3210_ = 0, d3222_ = 0, d4410_ = 0, d4422_ = 0, d5220_ = 0;
  double d5232_ = 0, d5421_ = 0, d5433_ = 0, dedt_ = 0, del1_ = 0, del2_ = 0, del3_ = 0;
  double didt_ = 0, dmdt_ = 0, dnodt_ = 0, domdt_ = 0, e3_ = 0, ee2_ = 0, peo_ = 0, pgho_ = 0;
  double pho_ = 0, pinco_ = 0, plo_ = 0, se2_ = 0, se3_ = 0, sgh2_ = 0, sgh3_ = 0, sgh4_ = 0;
  double sh2_ = 0, sh3_ = 0, si2_ = 0, si3_ = 0, sl2_ = 0, sl3_ = 0, sl4_ = 0, gsto_ = 0;
  double xfact_ = 0, xgh2_ = 0, xgh3_ = 0, xgh4_ = 0, xh2_ = 0, xh3_ = 0, xi2_ = 0, xi3_ = 0;
  double xl2_ = 0, xl3_ = 0, xl4_ = 0, xlamo_ = 0, zmol_ = 0, zmos_ = 0;
};

}  // namespace bins::visibility
