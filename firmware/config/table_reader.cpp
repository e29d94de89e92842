#include "bins/config/table_reader.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace bins::config {

namespace {
std::string range_text(double lo, double hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}
}  // namespace

void ErrorSink::fail(const toml::node* where, const std::string& key, const std::string& what) {
  if (failed()) return;
  std::ostringstream s;
  s << source;
  if (where != nullptr && where->source().begin.line > 0) {
    s << ":" << where->source().begin.line << ":" << where->source().begin.column;
  }
  s << ": key '" << key << "': " << what;
  message = s.str();
}

TableReader::TableReader(const toml::table* table, std::string path, ErrorSink& err)
    : table_(table), path_(std::move(path)), err_(err) {}
TableReader::~TableReader() = default;

std::string TableReader::full(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TableReader::fail(std::string_view key, const std::string& what) {
  err_.fail(table_ != nullptr ? table_->get(key) : nullptr, full(key), what);
}

const toml::node* TableReader::get(std::string_view key) {
  if (err_.keys_looked_up != nullptr && !err_.failed()) err_.keys_looked_up->push_back(full(key));
  if (table_ == nullptr || err_.failed()) return nullptr;
  seen_.emplace_back(key);
  return table_->get(key);
}

bool TableReader::has(std::string_view key) const {
  if (err_.keys_looked_up != nullptr && !err_.failed()) err_.keys_looked_up->push_back(full(key));
  return table_ != nullptr && table_->get(key) != nullptr;
}

TableReader TableReader::sub(std::string_view key) {
  const toml::node* n = get(key);
  if (n != nullptr && !n->is_table()) {
    fail(key, "must be a table");
    return TableReader(nullptr, full(key), err_);
  }
  return TableReader(n != nullptr ? n->as_table() : nullptr, full(key), err_);
}

void TableReader::number(std::string_view key, double& v, double lo, double hi) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  std::optional<double> d;
  if (n->is_floating_point()) d = n->as_floating_point()->get();
  else if (n->is_integer()) d = static_cast<double>(n->as_integer()->get());
  if (!d) {
    fail(key, "must be a number");
    return;
  }
  if (!std::isfinite(*d) || *d < lo || *d > hi) {
    std::ostringstream s;
    s << "value " << *d << " out of range " << range_text(lo, hi);
    fail(key, s.str());
    return;
  }
  v = *d;
}

void TableReader::positive(std::string_view key, double& v, double hi) {
  double tmp = v;
  number(key, tmp, 0.0, hi);
  if (err_.failed()) return;
  if (has(key) && !(tmp > 0.0)) {
    fail(key, "must be > 0, allowed range (0, " + std::to_string(hi) + "]");
    return;
  }
  v = tmp;
}

void TableReader::integer_signed(std::string_view key, std::int64_t& v, std::int64_t lo, std::int64_t hi) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_integer()) {
    fail(key, "must be an integer");
    return;
  }
  const std::int64_t x = n->as_integer()->get();
  if (x < lo || x > hi) {
    fail(key, "value " + std::to_string(x) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return;
  }
  v = x;
}

void TableReader::integer(std::string_view key, std::uint32_t& v, std::uint32_t lo, std::uint32_t hi) {
  std::int64_t x = v;
  integer_signed(key, x, lo, hi);
  v = static_cast<std::uint32_t>(x);
}

void TableReader::integer64(std::string_view key, std::uint64_t& v) {
  std::int64_t x = static_cast<std::int64_t>(v);
  integer_signed(key, x, 0, INT64_MAX);
  v = static_cast<std::uint64_t>(x);
}

void TableReader::boolean(std::string_view key, bool& v) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_boolean()) {
    fail(key, "must be true or false");
    return;
  }
  v = n->as_boolean()->get();
}

void TableReader::string(std::string_view key, std::string& v, std::size_t max_len) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_string()) {
    fail(key, "must be a string");
    return;
  }
  const std::string& s = n->as_string()->get();
  if (s.size() > max_len) {
    fail(key, "string longer than " + std::to_string(max_len) + " characters");
    return;
  }
  v = s;
}

void TableReader::choice(std::string_view key, int& index, std::initializer_list<std::string_view> choices) {
  choice(key, index, choices.begin(), choices.size());
}

void TableReader::choice(std::string_view key, int& index, const std::string_view* choices, std::size_t n) {
  std::string s;
  const bool present = has(key);
  string(key, s, 64);
  if (!present || err_.failed()) return;
  for (std::size_t i = 0; i < n; ++i) {
    if (choices[i] == s) {
      index = static_cast<int>(i);
      return;
    }
  }
  std::string allowed;
  for (std::size_t i = 0; i < n; ++i) allowed += (allowed.empty() ? "\"" : ", \"") + std::string(choices[i]) + "\"";
  fail(key, "value \"" + s + "\" is not one of " + allowed);
}

namespace {
bool read_numbers(const toml::array& a, double* out, std::size_t n) {
  if (a.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const toml::node* e = a.get(i);
    if (e->is_floating_point()) out[i] = e->as_floating_point()->get();
    else if (e->is_integer()) out[i] = static_cast<double>(e->as_integer()->get());
    else return false;
  }
  return true;
}
}  // namespace

void TableReader::vec3(std::string_view key, Vec3& v, double lo, double hi) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  double x[3];
  if (!n->is_array() || !read_numbers(*n->as_array(), x, 3)) {
    fail(key, "must be an array of 3 numbers");
    return;
  }
  for (double e : x) {
    if (!std::isfinite(e) || e < lo || e > hi) {
      fail(key, "element " + std::to_string(e) + " out of range " + range_text(lo, hi));
      return;
    }
  }
  v = Vec3(x[0], x[1], x[2]);
}

void TableReader::mat3(std::string_view key, Mat3& v, double lo, double hi) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  Mat3 m;
  const toml::array* rows = n->as_array();
  bool ok = rows != nullptr && rows->size() == 3;
  for (std::size_t r = 0; ok && r < 3; ++r) {
    const toml::array* row = rows->get(r)->as_array();
    double x[3];
    ok = row != nullptr && read_numbers(*row, x, 3);
    for (int c = 0; ok && c < 3; ++c) {
      if (!std::isfinite(x[c]) || x[c] < lo || x[c] > hi) {
        fail(key, "element " + std::to_string(x[c]) + " out of range " + range_text(lo, hi));
        return;
      }
      m(static_cast<int>(r), c) = x[c];
    }
  }
  if (!ok) {
    fail(key, "must be a 3x3 array of numbers ([[a,b,c],[d,e,f],[g,h,i]])");
    return;
  }
  v = m;
}

void TableReader::string_array(std::string_view key, std::vector<std::string>& out, std::size_t max_items) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  const toml::array* a = n->as_array();
  if (a == nullptr) {
    fail(key, "must be an array of strings");
    return;
  }
  if (a->size() > max_items) {
    fail(key, "more than " + std::to_string(max_items) + " entries");
    return;
  }
  std::vector<std::string> tmp;
  for (const toml::node& e : *a) {
    if (!e.is_string()) {
      fail(key, "must be an array of strings");
      return;
    }
    tmp.push_back(e.as_string()->get());
  }
  out = std::move(tmp);
}

bool TableReader::begin_array(std::string_view key, std::size_t max_items, std::size_t& n) {
  const toml::node* node = get(key);
  if (node == nullptr) return false;
  const toml::array* a = node->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    fail(key, "must be an array of tables ([[" + full(key) + "]])");
    return false;
  }
  if (a->size() > max_items) {
    fail(key, "more than " + std::to_string(max_items) + " entries");
    return false;
  }
  n = a->size();
  return true;
}

TableReader TableReader::array_item(std::string_view key, std::size_t i) {
  const toml::array* a = table_->get(key)->as_array();
  return TableReader(a->get(i)->as_table(), full(key) + "[" + std::to_string(i) + "]", err_);
}

void TableReader::finish() {
  if (table_ == nullptr || err_.failed()) return;
  for (auto&& [k, node] : *table_) {
    const std::string_view name = k.str();
    if (std::find(seen_.begin(), seen_.end(), name) == seen_.end()) {
      err_.fail(&node, full(name), "unknown key");
      return;
    }
  }
}

}  // namespace bins::config
