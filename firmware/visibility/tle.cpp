#include "bins/visibility/tle.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace bins::visibility {

const char* to_string(TleError e) {
  switch (e) {
    case TleError::kOk: return "ok";
    case TleError::kMissingLine: return "missing line";
    case TleError::kLineLength: return "wrong line length";
    case TleError::kLineNumber: return "wrong line number";
    case TleError::kBadChar: return "invalid character";
    case TleError::kChecksum: return "checksum mismatch";
    case TleError::kFieldFormat: return "malformed field";
    case TleError::kFieldRange: return "field out of range";
    case TleError::kSatnumMismatch: return "catalogue numbers of lines 1 and 2 differ";
    case TleError::kNameTooLong: return "name line too long";
  }
  return "?";
}

int tle_checksum(const char* line, std::size_t len) {
  int sum = 0;
  for (std::size_t i = 0; i < 68 && i < len; ++i) {
    const char c = line[i];
    if (c >= '0' && c <= '9') sum += c - '0';
    else if (c == '-') sum += 1;
  }
  return sum % 10;
}

namespace {

struct Field {
  const char* p;
  std::size_t n;
};

// Columns are 1-based inclusive as in the TLE documentation.
Field cols(const char* line, int a, int b) { return Field{line + (a - 1), static_cast<std::size_t>(b - a + 1)}; }

Field trim(Field f) {
  while (f.n > 0 && f.p[0] == ' ') {
    ++f.p;
    --f.n;
  }
  while (f.n > 0 && f.p[f.n - 1] == ' ') --f.n;
  return f;
}

bool parse_double(Field f, double& v) {
  f = trim(f);
  if (f.n == 0 || f.n > 31) return false;
  char buf[34];
  std::size_t k = 0;
  std::size_t i = 0;
  if (f.p[0] == '+') i = 1;
  for (; i < f.n; ++i) {
    const char c = f.p[i];
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-')) return false;
    buf[k++] = c;
  }
  // from_chars rejects ".5" -> prefix a zero where needed.
  char tmp[36];
  std::size_t m = 0;
  std::size_t j = 0;
  if (k > 0 && buf[0] == '-') {
    tmp[m++] = '-';
    j = 1;
  }
  if (j < k && buf[j] == '.') tmp[m++] = '0';
  for (; j < k; ++j) tmp[m++] = buf[j];
  if (m == 0 || (m == 1 && tmp[0] == '-')) return false;
  const auto r = std::from_chars(tmp, tmp + m, v, std::chars_format::fixed);
  return r.ec == std::errc() && r.ptr == tmp + m && std::isfinite(v);
}

bool parse_uint(Field f, std::uint32_t& v, bool blank_is_zero) {
  f = trim(f);
  if (f.n == 0) {
    v = 0;
    return blank_is_zero;
  }
  std::uint32_t x = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    if (f.p[i] < '0' || f.p[i] > '9') return false;
    x = x * 10u + static_cast<std::uint32_t>(f.p[i] - '0');
  }
  v = x;
  return true;
}

// " 12345-3" = 0.12345e-3 (assumed leading decimal point, one-digit exponent).
bool parse_exp(Field f, double& v) {
  if (f.n != 8) return false;
  const char s = f.p[0];
  if (s != ' ' && s != '-' && s != '+') return false;
  double mant = 0.0;
  for (int i = 1; i <= 5; ++i) {
    char c = f.p[i];
    if (c == ' ') c = '0';  // some producers pad with blanks
    if (c < '0' || c > '9') return false;
    mant = mant * 10.0 + (c - '0');
  }
  const char es = f.p[6];
  const char ed = f.p[7];
  if ((es != '-' && es != '+' && es != ' ') || ed < '0' || ed > '9') return false;
  const int e = (es == '-' ? -1 : 1) * (ed - '0');
  v = (s == '-' ? -1.0 : 1.0) * mant * 1e-5 * std::pow(10.0, e);
  return true;
}

bool parse_catalog(Field f, std::uint32_t& v) {
  if (f.n != 5) return false;
  if (f.p[0] >= 'A' && f.p[0] <= 'Z') {  // alpha-5: letter = 10.. skipping I and O
    const char c = f.p[0];
    if (c == 'I' || c == 'O') return false;
    std::uint32_t n = static_cast<std::uint32_t>(c - 'A' + 10);
    if (c > 'I') --n;
    if (c > 'O') --n;
    std::uint32_t rest = 0;
    if (!parse_uint(Field{f.p + 1, 4}, rest, false) || trim(Field{f.p + 1, 4}).n != 4) return false;
    v = n * 10000u + rest;
    return true;
  }
  Field t = trim(f);
  if (t.n == 0) return false;
  return parse_uint(t, v, false);
}

struct Ctx {
  TleParseError err;
  bool fail(TleError c, std::uint8_t line, const char* field) {
    if (err.code == TleError::kOk) {
      err.code = c;
      err.line = line;
      err.field = field;
    }
    return false;
  }
};

bool check_line(Ctx& cx, const char* l, std::size_t n, std::uint8_t which, const TleParseOptions& opt) {
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(l[i]);
    if (c < 0x20 || c > 0x7e) return cx.fail(TleError::kBadChar, which, "line");
  }
  while (!opt.allow_trailing_text && n > 69 && l[n - 1] == ' ') --n;
  if (n < 69 || (!opt.allow_trailing_text && n > 69)) return cx.fail(TleError::kLineLength, which, "line");
  if (l[0] != static_cast<char>('0' + which) || l[1] != ' ')
    return cx.fail(TleError::kLineNumber, which, "line number");
  if (opt.verify_checksum) {
    if (l[68] < '0' || l[68] > '9') return cx.fail(TleError::kFieldFormat, which, "checksum");
    if (tle_checksum(l, n) != l[68] - '0') return cx.fail(TleError::kChecksum, which, "checksum");
  }
  return true;
}

bool angle(Ctx& cx, Field f, double& v, double hi, const char* name) {
  if (!parse_double(f, v)) return cx.fail(TleError::kFieldFormat, 2, name);
  if (v < 0.0 || v > hi) return cx.fail(TleError::kFieldRange, 2, name);
  return true;
}

}  // namespace

TleParseError parse_tle_lines(const char* name, std::size_t name_len, const char* l1, std::size_t l1_len,
                              const char* l2, std::size_t l2_len, Tle& out, const TleParseOptions& opt) {
  Ctx cx;
  Tle t;
  if (l1 == nullptr) {
    cx.fail(TleError::kMissingLine, 1, "line");
    return cx.err;
  }
  if (l2 == nullptr) {
    cx.fail(TleError::kMissingLine, 2, "line");
    return cx.err;
  }
  if (name != nullptr) {
    Field nf = trim(Field{name, name_len});
    if (nf.n >= 2 && nf.p[0] == '0' && nf.p[1] == ' ') nf = trim(Field{nf.p + 2, nf.n - 2});
    for (std::size_t i = 0; i < nf.n; ++i) {
      const unsigned char c = static_cast<unsigned char>(nf.p[i]);
      if (c < 0x20 || c > 0x7e) {
        cx.fail(TleError::kBadChar, 0, "name");
        return cx.err;
      }
    }
    if (nf.n > kTleNameMax) {
      cx.fail(TleError::kNameTooLong, 0, "name");
      return cx.err;
    }
    std::memcpy(t.name, nf.p, nf.n);
    t.name[nf.n] = '\0';
    t.has_name = nf.n > 0;
  }
  if (!check_line(cx, l1, l1_len, 1, opt) || !check_line(cx, l2, l2_len, 2, opt)) return cx.err;

  // ---- line 1
  if (!parse_catalog(cols(l1, 3, 7), t.satnum)) {
    cx.fail(TleError::kFieldFormat, 1, "catalogue number");
    return cx.err;
  }
  std::memcpy(t.catalog, l1 + 2, 5);
  t.catalog[5] = '\0';
  t.classification = l1[7] == ' ' ? 'U' : l1[7];
  if (t.classification != 'U' && t.classification != 'C' && t.classification != 'S') {
    cx.fail(TleError::kFieldRange, 1, "classification");
    return cx.err;
  }
  if (l1[8] != ' ' || l1[17] != ' ' || l1[32] != ' ' || l1[43] != ' ' || l1[52] != ' ' || l1[61] != ' ' ||
      l1[63] != ' ') {
    cx.fail(TleError::kFieldFormat, 1, "field separator");
    return cx.err;
  }
  {
    Field d = trim(cols(l1, 10, 17));
    std::memcpy(t.intl_designator, d.p, d.n);
    t.intl_designator[d.n] = '\0';
  }
  std::uint32_t yy = 0;
  if (cols(l1, 19, 20).p[0] == ' ' || !parse_uint(cols(l1, 19, 20), yy, false)) {
    cx.fail(TleError::kFieldFormat, 1, "epoch year");
    return cx.err;
  }
  t.epoch_year = yy < 57 ? 2000 + static_cast<int>(yy) : 1900 + static_cast<int>(yy);
  if (!parse_double(cols(l1, 21, 32), t.epoch_day)) {
    cx.fail(TleError::kFieldFormat, 1, "epoch day");
    return cx.err;
  }
  {
    const bool leap = (t.epoch_year % 4 == 0);  // 1957..2056: century rule not needed
    if (!(t.epoch_day >= 1.0) || t.epoch_day >= (leap ? 367.0 : 366.0)) {
      cx.fail(TleError::kFieldRange, 1, "epoch day");
      return cx.err;
    }
  }
  if (!parse_double(cols(l1, 34, 43), t.ndot_rev_per_day2)) {
    cx.fail(TleError::kFieldFormat, 1, "mean motion derivative");
    return cx.err;
  }
  if (std::fabs(t.ndot_rev_per_day2) >= 1.0) {
    cx.fail(TleError::kFieldRange, 1, "mean motion derivative");
    return cx.err;
  }
  if (!parse_exp(cols(l1, 45, 52), t.nddot_rev_per_day3)) {
    cx.fail(TleError::kFieldFormat, 1, "mean motion second derivative");
    return cx.err;
  }
  if (!parse_exp(cols(l1, 54, 61), t.bstar_per_er)) {
    cx.fail(TleError::kFieldFormat, 1, "bstar");
    return cx.err;
  }
  {
    const char e = l1[62];
    if (e == ' ') t.ephemeris_type = 0;
    else if (e >= '0' && e <= '9') t.ephemeris_type = e - '0';
    else {
      cx.fail(TleError::kFieldFormat, 1, "ephemeris type");
      return cx.err;
    }
  }
  if (!parse_uint(cols(l1, 65, 68), t.element_number, true)) {
    cx.fail(TleError::kFieldFormat, 1, "element set number");
    return cx.err;
  }

  // ---- line 2
  if (l2[7] != ' ' || l2[16] != ' ' || l2[25] != ' ' || l2[33] != ' ' || l2[42] != ' ' || l2[51] != ' ') {
    cx.fail(TleError::kFieldFormat, 2, "field separator");
    return cx.err;
  }
  std::uint32_t sat2 = 0;
  if (!parse_catalog(cols(l2, 3, 7), sat2)) {
    cx.fail(TleError::kFieldFormat, 2, "catalogue number");
    return cx.err;
  }
  if (sat2 != t.satnum) {
    cx.fail(TleError::kSatnumMismatch, 2, "catalogue number");
    return cx.err;
  }
  if (!angle(cx, cols(l2, 9, 16), t.inclination_deg, 180.0, "inclination") ||
      !angle(cx, cols(l2, 18, 25), t.raan_deg, 360.0, "right ascension of ascending node"))
    return cx.err;
  {
    Field e = cols(l2, 27, 33);
    std::uint32_t digits = 0;
    // Seven digits with an assumed leading decimal point; blanks read as zeros.
    char buf[7];
    for (int i = 0; i < 7; ++i) buf[i] = e.p[i] == ' ' ? '0' : e.p[i];
    if (!parse_uint(Field{buf, 7}, digits, false)) {
      cx.fail(TleError::kFieldFormat, 2, "eccentricity");
      return cx.err;
    }
    t.eccentricity = static_cast<double>(digits) * 1e-7;
  }
  if (!angle(cx, cols(l2, 35, 42), t.arg_perigee_deg, 360.0, "argument of perigee") ||
      !angle(cx, cols(l2, 44, 51), t.mean_anomaly_deg, 360.0, "mean anomaly"))
    return cx.err;
  if (!parse_double(cols(l2, 53, 63), t.mean_motion_rev_per_day)) {
    cx.fail(TleError::kFieldFormat, 2, "mean motion");
    return cx.err;
  }
  if (!(t.mean_motion_rev_per_day > 0.0) || t.mean_motion_rev_per_day > 20.0) {
    cx.fail(TleError::kFieldRange, 2, "mean motion");
    return cx.err;
  }
  if (!parse_uint(cols(l2, 64, 68), t.rev_number, true)) {
    cx.fail(TleError::kFieldFormat, 2, "revolution number");
    return cx.err;
  }

  if (!t.has_name) {
    Field c = trim(Field{t.catalog, 5});
    std::memcpy(t.name, c.p, c.n);
    t.name[c.n] = '\0';
  }
  out = t;
  return cx.err;
}

bool parse_next_tle(const char* data, std::size_t len, TleCursor& cur, Tle& out, TleParseError& err,
                    const TleParseOptions& opt) {
  err = TleParseError{};
  struct Line {
    const char* p;
    std::size_t n;
    std::uint32_t no;
  };
  auto next_line = [&](Line& l) -> bool {
    while (cur.pos < len) {
      const std::size_t b = cur.pos;
      while (cur.pos < len && data[cur.pos] != '\n') ++cur.pos;
      std::size_t e = cur.pos;
      if (cur.pos < len) ++cur.pos;
      ++cur.line;
      if (e > b && data[e - 1] == '\r') --e;
      std::size_t k = b;
      while (k < e && (data[k] == ' ' || data[k] == '\t')) ++k;
      if (k == e || data[k] == '#') continue;  // blank or comment
      l = Line{data + b, e - b, cur.line};
      return true;
    }
    return false;
  };
  auto is_data = [](const Line& l, char which) { return l.n >= 2 && l.p[0] == which && l.p[1] == ' '; };
  Line a{};
  if (!next_line(a)) return false;
  Line name{nullptr, 0, 0};
  Line l1 = a;
  if (!is_data(a, '1')) {
    name = a;
    if (!next_line(l1)) {
      err = TleParseError{TleError::kMissingLine, 1, a.no + 1, "line"};
      cur.structural = true;
      return true;
    }
  }
  Line l2{};
  if (!next_line(l2)) {
    err = TleParseError{TleError::kMissingLine, 2, l1.no + 1, "line"};
    cur.structural = true;
    return true;
  }
  cur.entry_line = l1.no;
  err = parse_tle_lines(name.p, name.n, l1.p, l1.n, l2.p, l2.n, out, opt);
  if (err.code != TleError::kOk) {
    err.text_line = err.line == 0 ? name.no : (err.line == 1 ? l1.no : l2.no);
    if (err.line == 0 && name.p == nullptr) err.text_line = l1.no;
  }
  return true;
}

namespace {
TleParseError parse_buffer(const char* data, std::size_t len, Tle* out, std::size_t capacity, std::size_t& count,
                           const TleParseOptions& opt, TleParseError* errors, std::size_t max_errors,
                           std::size_t* n_errors) {
  count = 0;
  TleCursor cur;
  Tle t;
  TleParseError e;
  while (parse_next_tle(data, len, cur, t, e, opt)) {
    if (cur.structural) return e;
    if (count >= capacity) return TleParseError{TleError::kFieldRange, 1, cur.entry_line, "count"};
    if (e.code != TleError::kOk) {
      if (n_errors == nullptr) return e;
      if (*n_errors < max_errors && errors != nullptr) errors[*n_errors] = e;
      ++*n_errors;
      continue;
    }
    out[count++] = t;
  }
  return TleParseError{};
}
}  // namespace

TleParseError parse_tle_buffer(const char* data, std::size_t len, Tle* out, std::size_t capacity, std::size_t& count,
                               const TleParseOptions& opt) {
  return parse_buffer(data, len, out, capacity, count, opt, nullptr, 0, nullptr);
}

std::size_t parse_tle_buffer_skip_bad(const char* data, std::size_t len, Tle* out, std::size_t capacity,
                                      std::size_t& count, TleParseError* errors, std::size_t max_errors,
                                      const TleParseOptions& opt) {
  std::size_t n = 0;
  const TleParseError e = parse_buffer(data, len, out, capacity, count, opt, errors, max_errors, &n);
  if (e.code != TleError::kOk) {  // structural end-of-buffer / capacity errors end the scan
    if (n < max_errors && errors != nullptr) errors[n] = e;
    ++n;
  }
  return n;
}

namespace {
// Mantissa/exponent form used for nddot and bstar: " 12345-3".
bool format_exp(double v, char* out8) {
  if (v == 0.0) {
    std::memcpy(out8, " 00000-0", 8);  // NOLINT(bugprone-not-null-terminated-result): a field, not a string
    return true;
  }
  const double a = std::fabs(v);
  int e = static_cast<int>(std::floor(std::log10(a))) + 1;
  long m = std::lround(a / std::pow(10.0, e) * 1e5);
  if (m >= 100000) {
    m /= 10;
    ++e;
  }
  if (e < -9 || e > 9) return false;
  if (m < 0 || m > 99999) return false;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%c%05ld%c%d", v < 0 ? '-' : ' ', m, e < 0 ? '-' : '+', e < 0 ? -e : e);
  std::memcpy(out8, buf, 8);
  return true;
}
}  // namespace

bool format_tle(const Tle& t, char line1[70], char line2[70]) {
  if (t.satnum > 99999 || t.epoch_year < 1957 || t.epoch_year > 2056) return false;
  char nddot[9] = {}, bstar[9] = {};
  if (!format_exp(t.nddot_rev_per_day3, nddot) || !format_exp(t.bstar_per_er, bstar)) return false;
  char ndot[16];
  if (std::fabs(t.ndot_rev_per_day2) >= 1.0) return false;
  std::snprintf(ndot, sizeof ndot, "%+.8f", t.ndot_rev_per_day2);  // "+0.00000000"
  // Keep the sign column and drop the leading zero: " .00000000" / "-.00000000".
  char ndot10[11];
  ndot10[0] = ndot[0] == '-' ? '-' : ' ';
  std::memcpy(ndot10 + 1, ndot + 2, 9);
  ndot10[10] = '\0';
  const int n1 = std::snprintf(line1, 70, "1 %05uU %-8.8s %02d%012.8f %s %.8s %.8s 0 %4u", t.satnum, t.intl_designator,
                               t.epoch_year % 100, t.epoch_day, ndot10, nddot, bstar, t.element_number % 10000);
  const long ecc = std::lround(t.eccentricity * 1e7);
  if (ecc < 0 || ecc > 9999999) return false;
  const int n2 = std::snprintf(line2, 70, "2 %05u %8.4f %8.4f %07ld %8.4f %8.4f %11.8f%5u", t.satnum, t.inclination_deg,
                               t.raan_deg, ecc, t.arg_perigee_deg, t.mean_anomaly_deg, t.mean_motion_rev_per_day,
                               t.rev_number % 100000);
  if (n1 != 68 || n2 != 68) return false;
  line1[68] = static_cast<char>('0' + tle_checksum(line1, 68));
  line2[68] = static_cast<char>('0' + tle_checksum(line2, 68));
  line1[69] = '\0';
  line2[69] = '\0';
  return true;
}

double tle_epoch_unix_s(const Tle& t) {
  // Days from 1970-01-01 to Jan 1 of the epoch year (proleptic Gregorian).
  const int y = t.epoch_year - 1;
  const long days = 365L * (t.epoch_year - 1970) + (y / 4 - y / 100 + y / 400) - (1969 / 4 - 1969 / 100 + 1969 / 400);
  return static_cast<double>(days) * 86400.0 + (t.epoch_day - 1.0) * 86400.0;
}

}  // namespace bins::visibility
