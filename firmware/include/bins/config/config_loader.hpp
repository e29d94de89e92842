#pragma once
// Loads Params from a TOML file (init only: allocates, never on the flight
// path). Every key is range-checked; an unknown key, a wrong type or an
// out-of-range value fails the load with a message naming the key, the value
// and the allowed range. Nothing is half-applied: on failure `out` is untouched.
#include <string>
#include <vector>

#include "bins/config/params.hpp"

namespace bins {

struct ConfigResult {
  bool ok = false;
  std::string error;  // "file:line:col: key 'filter.paper.x': ..." when !ok
};

ConfigResult load_config_file(const std::string& path, Params& out);
// `keys_looked_up` (optional): every key the loader asked for while loading
// this text, as dotted paths (config::ErrorSink). A section read only when
// present ([program], [visibility], [gpio]) or an array of tables that the
// text lacks is asked for by its name alone.
ConfigResult load_config_string(const std::string& toml_text, const std::string& source_name, Params& out,
                                std::vector<std::string>* keys_looked_up = nullptr);

}  // namespace bins
