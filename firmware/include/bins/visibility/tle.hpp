#pragma once
// Two-line element sets (NORAD TLE), two-line and three-line (name line) form.
// The parser works on a caller's byte buffer with fixed-size outputs: no heap,
// no exceptions, no locale, so it can be fuzzed directly. Every field is
// range-checked; a TLE with any bad field is rejected as a whole and the error
// names the line (1-based within the TLE: 0 = name line, 1, 2) and the field.
#include <cstddef>
#include <cstdint>

namespace bins::visibility {

inline constexpr std::size_t kTleNameMax = 32;  // longer name lines are rejected

enum class TleError : std::uint8_t {
  kOk = 0,
  kMissingLine,     // end of buffer before line 1 / line 2
  kLineLength,      // line shorter than 69 columns (or longer, unless allowed)
  kLineNumber,      // column 1 is not '1' / '2'
  kBadChar,         // a non-printable / non-ASCII byte
  kChecksum,        // column 69 does not match the modulo-10 sum
  kFieldFormat,     // a field is not a number of the fixed format
  kFieldRange,      // a field is outside its allowed range
  kSatnumMismatch,  // catalogue numbers of lines 1 and 2 differ
  kNameTooLong,     // name line longer than kTleNameMax after trimming
};
const char* to_string(TleError e);

struct TleParseError {
  TleError code = TleError::kOk;
  std::uint8_t line = 0;        // 0 name, 1, 2 (within the TLE)
  std::uint32_t text_line = 0;  // 1-based line number within the buffer
  const char* field = "";       // e.g. "eccentricity" (static string)
};

struct Tle {
  char name[kTleNameMax + 1] = {};  // trimmed name line, or the catalogue number text
  char catalog[6] = {};             // columns 3-7 as written (alpha-5 allowed)
  std::uint32_t satnum = 0;         // decoded catalogue number
  char classification = 'U';
  char intl_designator[9] = {};
  int epoch_year = 2000;            // four digits (57..99 -> 19xx, 00..56 -> 20xx)
  double epoch_day = 1.0;           // day of year with fraction, [1, 367)
  double ndot_rev_per_day2 = 0.0;   // first derivative of mean motion / 2
  double nddot_rev_per_day3 = 0.0;  // second derivative / 6
  double bstar_per_er = 0.0;        // drag term, 1/earth radii
  int ephemeris_type = 0;
  std::uint32_t element_number = 0;
  double inclination_deg = 0.0;          // [0, 180]
  double raan_deg = 0.0;                 // [0, 360]
  double eccentricity = 0.0;             // [0, 1)
  double arg_perigee_deg = 0.0;          // [0, 360]
  double mean_anomaly_deg = 0.0;         // [0, 360]
  double mean_motion_rev_per_day = 0.0;  // (0, 20]
  std::uint32_t rev_number = 0;
  bool has_name = false;
};

struct TleParseOptions {
  bool verify_checksum = true;
  // Vallado's verification file appends start/stop/step after column 69.
  bool allow_trailing_text = false;
};

// Parses one TLE from lines (already split, without line terminators).
// name may be null (two-line form). On failure `out` is not modified.
TleParseError parse_tle_lines(const char* name, std::size_t name_len, const char* l1, std::size_t l1_len,
                              const char* l2, std::size_t l2_len, Tle& out, const TleParseOptions& opt = {});

// Incremental form (a bounded number of TLEs per call, e.g. one slice of a
// background reload): parses the next TLE of data[0..len) at `cur` and
// advances it. False at the end of the buffer (nothing more to parse). True
// when an entry was consumed: `err.code` kOk and `out` filled, or the entry's
// error (`out` unmodified). `cur.structural` is set when the buffer ended in
// the middle of an entry (missing line 1 / 2): nothing follows it.
struct TleCursor {
  std::size_t pos = 0;           // byte offset of the next line
  std::uint32_t line = 0;        // lines consumed (1-based number of the last one)
  std::uint32_t entry_line = 0;  // line number of the last entry's line 1
  bool structural = false;
};
bool parse_next_tle(const char* data, std::size_t len, TleCursor& cur, Tle& out, TleParseError& err,
                    const TleParseOptions& opt = {});

// Parses every TLE in a buffer (two- or three-line form, mixed; LF or CRLF;
// blank lines and lines starting with '#' skipped). Stops at the first bad TLE
// and reports it; on failure `count` holds the TLEs parsed before it (the
// caller decides whether to reject the file; the bad TLE is never stored).
// More than `capacity` TLEs is a kFieldRange error on field "count".
TleParseError parse_tle_buffer(const char* data, std::size_t len, Tle* out, std::size_t capacity, std::size_t& count,
                               const TleParseOptions& opt = {});

// Same, but a bad TLE is skipped (never stored) and reported in errors[0..)
// (at most max_errors kept); parsing goes on. Returns the number of bad TLEs.
std::size_t parse_tle_buffer_skip_bad(const char* data, std::size_t len, Tle* out, std::size_t capacity,
                                      std::size_t& count, TleParseError* errors, std::size_t max_errors,
                                      const TleParseOptions& opt = {});

// Formats `t` as two 69-column lines (NUL-terminated, 70 bytes each) with
// correct checksums. Returns false if a field cannot be represented.
bool format_tle(const Tle& t, char line1[70], char line2[70]);

// Modulo-10 checksum of columns 1-68.
int tle_checksum(const char* line, std::size_t len);

// Epoch as UTC seconds since 1970-01-01 (UTC, leap seconds ignored as in TLEs).
double tle_epoch_unix_s(const Tle& t);

}  // namespace bins::visibility
