#pragma once
// Loads Params from a TOML file (init only: allocates, never on the flight
// path). Every key is range-checked; an unknown key, a wrong type or an
// out-of-range value fails the load with a message naming the key, the value
// and the allowed range. Nothing is half-applied: on failure `out` is untouched.
#include <string>

#include "bins/config/params.hpp"

namespace bins {

struct ConfigResult {
  bool ok = false;
  std::string error;  // "file:line:col: key 'filter.paper.x': ..." when !ok
};

ConfigResult load_config_file(const std::string& path, Params& out);
ConfigResult load_config_string(const std::string& toml_text, const std::string& source_name,
                                Params& out);

}  // namespace bins
