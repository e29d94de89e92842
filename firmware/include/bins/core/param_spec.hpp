#pragma once
// One declaration per numeric parameter: its TOML key, the field it fills,
// its range and a line of documentation. A module's parameter table is the
// single owner of those ranges: the config loader reads every key through it,
// the module's configure() re-checks a struct built in code against it, and
// the parameter reference (bins-params) is printed from it. constexpr, no heap.
#include <cmath>
#include <cstddef>

namespace bins {

template <class S>
struct NumberSpec {
  const char* key;   // TOML key inside the module's table
  double S::*field;  // the struct member it sets
  double lo, hi;     // inclusive range
  const char* doc;   // unit and meaning, one line
};

// True when every field of `p` named in `specs` is finite and in its range;
// `bad` (optional) receives the first key that is not.
template <class S, std::size_t N>
bool in_ranges(const S& p, const NumberSpec<S> (&specs)[N], const char** bad = nullptr) {
  for (const NumberSpec<S>& s : specs) {
    const double v = p.*(s.field);
    if (!(std::isfinite(v) && v >= s.lo && v <= s.hi)) {
      if (bad != nullptr) *bad = s.key;
      return false;
    }
  }
  return true;
}

}  // namespace bins
