#include "bins/config/config_loader.hpp"

#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "bins/config/table_reader.hpp"
#include "load_sections.hpp"

namespace bins {

ConfigResult load_config_string(const std::string& toml_text, const std::string& source_name,
                                Params& out) {
  ConfigResult res;
  toml::parse_result parsed = toml::parse(toml_text, source_name);
  if (!parsed) {
    const toml::parse_error& e = parsed.error();
    std::ostringstream s;
    s << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": TOML syntax error: " << e.description();
    res.error = s.str();
    return res;
  }
  config::ErrorSink err;
  err.source = source_name;
  Params p;  // defaults; copied to `out` only if everything loaded
  config::TableReader root(&parsed.table(), "", err);
  config::load_filter_sections(root, p);
  config::load_program_section(root, p);
  config::load_executive_section(root, p);
  config::load_sim_section(root, p);
  config::load_module_sections(root, p);
  root.finish();
  if (err.failed()) {
    res.error = err.message;
    return res;
  }
  out = p;
  res.ok = true;
  return res;
}

ConfigResult load_config_file(const std::string& path, Params& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ConfigResult r;
    r.error = path + ": cannot open config file";
    return r;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return load_config_string(ss.str(), path, out);
}

}  // namespace bins
