#pragma once
// Typed, range-checked access to one TOML table that remembers which keys were
// read, so finish() can reject unknown keys. Module loaders (load_*.cpp) use
// it; the first error wins and later calls are no-ops.
#include <array>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bins/core/types.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace bins::config {

struct ErrorSink {
  std::string source;
  std::string message;
  // When set, every key looked up (read or tested with has(), present or not)
  // is appended as its dotted path, array items as "a.b[i].c": the loader's
  // vocabulary, for tools and tests. Null in normal loads.
  std::vector<std::string>* keys_looked_up = nullptr;
  bool failed() const { return !message.empty(); }
  void fail(const toml::node* where, const std::string& key, const std::string& what);
};

class TableReader {
 public:
  // `table` may be null (section absent): every optional read keeps its default.
  TableReader(const toml::table* table, std::string path, ErrorSink& err);
  ~TableReader();
  // A view of one table: sub() returns a new one (elided), never a copy.
  TableReader(const TableReader&) = delete;
  TableReader& operator=(const TableReader&) = delete;

  TableReader sub(std::string_view key);
  bool has(std::string_view key) const;

  void number(std::string_view key, double& v, double lo, double hi);
  void positive(std::string_view key, double& v, double hi);  // (0, hi]
  void integer(std::string_view key, std::uint32_t& v, std::uint32_t lo, std::uint32_t hi);
  void integer64(std::string_view key, std::uint64_t& v);
  void integer_signed(std::string_view key, std::int64_t& v, std::int64_t lo, std::int64_t hi);
  void boolean(std::string_view key, bool& v);
  void string(std::string_view key, std::string& v, std::size_t max_len);
  void vec3(std::string_view key, Vec3& v, double lo, double hi);
  void mat3(std::string_view key, Mat3& v, double lo, double hi);
  // String that must be one of `choices`; writes the index.
  void choice(std::string_view key, int& index, std::initializer_list<std::string_view> choices);
  void choice(std::string_view key, int& index, const std::string_view* choices, std::size_t n);
  template <typename E>
  void enumeration(std::string_view key, E& v, std::initializer_list<std::string_view> choices) {
    int i = static_cast<int>(v);
    choice(key, i, choices);
    v = static_cast<E>(i);
  }
  template <typename E, std::size_t N>
  void enumeration(std::string_view key, E& v, const std::array<std::string_view, N>& choices) {
    int i = static_cast<int>(v);
    choice(key, i, choices.data(), N);
    v = static_cast<E>(i);
  }
  // Array of tables (e.g. [[program.stage]]); calls f(TableReader&, index).
  template <typename F>
  void table_array(std::string_view key, std::size_t max_items, F&& f) {
    std::size_t n = 0;
    if (!begin_array(key, max_items, n)) return;
    for (std::size_t i = 0; i < n && !err_.failed(); ++i) {
      TableReader r = array_item(key, i);
      f(r, i);
      r.finish();
    }
  }
  // Array of strings.
  void string_array(std::string_view key, std::vector<std::string>& out, std::size_t max_items);

  // Fails on any key of this table that was never read.
  void finish();
  const std::string& path() const { return path_; }
  const std::string& source() const { return err_.source; }  // file name errors are reported with
  void fail(std::string_view key, const std::string& what);
  bool failed() const { return err_.failed(); }
  const toml::table* raw() const { return table_; }

 private:
  bool begin_array(std::string_view key, std::size_t max_items, std::size_t& n);
  TableReader array_item(std::string_view key, std::size_t i);
  const toml::node* get(std::string_view key);
  std::string full(std::string_view key) const;

  const toml::table* table_;
  std::string path_;
  ErrorSink& err_;
  std::vector<std::string> seen_;
};

}  // namespace bins::config
