#include "bins/config/config_loader.hpp"

#include <toml++/toml.h>
#include <fstream>
#include <sstream>

#include "bins/config/table_reader.hpp"
#include "load_sections.hpp"

namespace bins {

namespace {
// Input toml++ 3.3 cannot take safely, rejected before parsing (both found by
// tests/fuzz/fuzz_config): a table header whose name starts with a character
// that cannot start a key ("[+a]", "[[{", "[\x01") reaches parse_key() with a
// broken precondition -- an assertion, or an optimiser assumption under
// NDEBUG with clang (upstream marzer/tomlplusplus#301); and control
// characters, which TOML allows nowhere except tab/LF/CR; and any non-ASCII
// byte: toml++ 3.3's is_whitespace() reaches TOML_UNREACHABLE for many
// non-ASCII characters where it expects a token (e.g. U+0259, U+FEDF), and
// which places those are depends on its own tokenizer, so config files are
// plain ASCII (names, paths and comments included). Headers are found
// with a small lexer (strings, comments, bracket depth of values) so nested
// arrays in values are not mistaken for them.
std::string pre_check(const std::string& t, const std::string& source) {
  const std::size_t n = t.size();
  std::size_t line = 1, line_start = 0, depth = 0;
  bool at_line_start = true;
  auto fail = [&](std::size_t i, const char* what) {
    std::ostringstream s;
    s << source << ":" << line << ":" << (i - line_start + 1) << ": TOML syntax error: " << what;
    return s.str();
  };
  auto key_start = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '"' || c == '\'';
  };
  for (std::size_t i = 0; i < n; ++i) {  // every byte, strings and comments included
    const auto c = static_cast<unsigned char>(t[i]);
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      continue;
    }
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) return fail(i, "control character");
    if (c >= 0x80) return fail(i, "non-ASCII character (config files are ASCII)");
  }
  line = 1;
  line_start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(t[i]);
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      at_line_start = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    const bool first = at_line_start;
    at_line_start = false;
    if (c == '#') {
      while (i + 1 < n && t[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      const bool multi = i + 2 < n && t[i + 1] == t[i] && t[i + 2] == t[i];
      const char q = t[i];
      i += multi ? 3 : 1;
      for (; i < n; ++i) {
        if (q == '"' && t[i] == '\\') {
          ++i;
          continue;
        }
        if (t[i] == '\n') {
          if (!multi) break;
          ++line;
          line_start = i + 1;
          continue;
        }
        if (t[i] == q && (!multi || (i + 2 < n && t[i + 1] == q && t[i + 2] == q))) {
          if (multi) i += 2;
          break;
        }
      }
      if (i < n && t[i] == '\n') {
        ++line;
        line_start = i + 1;
        at_line_start = true;
      }
      continue;
    }
    if (c == '[' && first && depth == 0) {  // table header
      std::size_t k = i + 1;
      if (k < n && t[k] == '[') ++k;
      while (k < n && (t[k] == ' ' || t[k] == '\t')) ++k;
      if (k >= n || !key_start(t[k])) return fail(k, "table name must start with a key");
      i = k - 1;
      continue;
    }
    if (c == '[' || c == '{') ++depth;
    else if ((c == ']' || c == '}') && depth > 0) --depth;
  }
  return {};
}
}  // namespace

ConfigResult load_config_string(const std::string& toml_text, const std::string& source_name, Params& out,
                                std::vector<std::string>* keys_looked_up) {
  ConfigResult res;
  if (const std::string bad = pre_check(toml_text, source_name); !bad.empty()) {
    res.error = bad;
    return res;
  }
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
  err.keys_looked_up = keys_looked_up;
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
