// Port of Vallado's 2006 SGP4 (C++ reference, opsmode 'i', WGS-72). The
// arithmetic follows the reference operation by operation so results agree
// with tcppver.out to rounding; names follow the reference for traceability.
#include "bins/visibility/sgp4.hpp"

#include <cmath>
#include <numbers>

namespace bins::visibility {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDeg2Rad = std::numbers::pi / 180.0;
constexpr double kX2o3 = 2.0 / 3.0;
constexpr double kTemp4 = 1.5e-12;
constexpr double kRe = Sgp4Constants::kRadiusKm;
constexpr double kJ2 = Sgp4Constants::kJ2;
constexpr double kJ4 = Sgp4Constants::kJ4;
constexpr double kJ3oJ2 = Sgp4Constants::kJ3 / Sgp4Constants::kJ2;
const double kXke = 60.0 / std::sqrt(kRe * kRe * kRe / Sgp4Constants::kMu);
const double kTumin = 1.0 / kXke;
const double kVkmpersec = kRe * kXke / 60.0;

void days2mdhms(int year, double days, int& mon, int& day, int& hr, int& minute, double& sec) {
  int lmonth[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const int dayofyr = static_cast<int>(std::floor(days));
  if (year % 4 == 0) lmonth[1] = 29;
  int i = 1;
  int inttemp = 0;
  while (dayofyr > inttemp + lmonth[i - 1] && i < 12) {
    inttemp += lmonth[i - 1];
    ++i;
  }
  mon = i;
  day = dayofyr - inttemp;
  double temp = (days - dayofyr) * 24.0;
  hr = static_cast<int>(std::floor(temp));
  temp = (temp - hr) * 60.0;
  minute = static_cast<int>(std::floor(temp));
  sec = (temp - minute) * 60.0;
}

void jday(int year, int mon, int day, int hr, int minute, double sec, double& jd, double& jd_frac) {
  jd = 367.0 * year - std::floor((7 * (year + std::floor((mon + 9) / 12.0))) * 0.25) + std::floor(275 * mon / 9.0) +
       day + 1721013.5;
  jd_frac = (sec + minute * 60.0 + hr * 3600.0) / 86400.0;
  if (std::fabs(jd_frac) > 1.0) {
    const double dtt = std::floor(jd_frac);
    jd += dtt;
    jd_frac -= dtt;
  }
}
}  // namespace

const char* to_string(Sgp4Error e) {
  switch (e) {
    case Sgp4Error::kNone: return "ok";
    case Sgp4Error::kMeanEccentricity: return "mean eccentricity out of range (1)";
    case Sgp4Error::kMeanMotion: return "mean motion not positive (2)";
    case Sgp4Error::kPerturbedEcc: return "perturbed eccentricity out of range (3)";
    case Sgp4Error::kSemiLatusRectum: return "semi-latus rectum negative (4)";
    case Sgp4Error::kSubOrbital: return "sub-orbital elements (5)";
    case Sgp4Error::kDecayed: return "satellite has decayed (6)";
  }
  return "?";
}

double Sgp4::gstime(double jdut1) {
  const double tut1 = (jdut1 - 2451545.0) / 36525.0;
  double temp =
      -6.2e-6 * tut1 * tut1 * tut1 + 0.093104 * tut1 * tut1 + (876600.0 * 3600 + 8640184.812866) * tut1 + 67310.54841;
  temp = std::fmod(temp * kDeg2Rad / 240.0, kTwoPi);
  if (temp < 0.0) temp += kTwoPi;
  return temp;
}

Sgp4Error Sgp4::init(const Tle& tle) {
  constexpr double xpdotp = 1440.0 / (2.0 * std::numbers::pi);
  int mon = 0, day = 0, hr = 0, minute = 0;
  double sec = 0.0;
  days2mdhms(tle.epoch_year, tle.epoch_day, mon, day, hr, minute, sec);
  jday(tle.epoch_year, mon, day, hr, minute, sec, jdsatepoch_, jdsatepoch_f_);
  const double no = tle.mean_motion_rev_per_day / xpdotp;
  const double ndot = tle.ndot_rev_per_day2 / (xpdotp * 1440.0);
  const double nddot = tle.nddot_rev_per_day3 / (xpdotp * 1440.0 * 1440);
  const double jd = jdsatepoch_;
  const double jdf = jdsatepoch_f_;
  const Sgp4Error e = init_elements((jd + jdf) - 2433281.5, tle.bstar_per_er, ndot, nddot, tle.eccentricity,
                                    tle.arg_perigee_deg * kDeg2Rad, tle.inclination_deg * kDeg2Rad,
                                    tle.mean_anomaly_deg * kDeg2Rad, no, tle.raan_deg * kDeg2Rad);
  jdsatepoch_ = jd;
  jdsatepoch_f_ = jdf;
  epoch_unix_s_ = tle_epoch_unix_s(tle);
  return e;
}

void Sgp4::dpper(double t, bool init, Dpper& d) const {
  constexpr double zns = 1.19459e-5;
  constexpr double zes = 0.01675;
  constexpr double znl = 1.5835218e-4;
  constexpr double zel = 0.05490;
  double zm = zmos_ + zns * t;
  if (init) zm = zmos_;
  double zf = zm + 2.0 * zes * std::sin(zm);
  double sinzf = std::sin(zf);
  double f2 = 0.5 * sinzf * sinzf - 0.25;
  double f3 = -0.5 * sinzf * std::cos(zf);
  const double ses = se2_ * f2 + se3_ * f3;
  const double sis = si2_ * f2 + si3_ * f3;
  const double sls = sl2_ * f2 + sl3_ * f3 + sl4_ * sinzf;
  const double sghs = sgh2_ * f2 + sgh3_ * f3 + sgh4_ * sinzf;
  const double shs = sh2_ * f2 + sh3_ * f3;
  zm = zmol_ + znl * t;
  if (init) zm = zmol_;
  zf = zm + 2.0 * zel * std::sin(zm);
  sinzf = std::sin(zf);
  f2 = 0.5 * sinzf * sinzf - 0.25;
  f3 = -0.5 * sinzf * std::cos(zf);
  const double sel = ee2_ * f2 + e3_ * f3;
  const double sil = xi2_ * f2 + xi3_ * f3;
  const double sll = xl2_ * f2 + xl3_ * f3 + xl4_ * sinzf;
  const double sghl = xgh2_ * f2 + xgh3_ * f3 + xgh4_ * sinzf;
  const double shll = xh2_ * f2 + xh3_ * f3;
  double pe = ses + sel;
  double pinc = sis + sil;
  double pl = sls + sll;
  double pgh = sghs + sghl;
  double ph = shs + shll;
  if (init) return;  // the reference computes and discards at init
  pe = pe - peo_;
  pinc = pinc - pinco_;
  pl = pl - plo_;
  pgh = pgh - pgho_;
  ph = ph - pho_;
  d.inclp = d.inclp + pinc;
  d.ep = d.ep + pe;
  const double sinip = std::sin(d.inclp);
  const double cosip = std::cos(d.inclp);
  if (d.inclp >= 0.2) {
    ph = ph / sinip;
    pgh = pgh - cosip * ph;
    d.argpp = d.argpp + pgh;
    d.nodep = d.nodep + ph;
    d.mp = d.mp + pl;
  } else {
    // Lyddane modification for low inclination.
    const double sinop = std::sin(d.nodep);
    const double cosop = std::cos(d.nodep);
    double alfdp = sinip * sinop;
    double betdp = sinip * cosop;
    const double dalf = ph * cosop + pinc * cosip * sinop;
    const double dbet = -ph * sinop + pinc * cosip * cosop;
    alfdp = alfdp + dalf;
    betdp = betdp + dbet;
    d.nodep = std::fmod(d.nodep, kTwoPi);
    double xls = d.mp + d.argpp + cosip * d.nodep;
    const double dls = pl + pgh - pinc * d.nodep * sinip;
    xls = xls + dls;
    const double xnoh = d.nodep;
    d.nodep = std::atan2(alfdp, betdp);
    if (std::fabs(xnoh - d.nodep) > std::numbers::pi) {
      if (d.nodep < xnoh) d.nodep = d.nodep + kTwoPi;
      else d.nodep = d.nodep - kTwoPi;
    }
    d.mp = d.mp + pl;
    d.argpp = xls - d.mp - cosip * d.nodep;
  }
}

Sgp4Error Sgp4::init_elements(double epoch, double xbstar, double xndot, double xnddot, double xecco, double xargpo,
                              double xinclo, double xmo, double xno_kozai, double xnodeo) {
  *this = Sgp4{};
  (void)xndot;
  (void)xnddot;  // SGP4 does not use the mean-motion derivatives
  bstar_ = xbstar;
  ecco_ = xecco;
  argpo_ = xargpo;
  inclo_ = xinclo;
  mo_ = xmo;
  no_kozai_ = xno_kozai;
  nodeo_ = xnodeo;

  const double ss = 78.0 / kRe + 1.0;
  const double qzms2ttemp = (120.0 - 78.0) / kRe;
  const double qzms2t = qzms2ttemp * qzms2ttemp * qzms2ttemp * qzms2ttemp;

  // ---- initl
  const double eccsq = ecco_ * ecco_;
  const double omeosq = 1.0 - eccsq;
  const double rteosq = std::sqrt(omeosq);
  const double cosio = std::cos(inclo_);
  const double cosio2 = cosio * cosio;
  const double ak = std::pow(kXke / no_kozai_, kX2o3);
  const double d1 = 0.75 * kJ2 * (3.0 * cosio2 - 1.0) / (rteosq * omeosq);
  double del = d1 / (ak * ak);
  const double adel = ak * (1.0 - del * del - del * (1.0 / 3.0 + 134.0 * del * del / 81.0));
  del = d1 / (adel * adel);
  no_unkozai_ = no_kozai_ / (1.0 + del);
  const double ao = std::pow(kXke / no_unkozai_, kX2o3);
  const double sinio = std::sin(inclo_);
  const double po = ao * omeosq;
  const double con42 = 1.0 - 5.0 * cosio2;
  con41_ = -con42 - cosio2 - cosio2;
  const double posq = po * po;
  const double rp = ao * (1.0 - ecco_);
  gsto_ = gstime(epoch + 2433281.5);

  a_ = std::pow(no_unkozai_ * kTumin, -2.0 / 3.0);

  if (omeosq >= 0.0 || no_unkozai_ >= 0.0) {
    isimp_ = rp < (220.0 / kRe + 1.0);
    double sfour = ss;
    double qzms24 = qzms2t;
    const double perige = (rp - 1.0) * kRe;
    if (perige < 156.0) {
      sfour = perige - 78.0;
      if (perige < 98.0) sfour = 20.0;
      const double qzms24temp = (120.0 - sfour) / kRe;
      qzms24 = qzms24temp * qzms24temp * qzms24temp * qzms24temp;
      sfour = sfour / kRe + 1.0;
    }
    const double pinvsq = 1.0 / posq;
    const double tsi = 1.0 / (ao - sfour);
    eta_ = ao * ecco_ * tsi;
    const double etasq = eta_ * eta_;
    const double eeta = ecco_ * eta_;
    const double psisq = std::fabs(1.0 - etasq);
    const double coef = qzms24 * std::pow(tsi, 4.0);
    const double coef1 = coef / std::pow(psisq, 3.5);
    const double cc2 = coef1 * no_unkozai_ *
                       (ao * (1.0 + 1.5 * etasq + eeta * (4.0 + etasq)) +
                        0.375 * kJ2 * tsi / psisq * con41_ * (8.0 + 3.0 * etasq * (8.0 + etasq)));
    cc1_ = bstar_ * cc2;
    double cc3 = 0.0;
    if (ecco_ > 1.0e-4) cc3 = -2.0 * coef * tsi * kJ3oJ2 * no_unkozai_ * sinio / ecco_;
    x1mth2_ = 1.0 - cosio2;
    cc4_ = 2.0 * no_unkozai_ * coef1 * ao * omeosq *
           (eta_ * (2.0 + 0.5 * etasq) + ecco_ * (0.5 + 2.0 * etasq) -
            kJ2 * tsi / (ao * psisq) *
                (-3.0 * con41_ * (1.0 - 2.0 * eeta + etasq * (1.5 - 0.5 * eeta)) +
                 0.75 * x1mth2_ * (2.0 * etasq - eeta * (1.0 + etasq)) * std::cos(2.0 * argpo_)));
    cc5_ = 2.0 * coef1 * ao * omeosq * (1.0 + 2.75 * (etasq + eeta) + eeta * etasq);
    const double cosio4 = cosio2 * cosio2;
    const double temp1 = 1.5 * kJ2 * pinvsq * no_unkozai_;
    const double temp2 = 0.5 * temp1 * kJ2 * pinvsq;
    const double temp3 = -0.46875 * kJ4 * pinvsq * pinvsq * no_unkozai_;
    mdot_ =
        no_unkozai_ + 0.5 * temp1 * rteosq * con41_ + 0.0625 * temp2 * rteosq * (13.0 - 78.0 * cosio2 + 137.0 * cosio4);
    argpdot_ = (-0.5 * temp1 * con42 + 0.0625 * temp2 * (7.0 - 114.0 * cosio2 + 395.0 * cosio4) +
                temp3 * (3.0 - 36.0 * cosio2 + 49.0 * cosio4));
    const double xhdot1 = -temp1 * cosio;
    nodedot_ = xhdot1 + (0.5 * temp2 * (4.0 - 19.0 * cosio2) + 2.0 * temp3 * (3.0 - 7.0 * cosio2)) * cosio;
    const double xpidot = argpdot_ + nodedot_;
    omgcof_ = bstar_ * cc3 * std::cos(argpo_);
    xmcof_ = 0.0;
    if (ecco_ > 1.0e-4) xmcof_ = -kX2o3 * coef * bstar_ / eeta;
    nodecf_ = 3.5 * omeosq * xhdot1 * cc1_;
    t2cof_ = 1.5 * cc1_;
    if (std::fabs(cosio + 1.0) > 1.5e-12) xlcof_ = -0.25 * kJ3oJ2 * sinio * (3.0 + 5.0 * cosio) / (1.0 + cosio);
    else xlcof_ = -0.25 * kJ3oJ2 * sinio * (3.0 + 5.0 * cosio) / kTemp4;
    aycof_ = -0.5 * kJ3oJ2 * sinio;
    const double delmotemp = 1.0 + eta_ * std::cos(mo_);
    delmo_ = delmotemp * delmotemp * delmotemp;
    sinmao_ = std::sin(mo_);
    x7thm1_ = 7.0 * cosio2 - 1.0;

    if ((2 * std::numbers::pi / no_unkozai_) >= 225.0) {
      method_deep_ = true;
      isimp_ = true;
      const double tc = 0.0;
      // ---- dscom
      constexpr double zes = 0.01675, zel = 0.05490, c1ss = 2.9864797e-6, c1l = 4.7968065e-7;
      constexpr double zsinis = 0.39785416, zcosis = 0.91744867, zcosgs = 0.1945905;
      constexpr double zsings = -0.98088458;
      const double nm = no_unkozai_;
      const double em = ecco_;
      const double snodm = std::sin(nodeo_);
      const double cnodm = std::cos(nodeo_);
      const double sinomm = std::sin(argpo_);
      const double cosomm = std::cos(argpo_);
      const double sinim = std::sin(inclo_);
      const double cosim = std::cos(inclo_);
      const double emsq = em * em;
      const double betasq = 1.0 - emsq;
      const double rtemsq = std::sqrt(betasq);
      peo_ = pinco_ = plo_ = pgho_ = pho_ = 0.0;
      const double day = epoch + 18261.5 + tc / 1440.0;
      const double xnodce = std::fmod(4.5236020 - 9.2422029e-4 * day, kTwoPi);
      const double stem = std::sin(xnodce);
      const double ctem = std::cos(xnodce);
      const double zcosil = 0.91375164 - 0.03568096 * ctem;
      const double zsinil = std::sqrt(1.0 - zcosil * zcosil);
      const double zsinhl = 0.089683511 * stem / zsinil;
      const double zcoshl = std::sqrt(1.0 - zsinhl * zsinhl);
      const double gam = 5.8351514 + 0.0019443680 * day;
      double zx = 0.39785416 * stem / zsinil;
      const double zy = zcoshl * ctem + 0.91744867 * zsinhl * stem;
      zx = std::atan2(zx, zy);
      zx = gam + zx - xnodce;
      const double zcosgl = std::cos(zx);
      const double zsingl = std::sin(zx);
      double zcosg = zcosgs, zsing = zsings, zcosi = zcosis, zsini = zsinis;
      double zcosh = cnodm, zsinh = snodm, cc = c1ss;
      const double xnoi = 1.0 / nm;
      double s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
      double ss1 = 0, ss2 = 0, ss3 = 0, ss4 = 0, ss5 = 0, ss6 = 0, ss7 = 0;
      double z1 = 0, z2 = 0, z3 = 0, z11 = 0, z12 = 0, z13 = 0, z21 = 0, z22 = 0, z23 = 0;
      double z31 = 0, z32 = 0, z33 = 0;
      double sz1 = 0, sz2 = 0, sz3 = 0, sz11 = 0, sz12 = 0, sz13 = 0, sz21 = 0, sz22 = 0;
      double sz23 = 0, sz31 = 0, sz32 = 0, sz33 = 0;
      for (int lsflg = 1; lsflg <= 2; ++lsflg) {
        const double a1 = zcosg * zcosh + zsing * zcosi * zsinh;
        const double a3 = -zsing * zcosh + zcosg * zcosi * zsinh;
        const double a7 = -zcosg * zsinh + zsing * zcosi * zcosh;
        const double a8 = zsing * zsini;
        const double a9 = zsing * zsinh + zcosg * zcosi * zcosh;
        const double a10 = zcosg * zsini;
        const double a2 = cosim * a7 + sinim * a8;
        const double a4 = cosim * a9 + sinim * a10;
        const double a5 = -sinim * a7 + cosim * a8;
        const double a6 = -sinim * a9 + cosim * a10;
        const double x1 = a1 * cosomm + a2 * sinomm;
        const double x2 = a3 * cosomm + a4 * sinomm;
        const double x3 = -a1 * sinomm + a2 * cosomm;
        const double x4 = -a3 * sinomm + a4 * cosomm;
        const double x5 = a5 * sinomm;
        const double x6 = a6 * sinomm;
        const double x7 = a5 * cosomm;
        const double x8 = a6 * cosomm;
        z31 = 12.0 * x1 * x1 - 3.0 * x3 * x3;
        z32 = 24.0 * x1 * x2 - 6.0 * x3 * x4;
        z33 = 12.0 * x2 * x2 - 3.0 * x4 * x4;
        z1 = 3.0 * (a1 * a1 + a2 * a2) + z31 * emsq;
        z2 = 6.0 * (a1 * a3 + a2 * a4) + z32 * emsq;
        z3 = 3.0 * (a3 * a3 + a4 * a4) + z33 * emsq;
        z11 = -6.0 * a1 * a5 + emsq * (-24.0 * x1 * x7 - 6.0 * x3 * x5);
        z12 = -6.0 * (a1 * a6 + a3 * a5) + emsq * (-24.0 * (x2 * x7 + x1 * x8) - 6.0 * (x3 * x6 + x4 * x5));
        z13 = -6.0 * a3 * a6 + emsq * (-24.0 * x2 * x8 - 6.0 * x4 * x6);
        z21 = 6.0 * a2 * a5 + emsq * (24.0 * x1 * x5 - 6.0 * x3 * x7);
        z22 = 6.0 * (a4 * a5 + a2 * a6) + emsq * (24.0 * (x2 * x5 + x1 * x6) - 6.0 * (x4 * x7 + x3 * x8));
        z23 = 6.0 * a4 * a6 + emsq * (24.0 * x2 * x6 - 6.0 * x4 * x8);
        z1 = z1 + z1 + betasq * z31;
        z2 = z2 + z2 + betasq * z32;
        z3 = z3 + z3 + betasq * z33;
        s3 = cc * xnoi;
        s2 = -0.5 * s3 / rtemsq;
        s4 = s3 * rtemsq;
        s1 = -15.0 * em * s4;
        s5 = x1 * x3 + x2 * x4;
        s6 = x2 * x3 + x1 * x4;
        s7 = x2 * x4 - x1 * x3;
        if (lsflg == 1) {
          ss1 = s1;
          ss2 = s2;
          ss3 = s3;
          ss4 = s4;
          ss5 = s5;
          ss6 = s6;
          ss7 = s7;
          sz1 = z1;
          sz2 = z2;
          sz3 = z3;
          sz11 = z11;
          sz12 = z12;
          sz13 = z13;
          sz21 = z21;
          sz22 = z22;
          sz23 = z23;
          sz31 = z31;
          sz32 = z32;
          sz33 = z33;
          zcosg = zcosgl;
          zsing = zsingl;
          zcosi = zcosil;
          zsini = zsinil;
          zcosh = zcoshl * cnodm + zsinhl * snodm;
          zsinh = snodm * zcoshl - cnodm * zsinhl;
          cc = c1l;
        }
      }
      zmol_ = std::fmod(4.7199672 + 0.22997150 * day - gam, kTwoPi);
      zmos_ = std::fmod(6.2565837 + 0.017201977 * day, kTwoPi);
      se2_ = 2.0 * ss1 * ss6;
      se3_ = 2.0 * ss1 * ss7;
      si2_ = 2.0 * ss2 * sz12;
      si3_ = 2.0 * ss2 * (sz13 - sz11);
      sl2_ = -2.0 * ss3 * sz2;
      sl3_ = -2.0 * ss3 * (sz3 - sz1);
      sl4_ = -2.0 * ss3 * (-21.0 - 9.0 * emsq) * zes;
      sgh2_ = 2.0 * ss4 * sz32;
      sgh3_ = 2.0 * ss4 * (sz33 - sz31);
      sgh4_ = -18.0 * ss4 * zes;
      sh2_ = -2.0 * ss2 * sz22;
      sh3_ = -2.0 * ss2 * (sz23 - sz21);
      ee2_ = 2.0 * s1 * s6;
      e3_ = 2.0 * s1 * s7;
      xi2_ = 2.0 * s2 * z12;
      xi3_ = 2.0 * s2 * (z13 - z11);
      xl2_ = -2.0 * s3 * z2;
      xl3_ = -2.0 * s3 * (z3 - z1);
      xl4_ = -2.0 * s3 * (-21.0 - 9.0 * emsq) * zel;
      xgh2_ = 2.0 * s4 * z32;
      xgh3_ = 2.0 * s4 * (z33 - z31);
      xgh4_ = -18.0 * s4 * zel;
      xh2_ = -2.0 * s2 * z22;
      xh3_ = -2.0 * s2 * (z23 - z21);
      // dpper(init='y') is a no-op in this revision.

      // ---- dsinit
      constexpr double q22 = 1.7891679e-6, q31 = 2.1460748e-6, q33 = 2.2123015e-7;
      constexpr double root22 = 1.7891679e-6, root44 = 7.3636953e-9, root54 = 2.1765803e-9;
      constexpr double rptim = 4.37526908801129966e-3;
      constexpr double root32 = 3.7393792e-7, root52 = 1.1428639e-7;
      constexpr double znl = 1.5835218e-4, zns = 1.19459e-5;
      const double inclm = inclo_;
      irez_ = 0;
      if (nm < 0.0052359877 && nm > 0.0034906585) irez_ = 1;
      if (nm >= 8.26e-3 && nm <= 9.24e-3 && em >= 0.5) irez_ = 2;
      const double ses = ss1 * zns * ss5;
      const double sis = ss2 * zns * (sz11 + sz13);
      const double sls = -zns * ss3 * (sz1 + sz3 - 14.0 - 6.0 * emsq);
      const double sghs = ss4 * zns * (sz31 + sz33 - 6.0);
      double shs = -zns * ss2 * (sz21 + sz23);
      if (inclm < 5.2359877e-2 || inclm > std::numbers::pi - 5.2359877e-2) shs = 0.0;
      if (sinim != 0.0) shs = shs / sinim;
      const double sgs = sghs - cosim * shs;
      dedt_ = ses + s1 * znl * s5;
      didt_ = sis + s2 * znl * (z11 + z13);
      dmdt_ = sls - znl * s3 * (z1 + z3 - 14.0 - 6.0 * emsq);
      const double sghl = s4 * znl * (z31 + z33 - 6.0);
      double shll = -znl * s2 * (z21 + z23);
      if (inclm < 5.2359877e-2 || inclm > std::numbers::pi - 5.2359877e-2) shll = 0.0;
      domdt_ = sgs + sghl;
      dnodt_ = shs;
      if (sinim != 0.0) {
        domdt_ = domdt_ - cosim / sinim * shll;
        dnodt_ = dnodt_ + shll / sinim;
      }
      const double theta = std::fmod(gsto_ + tc * rptim, kTwoPi);
      if (irez_ != 0) {
        const double aonv = std::pow(nm / kXke, kX2o3);
        if (irez_ == 2) {
          const double cosisq = cosim * cosim;
          const double e = ecco_;
          const double esq = eccsq;
          const double eoc = e * esq;
          const double g201 = -0.306 - (e - 0.64) * 0.440;
          double g211 = 0, g310 = 0, g322 = 0, g410 = 0, g422 = 0, g520 = 0, g533 = 0, g521 = 0, g532 = 0;
          if (e <= 0.65) {
            g211 = 3.616 - 13.2470 * e + 16.2900 * esq;
            g310 = -19.302 + 117.3900 * e - 228.4190 * esq + 156.5910 * eoc;
            g322 = -18.9068 + 109.7927 * e - 214.6334 * esq + 146.5816 * eoc;
            g410 = -41.122 + 242.6940 * e - 471.0940 * esq + 313.9530 * eoc;
            g422 = -146.407 + 841.8800 * e - 1629.014 * esq + 1083.4350 * eoc;
            g520 = -532.114 + 3017.977 * e - 5740.032 * esq + 3708.2760 * eoc;
          } else {
            g211 = -72.099 + 331.819 * e - 508.738 * esq + 266.724 * eoc;
            g310 = -346.844 + 1582.851 * e - 2415.925 * esq + 1246.113 * eoc;
            g322 = -342.585 + 1554.908 * e - 2366.899 * esq + 1215.972 * eoc;
            g410 = -1052.797 + 4758.686 * e - 7193.992 * esq + 3651.957 * eoc;
            g422 = -3581.690 + 16178.110 * e - 24462.770 * esq + 12422.520 * eoc;
            if (e > 0.715) g520 = -5149.66 + 29936.92 * e - 54087.36 * esq + 31324.56 * eoc;
            else g520 = 1464.74 - 4664.75 * e + 3763.64 * esq;
          }
          if (e < 0.7) {
            g533 = -919.22770 + 4988.6100 * e - 9064.7700 * esq + 5542.21 * eoc;
            g521 = -822.71072 + 4568.6173 * e - 8491.4146 * esq + 5337.524 * eoc;
            g532 = -853.66600 + 4690.2500 * e - 8624.7700 * esq + 5341.4 * eoc;
          } else {
            g533 = -37995.780 + 161616.52 * e - 229838.20 * esq + 109377.94 * eoc;
            g521 = -51752.104 + 218913.95 * e - 309468.16 * esq + 146349.42 * eoc;
            g532 = -40023.880 + 170470.89 * e - 242699.48 * esq + 115605.82 * eoc;
          }
          const double sini2 = sinim * sinim;
          const double f220 = 0.75 * (1.0 + 2.0 * cosim + cosisq);
          const double f221 = 1.5 * sini2;
          const double f321 = 1.875 * sinim * (1.0 - 2.0 * cosim - 3.0 * cosisq);
          const double f322 = -1.875 * sinim * (1.0 + 2.0 * cosim - 3.0 * cosisq);
          const double f441 = 35.0 * sini2 * f220;
          const double f442 = 39.3750 * sini2 * sini2;
          const double f522 =
              9.84375 * sinim *
              (sini2 * (1.0 - 2.0 * cosim - 5.0 * cosisq) + 0.33333333 * (-2.0 + 4.0 * cosim + 6.0 * cosisq));
          const double f523 = sinim * (4.92187512 * sini2 * (-2.0 - 4.0 * cosim + 10.0 * cosisq) +
                                       6.56250012 * (1.0 + 2.0 * cosim - 3.0 * cosisq));
          const double f542 = 29.53125 * sinim * (2.0 - 8.0 * cosim + cosisq * (-12.0 + 8.0 * cosim + 10.0 * cosisq));
          const double f543 = 29.53125 * sinim * (-2.0 - 8.0 * cosim + cosisq * (12.0 + 8.0 * cosim - 10.0 * cosisq));
          const double xno2 = nm * nm;
          const double ainv2 = aonv * aonv;
          double temp1b = 3.0 * xno2 * ainv2;
          double temp = temp1b * root22;
          d2201_ = temp * f220 * g201;
          d2211_ = temp * f221 * g211;
          temp1b = temp1b * aonv;
          temp = temp1b * root32;
          d3210_ = temp * f321 * g310;
          d3222_ = temp * f322 * g322;
          temp1b = temp1b * aonv;
          temp = 2.0 * temp1b * root44;
          d4410_ = temp * f441 * g410;
          d4422_ = temp * f442 * g422;
          temp1b = temp1b * aonv;
          temp = temp1b * root52;
          d5220_ = temp * f522 * g520;
          d5232_ = temp * f523 * g532;
          temp = 2.0 * temp1b * root54;
          d5421_ = temp * f542 * g521;
          d5433_ = temp * f543 * g533;
          xlamo_ = std::fmod(mo_ + nodeo_ + nodeo_ - theta - theta, kTwoPi);
          xfact_ = mdot_ + dmdt_ + 2.0 * (nodedot_ + dnodt_ - rptim) - no_unkozai_;
        }
        if (irez_ == 1) {
          const double g200 = 1.0 + emsq * (-2.5 + 0.8125 * emsq);
          const double g310 = 1.0 + 2.0 * emsq;
          const double g300 = 1.0 + emsq * (-6.0 + 6.60937 * emsq);
          const double f220 = 0.75 * (1.0 + cosim) * (1.0 + cosim);
          const double f311 = 0.9375 * sinim * sinim * (1.0 + 3.0 * cosim) - 0.75 * (1.0 + cosim);
          double f330 = 1.0 + cosim;
          f330 = 1.875 * f330 * f330 * f330;
          del1_ = 3.0 * nm * nm * aonv * aonv;
          del2_ = 2.0 * del1_ * f220 * g200 * q22;
          del3_ = 3.0 * del1_ * f330 * g300 * q33 * aonv;
          del1_ = del1_ * f311 * g310 * q31 * aonv;
          xlamo_ = std::fmod(mo_ + nodeo_ + argpo_ - theta, kTwoPi);
          xfact_ = mdot_ + xpidot - rptim + dmdt_ + domdt_ + dnodt_ - no_unkozai_;
        }
      }
    }
    if (!isimp_) {
      const double cc1sq = cc1_ * cc1_;
      d2_ = 4.0 * ao * tsi * cc1sq;
      const double temp = d2_ * tsi * cc1_ / 3.0;
      d3_ = (17.0 * ao + sfour) * temp;
      d4_ = 0.5 * temp * ao * tsi * (221.0 * ao + 31.0 * sfour) * cc1_;
      t3cof_ = d2_ + 2.0 * cc1sq;
      t4cof_ = 0.25 * (3.0 * d3_ + cc1_ * (12.0 * d2_ + 10.0 * cc1sq));
      t5cof_ = 0.2 * (3.0 * d4_ + 12.0 * cc1_ * d3_ + 6.0 * d2_ * d2_ + 15.0 * cc1sq * (2.0 * d2_ + cc1sq));
    }
  }
  init_error_ = Sgp4Error::kNone;
  Vec3d r, v;
  const Sgp4Error e = propagate(0.0, r, v);
  init_error_ = e;
  return e;
}

Sgp4Error Sgp4::propagate(double t, Vec3d& r_out, Vec3d& v_out) const {
  if (init_error_ != Sgp4Error::kNone) return init_error_;
  const double xmdf = mo_ + mdot_ * t;
  const double argpdf = argpo_ + argpdot_ * t;
  const double nodedf = nodeo_ + nodedot_ * t;
  double argpm = argpdf;
  double mm = xmdf;
  const double t2 = t * t;
  double nodem = nodedf + nodecf_ * t2;
  double tempa = 1.0 - cc1_ * t;
  double tempe = bstar_ * cc4_ * t;
  double templ = t2cof_ * t2;
  if (!isimp_) {
    const double delomg = omgcof_ * t;
    const double delmtemp = 1.0 + eta_ * std::cos(xmdf);
    const double delm = xmcof_ * (delmtemp * delmtemp * delmtemp - delmo_);
    const double temp = delomg + delm;
    mm = xmdf + temp;
    argpm = argpdf - temp;
    const double t3 = t2 * t;
    const double t4 = t3 * t;
    tempa = tempa - d2_ * t2 - d3_ * t3 - d4_ * t4;
    tempe = tempe + bstar_ * cc5_ * (std::sin(mm) - sinmao_);
    templ = templ + t3cof_ * t3 + t4 * (t4cof_ + t * t5cof_);
  }
  double nm = no_unkozai_;
  double em = ecco_;
  double inclm = inclo_;
  if (method_deep_) {
    // ---- dspace
    constexpr double fasx2 = 0.13130908, fasx4 = 2.8843198, fasx6 = 0.37448087;
    constexpr double g22 = 5.7686396, g32 = 0.95240898, g44 = 1.8014998, g52 = 1.0508330;
    constexpr double g54 = 4.4108898, rptim = 4.37526908801129966e-3;
    constexpr double stepp = 720.0, stepn = -720.0, step2 = 259200.0;
    const double tc = t;
    double dndt = 0.0;
    const double theta = std::fmod(gsto_ + tc * rptim, kTwoPi);
    em = em + dedt_ * t;
    inclm = inclm + didt_ * t;
    argpm = argpm + domdt_ * t;
    nodem = nodem + dnodt_ * t;
    mm = mm + dmdt_ * t;
    double ft = 0.0;
    if (irez_ != 0) {
      double atime = 0.0;
      double xni = no_unkozai_;
      double xli = xlamo_;
      const double delt = t > 0.0 ? stepp : stepn;
      double xndt = 0.0, xldot = 0.0, xnddt = 0.0;
      // Bounded: |t|/720 steps (t is bounded by the caller's span).
      for (;;) {
        if (irez_ != 2) {
          xndt = del1_ * std::sin(xli - fasx2) + del2_ * std::sin(2.0 * (xli - fasx4)) +
                 del3_ * std::sin(3.0 * (xli - fasx6));
          xldot = xni + xfact_;
          xnddt = del1_ * std::cos(xli - fasx2) + 2.0 * del2_ * std::cos(2.0 * (xli - fasx4)) +
                  3.0 * del3_ * std::cos(3.0 * (xli - fasx6));
          xnddt = xnddt * xldot;
        } else {
          const double xomi = argpo_ + argpdot_ * atime;
          const double x2omi = xomi + xomi;
          const double x2li = xli + xli;
          xndt = (d2201_ * std::sin(x2omi + xli - g22) + d2211_ * std::sin(xli - g22) +
                  d3210_ * std::sin(xomi + xli - g32) + d3222_ * std::sin(-xomi + xli - g32) +
                  d4410_ * std::sin(x2omi + x2li - g44) + d4422_ * std::sin(x2li - g44) +
                  d5220_ * std::sin(xomi + xli - g52) + d5232_ * std::sin(-xomi + xli - g52) +
                  d5421_ * std::sin(xomi + x2li - g54) + d5433_ * std::sin(-xomi + x2li - g54));
          xldot = xni + xfact_;
          xnddt = (d2201_ * std::cos(x2omi + xli - g22) + d2211_ * std::cos(xli - g22) +
                   d3210_ * std::cos(xomi + xli - g32) + d3222_ * std::cos(-xomi + xli - g32) +
                   d5220_ * std::cos(xomi + xli - g52) + d5232_ * std::cos(-xomi + xli - g52) +
                   2.0 * (d4410_ * std::cos(x2omi + x2li - g44) + d4422_ * std::cos(x2li - g44) +
                          d5421_ * std::cos(xomi + x2li - g54) + d5433_ * std::cos(-xomi + x2li - g54)));
          xnddt = xnddt * xldot;
        }
        if (std::fabs(t - atime) >= stepp) {
          xli = xli + xldot * delt + xndt * step2;
          xni = xni + xndt * delt + xnddt * step2;
          atime = atime + delt;
        } else {
          ft = t - atime;
          break;
        }
      }
      nm = xni + xndt * ft + xnddt * ft * ft * 0.5;
      const double xl = xli + xldot * ft + xndt * ft * ft * 0.5;
      if (irez_ != 1) {
        mm = xl - 2.0 * nodem + 2.0 * theta;
        dndt = nm - no_unkozai_;
      } else {
        mm = xl - nodem - argpm + theta;
        dndt = nm - no_unkozai_;
      }
      nm = no_unkozai_ + dndt;
    }
  }
  if (nm <= 0.0) return Sgp4Error::kMeanMotion;
  const double am = std::pow((kXke / nm), kX2o3) * tempa * tempa;
  nm = kXke / std::pow(am, 1.5);
  em = em - tempe;
  if (em >= 1.0 || em < -0.001) return Sgp4Error::kMeanEccentricity;
  if (em < 1.0e-6) em = 1.0e-6;
  mm = mm + no_unkozai_ * templ;
  double xlm = mm + argpm + nodem;
  nodem = std::fmod(nodem, kTwoPi);
  argpm = std::fmod(argpm, kTwoPi);
  xlm = std::fmod(xlm, kTwoPi);
  mm = std::fmod(xlm - argpm - nodem, kTwoPi);

  const double sinim = std::sin(inclm);
  const double cosim = std::cos(inclm);
  Dpper d{em, inclm, nodem, argpm, mm};
  double sinip = sinim;
  double cosip = cosim;
  double aycof = aycof_, xlcof = xlcof_, con41 = con41_, x1mth2 = x1mth2_, x7thm1 = x7thm1_;
  if (method_deep_) {
    dpper(t, false, d);
    if (d.inclp < 0.0) {
      d.inclp = -d.inclp;
      d.nodep = d.nodep + std::numbers::pi;
      d.argpp = d.argpp - std::numbers::pi;
    }
    if (d.ep < 0.0 || d.ep > 1.0) return Sgp4Error::kPerturbedEcc;
    sinip = std::sin(d.inclp);
    cosip = std::cos(d.inclp);
    aycof = -0.5 * kJ3oJ2 * sinip;
    if (std::fabs(cosip + 1.0) > 1.5e-12) xlcof = -0.25 * kJ3oJ2 * sinip * (3.0 + 5.0 * cosip) / (1.0 + cosip);
    else xlcof = -0.25 * kJ3oJ2 * sinip * (3.0 + 5.0 * cosip) / kTemp4;
  }
  const double ep = d.ep, xincp = d.inclp, argpp = d.argpp, nodep = d.nodep, mp = d.mp;
  const double axnl = ep * std::cos(argpp);
  double temp = 1.0 / (am * (1.0 - ep * ep));
  const double aynl = ep * std::sin(argpp) + temp * aycof;
  const double xl = mp + argpp + nodep + temp * xlcof * axnl;

  // Kepler's equation, bounded to 10 Newton steps as the reference.
  const double u = std::fmod(xl - nodep, kTwoPi);
  double eo1 = u;
  double tem5 = 9999.9;
  double sineo1 = 0.0, coseo1 = 0.0;
  for (int ktr = 1; std::fabs(tem5) >= 1.0e-12 && ktr <= 10; ++ktr) {
    sineo1 = std::sin(eo1);
    coseo1 = std::cos(eo1);
    tem5 = 1.0 - coseo1 * axnl - sineo1 * aynl;
    tem5 = (u - aynl * coseo1 + axnl * sineo1 - eo1) / tem5;
    if (std::fabs(tem5) >= 0.95) tem5 = tem5 > 0.0 ? 0.95 : -0.95;
    eo1 = eo1 + tem5;
  }
  const double ecose = axnl * coseo1 + aynl * sineo1;
  const double esine = axnl * sineo1 - aynl * coseo1;
  const double el2 = axnl * axnl + aynl * aynl;
  const double pl = am * (1.0 - el2);
  if (pl < 0.0) return Sgp4Error::kSemiLatusRectum;
  const double rl = am * (1.0 - ecose);
  const double rdotl = std::sqrt(am) * esine / rl;
  const double rvdotl = std::sqrt(pl) / rl;
  const double betal = std::sqrt(1.0 - el2);
  temp = esine / (1.0 + betal);
  const double sinu = am / rl * (sineo1 - aynl - axnl * temp);
  const double cosu = am / rl * (coseo1 - axnl + aynl * temp);
  double su = std::atan2(sinu, cosu);
  const double sin2u = (cosu + cosu) * sinu;
  const double cos2u = 1.0 - 2.0 * sinu * sinu;
  temp = 1.0 / pl;
  const double temp1 = 0.5 * kJ2 * temp;
  const double temp2 = temp1 * temp;
  if (method_deep_) {
    const double cosisq = cosip * cosip;
    con41 = 3.0 * cosisq - 1.0;
    x1mth2 = 1.0 - cosisq;
    x7thm1 = 7.0 * cosisq - 1.0;
  }
  const double mrt = rl * (1.0 - 1.5 * temp2 * betal * con41) + 0.5 * temp1 * x1mth2 * cos2u;
  su = su - 0.25 * temp2 * x7thm1 * sin2u;
  const double xnode = nodep + 1.5 * temp2 * cosip * sin2u;
  const double xinc = xincp + 1.5 * temp2 * cosip * sinip * cos2u;
  const double mvt = rdotl - nm * temp1 * x1mth2 * sin2u / kXke;
  const double rvdot = rvdotl + nm * temp1 * (x1mth2 * cos2u + 1.5 * con41) / kXke;
  const double sinsu = std::sin(su);
  const double cossu = std::cos(su);
  const double snod = std::sin(xnode);
  const double cnod = std::cos(xnode);
  const double sini = std::sin(xinc);
  const double cosi = std::cos(xinc);
  const double xmx = -snod * cosi;
  const double xmy = cnod * cosi;
  const double ux = xmx * sinsu + cnod * cossu;
  const double uy = xmy * sinsu + snod * cossu;
  const double uz = sini * sinsu;
  const double vx = xmx * cossu - cnod * sinsu;
  const double vy = xmy * cossu - snod * sinsu;
  const double vz = sini * cossu;
  r_out.x = (mrt * ux) * kRe;
  r_out.y = (mrt * uy) * kRe;
  r_out.z = (mrt * uz) * kRe;
  v_out.x = (mvt * ux + rvdot * vx) * kVkmpersec;
  v_out.y = (mvt * uy + rvdot * vy) * kVkmpersec;
  v_out.z = (mvt * uz + rvdot * vz) * kVkmpersec;
  if (mrt < 1.0) return Sgp4Error::kDecayed;
  return Sgp4Error::kNone;
}

}  // namespace bins::visibility
