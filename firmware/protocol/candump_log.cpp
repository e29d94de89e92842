#include "bins/protocol/candump_log.hpp"

#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "bins/protocol/can_gyro_input.hpp"

namespace bins::protocol {

namespace {

int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

constexpr std::uint32_t kErrFlag = 0x20000000u;
constexpr std::uint32_t kEffMask = 0x1FFFFFFFu;

}  // namespace

CandumpLine parse_candump_line(std::string_view line, CandumpRecord& out) {
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n && is_space(line[i])) ++i;
  if (i == n) return CandumpLine::kBlank;
  if (line[i] != '(') return CandumpLine::kBad;
  ++i;
  std::int64_t sec = 0;
  std::size_t digits = 0;
  for (; i < n && line[i] >= '0' && line[i] <= '9'; ++i, ++digits) {
    if (digits >= 12) return CandumpLine::kBad;
    sec = sec * 10 + (line[i] - '0');
  }
  // t_ns must fit int64 (found by tests/fuzz/fuzz_candump: 12 digits overflowed).
  if (sec > 9'000'000'000) return CandumpLine::kBad;
  if (digits == 0 || i >= n || line[i] != '.') return CandumpLine::kBad;
  ++i;
  std::int64_t frac_ns = 0, scale = 100000000;
  digits = 0;
  for (; i < n && line[i] >= '0' && line[i] <= '9'; ++i, ++digits) {
    if (digits >= 9) return CandumpLine::kBad;
    frac_ns += (line[i] - '0') * scale;
    scale /= 10;
  }
  if (digits == 0 || i >= n || line[i] != ')') return CandumpLine::kBad;
  ++i;
  if (i >= n || !is_space(line[i])) return CandumpLine::kBad;
  while (i < n && is_space(line[i])) ++i;
  CandumpRecord r;
  r.t_ns = sec * 1'000'000'000 + frac_ns;
  std::size_t k = 0;
  for (; i < n && !is_space(line[i]); ++i) {
    if (k + 1 >= r.iface.size()) return CandumpLine::kBad;
    r.iface[k++] = line[i];
  }
  if (k == 0) return CandumpLine::kBad;
  while (i < n && is_space(line[i])) ++i;
  const std::size_t id_start = i;
  std::uint32_t id = 0;
  for (; i < n && hex(line[i]) >= 0; ++i) {
    if (i - id_start >= 8) return CandumpLine::kBad;
    id = (id << 4) | static_cast<std::uint32_t>(hex(line[i]));
  }
  const std::size_t id_len = i - id_start;
  if ((id_len != 3 && id_len != 8) || i >= n || line[i] != '#') return CandumpLine::kBad;
  ++i;
  if (i < n && (line[i] == '#' || line[i] == 'R' || line[i] == 'r')) return CandumpLine::kUnsupported;
  hal::CanFrame& f = r.frame;
  if (id_len == 3) {
    if (id > 0x7FFu) return CandumpLine::kBad;
    f.id = id;
  } else {
    f.error = (id & kErrFlag) != 0;
    f.extended = !f.error;
    f.id = id & kEffMask;
  }
  std::uint8_t dlc = 0;
  while (i + 1 < n && hex(line[i]) >= 0 && hex(line[i + 1]) >= 0) {
    if (dlc >= 8) return CandumpLine::kBad;
    f.data[dlc++] = static_cast<std::uint8_t>(hex(line[i]) * 16 + hex(line[i + 1]));
    i += 2;
  }
  // candump -l may append " T"/" R" direction flags (-x); anything else is malformed.
  if (i < n && !is_space(line[i])) return CandumpLine::kBad;
  f.dlc = dlc;
  f.t_ns = r.t_ns;
  out = r;
  return CandumpLine::kFrame;
}

CandumpLoad parse_candump_text(const char* data, std::size_t size, const std::string& source,
                               std::vector<CandumpRecord>& out) {
  CandumpLoad res;
  std::vector<CandumpRecord> recs;
  std::size_t lineno = 0, pos = 0;
  while (pos < size) {
    std::size_t end = pos;
    while (end < size && data[end] != '\n') ++end;
    const std::string_view line(data + pos, end - pos);
    pos = end + 1;
    ++lineno;
    CandumpRecord r;
    switch (parse_candump_line(line, r)) {
      case CandumpLine::kFrame:
        if (!recs.empty() && r.t_ns < recs.back().t_ns) {
          res.error = source + ":" + std::to_string(lineno) + ": timestamp goes backwards";
          return res;
        }
        recs.push_back(r);
        break;
      case CandumpLine::kBlank: break;
      case CandumpLine::kUnsupported: ++res.unsupported; break;
      case CandumpLine::kBad:
        res.error = source + ":" + std::to_string(lineno) + ": not a candump -l line: '" +
                    std::string(line.substr(0, 80)) + "'";
        return res;
    }
  }
  out = std::move(recs);
  res.ok = true;
  return res;
}

CandumpLoad load_candump_file(const std::string& path, std::vector<CandumpRecord>& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    CandumpLoad res;
    res.error = path + ": cannot open candump log";
    return res;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  return parse_candump_text(text.data(), text.size(), path, out);
}

namespace {
// Every logged frame is due at once: the whole log is decoded in one pass.
class EndOfTimeClock final : public hal::Clock {
 public:
  hal::MonoNs now() override { return std::numeric_limits<hal::MonoNs>::max(); }
  hal::UtcNs utc_now() override { return std::numeric_limits<hal::UtcNs>::max(); }
  hal::Status sleep_until(hal::MonoNs) override { return hal::Status::kOk; }
  const hal::ClockCounters& counters() const override { return c_; }

 private:
  hal::ClockCounters c_{};
};
}  // namespace

CandumpGyro gyro_from_candump(const char* data, std::size_t size, const std::string& source, const CanParams& params) {
  CandumpGyro res;
  std::vector<CandumpRecord> recs;
  const CandumpLoad ld = parse_candump_text(data, size, source, recs);
  if (!ld.ok) {
    res.error = ld.error;
    return res;
  }
  EndOfTimeClock clock;
  CandumpCanIface bus(clock, recs.data(), recs.size());
  CanGyroInput in(bus, params);
  hal::GyroSample s;
  hal::CommandEvent c;
  while (!bus.done() || in.sample_waiting(std::numeric_limits<hal::MonoNs>::min())) {
    while (in.poll(s) == hal::Status::kOk) res.samples.push_back(s);
    while (in.commands().poll(c) == hal::Status::kOk) {
      if (c.command == hal::Command::kLiftoff && res.liftoff_ns < 0) res.liftoff_ns = c.t_ns;
    }
  }
  res.counters = in.counters();
  if (res.samples.empty()) {
    res.error = source + ": no valid gyro frames (id 0x" + [&] {
      char b[16];
      std::snprintf(b, sizeof b, "%X", params.gyro_id);
      return std::string(b);
    }() + ") in the log";
    return res;
  }
  res.ok = true;
  return res;
}

hal::Status CandumpCanIface::receive(hal::CanFrame& out) {
  if (i_ >= n_ || r_[i_].t_ns + offset_ns_ > clock_.now()) return hal::Status::kEmpty;
  out = r_[i_++].frame;
  out.t_ns += offset_ns_;
  ++c_.rx_frames;
  if (out.error) ++c_.error_frames;
  return hal::Status::kOk;
}

hal::Status CandumpCanIface::wait_readable(hal::MonoNs until_ns) {
  if (i_ < n_ && r_[i_].t_ns + offset_ns_ <= clock_.now()) return hal::Status::kOk;
  const bool more = i_ < n_ && r_[i_].t_ns + offset_ns_ < until_ns;
  (void)clock_.sleep_until(more ? r_[i_].t_ns + offset_ns_ : until_ns);
  return more ? hal::Status::kOk : hal::Status::kEmpty;
}

hal::Status CandumpCanIface::send(const hal::CanFrame&) {
  ++c_.tx_frames;
  return hal::Status::kOk;
}

}  // namespace bins::protocol
