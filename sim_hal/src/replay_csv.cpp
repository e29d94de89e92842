#include "bins/sim/replay_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <string_view>

namespace bins::sim {

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
}  // namespace

CsvReadResult read_gyro_csv(const char* data, std::size_t size) {
  CsvReadResult res;
  const std::string_view all(data, size);
  constexpr std::array<std::string_view, 4> kCols{"t_s", "gx_dps", "gy_dps", "gz_dps"};
  std::array<int, 4> col{-1, -1, -1, -1};
  int ncols = 0;
  std::size_t pos = 0, line_no = 0;
  bool header = true;
  double last_t = -INFINITY;
  auto fail = [&](const std::string& msg) {
    res.ok = false;
    res.samples.clear();
    res.error = "line " + std::to_string(line_no) + ": " + msg;
    return res;
  };
  while (pos < all.size()) {
    std::size_t eol = all.find('\n', pos);
    if (eol == std::string_view::npos) eol = all.size();
    std::string_view line = trim(all.substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (line.empty()) continue;
    if (line.find('\0') != std::string_view::npos) return fail("NUL byte in input");
    std::array<std::string_view, 64> f{};
    int n = 0;
    std::size_t a = 0;
    for (;;) {
      const std::size_t c = line.find(',', a);
      if (n >= 64) return fail("more than 64 columns");
      f[static_cast<std::size_t>(n++)] = trim(line.substr(a, c == std::string_view::npos ? line.npos : c - a));
      if (c == std::string_view::npos) break;
      a = c + 1;
    }
    if (header) {
      header = false;
      ncols = n;
      for (int i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < kCols.size(); ++k) {
          if (f[static_cast<std::size_t>(i)] == kCols[k]) {
            if (col[k] >= 0) return fail("duplicate column '" + std::string(kCols[k]) + "'");
            col[k] = i;
          }
        }
      }
      for (std::size_t k = 0; k < kCols.size(); ++k) {
        if (col[k] < 0) {
          return fail("missing column '" + std::string(kCols[k]) + "' (header must contain t_s,gx_dps,gy_dps,gz_dps)");
        }
      }
      continue;
    }
    if (n != ncols) { return fail("expected " + std::to_string(ncols) + " fields, found " + std::to_string(n)); }
    std::array<double, 4> v{};
    for (std::size_t k = 0; k < kCols.size(); ++k) {
      const std::string_view s = f[static_cast<std::size_t>(col[k])];
      double x = 0;
      const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
      if (ec != std::errc() || p != s.data() + s.size() || s.empty()) {
        return fail("column '" + std::string(kCols[k]) + "': '" + std::string(s.substr(0, 40)) + "' is not a number");
      }
      if (!std::isfinite(x)) return fail("column '" + std::string(kCols[k]) + "': non-finite value");
      v[k] = x;
    }
    if (!(v[0] > last_t)) return fail("t_s " + std::to_string(v[0]) + " is not after the previous row's");
    if (std::abs(v[0]) > 1e9) return fail("t_s out of range (|t| > 1e9 s)");
    last_t = v[0];
    hal::GyroSample s;
    s.t_ns = std::llround(v[0] * 1e9);
    s.seq = static_cast<std::uint32_t>(res.samples.size());
    s.rate_dps = {v[1], v[2], v[3]};
    if (!res.samples.empty() && s.t_ns <= res.samples.back().t_ns) {
      return fail("t_s closer than 1 ns to the previous row's");
    }
    res.samples.push_back(s);
  }
  if (header) return fail("empty input (no header)");
  if (res.samples.empty()) return fail("no data rows");
  res.ok = true;
  return res;
}

}  // namespace bins::sim
