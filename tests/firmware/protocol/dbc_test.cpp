// Checks the codec against firmware/protocol/bins.dbc field by field, with an
// independent DBC parser, bit packer and CRC, so the DBC and the codec cannot
// drift apart unnoticed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bins/core/mode.hpp"
#include "bins/protocol/codec.hpp"

namespace {

using bins::protocol::Message;
namespace pr = bins::protocol;

struct DbcSignal {
  std::string name;
  int start = 0, length = 0;
  bool little_endian = true, is_signed = false;
  double factor = 1, offset = 0, min = 0, max = 0;
};
struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  int dlc = 0;
  std::vector<DbcSignal> signals;
  const DbcSignal* find(const std::string& n) const {
    for (const auto& s : signals)
      if (s.name == n) return &s;
    return nullptr;
  }
};

std::map<std::string, DbcMessage> parse_dbc(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  const std::regex bo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+\w+\s*$)");
  const std::regex sg(
      R"(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]\s*"[^"]*"\s+[\w,]+\s*$)");
  std::map<std::string, DbcMessage> out;
  std::string line, current;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, bo)) {
      DbcMessage msg;
      msg.id = static_cast<std::uint32_t>(std::stoul(m[1]));
      msg.name = m[2];
      msg.dlc = std::stoi(m[3]);
      current = msg.name;
      out[current] = msg;
    } else if (std::regex_match(line, m, sg)) {
      EXPECT_FALSE(current.empty()) << line;
      DbcSignal s;
      s.name = m[1];
      s.start = std::stoi(m[2]);
      s.length = std::stoi(m[3]);
      s.little_endian = m[4] == "1";
      s.is_signed = m[5] == "-";
      s.factor = std::strtod(m[6].str().c_str(), nullptr);
      s.offset = std::strtod(m[7].str().c_str(), nullptr);
      s.min = std::strtod(m[8].str().c_str(), nullptr);
      s.max = std::strtod(m[9].str().c_str(), nullptr);
      out[current].signals.push_back(s);
    } else if (line.rfind(" SG_", 0) == 0 || line.rfind("BO_ ", 0) == 0) {
      ADD_FAILURE() << "unparsed DBC line: " << line;
    }
  }
  return out;
}

// Independent Intel-order packing and CRC-8/SAE-J1850 (bitwise, from the spec).
std::uint64_t unpack(const std::vector<std::uint8_t>& b, const DbcSignal& s) {
  std::uint64_t word = 0;
  for (std::size_t i = 0; i < b.size(); ++i) word |= std::uint64_t(b[i]) << (8 * i);
  const std::uint64_t mask = s.length == 64 ? ~0ull : ((1ull << s.length) - 1);
  return (word >> s.start) & mask;
}
void pack(std::vector<std::uint8_t>& b, const DbcSignal& s, std::uint64_t raw) {
  std::uint64_t word = 0;
  for (std::size_t i = 0; i < b.size(); ++i) word |= std::uint64_t(b[i]) << (8 * i);
  const std::uint64_t mask = ((1ull << s.length) - 1) << s.start;
  word = (word & ~mask) | ((raw << s.start) & mask);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::uint8_t(word >> (8 * i));
}
double to_phys(const DbcSignal& s, std::uint64_t raw) {
  std::int64_t v = std::int64_t(raw);
  if (s.is_signed && (raw >> (s.length - 1)) & 1) v -= std::int64_t(1) << s.length;
  return double(v) * s.factor + s.offset;
}
std::uint64_t to_raw(const DbcSignal& s, double phys) {
  const std::int64_t v = std::llround((phys - s.offset) / s.factor);
  return std::uint64_t(v) & ((1ull << s.length) - 1);
}
std::uint8_t crc_sae_j1850(const std::vector<std::uint8_t>& bytes) {
  std::uint8_t crc = 0xFF;
  for (std::uint8_t b : bytes) {
    for (int i = 7; i >= 0; --i) {
      const bool top = ((crc >> 7) ^ (b >> i)) & 1;
      crc = std::uint8_t(crc << 1);
      if (top) crc ^= 0x1D;
    }
  }
  return std::uint8_t(crc ^ 0xFF);
}

// Test harness: signal name -> physical value, through the codec's typed API.
using Values = std::map<std::string, double>;

std::vector<std::uint8_t> codec_encode(Message m, const Values& v) {
  pr::Payload buf{};
  std::size_t n = 0;
  auto get = [&](const char* k) {
    auto it = v.find(k);
    return it == v.end() ? 0.0 : it->second;
  };
  switch (m) {
    case Message::kGyro: {
      pr::GyroPayload g;
      g.rate_dps = {get("GyroX_dps"), get("GyroY_dps"), get("GyroZ_dps")};
      g.seq = std::uint8_t(get("GyroSeq"));
      n = pr::encode_gyro(g, buf.data(), buf.size());
      break;
    }
    case Message::kRate:
    case Message::kSigma: {
      pr::EstimatePayload e;
      e.rate_dps = {get("RateX_dps"), get("RateY_dps"), get("RateZ_dps")};
      e.sigma_dps = {get("SigmaX_dps"), get("SigmaY_dps"), get("SigmaZ_dps")};
      e.counter = std::uint8_t(m == Message::kRate ? get("RateCounter") : get("SigmaCounter"));
      e.valid = get("EstimateValid") != 0;
      n = m == Message::kRate ? pr::encode_rate(e, buf.data(), buf.size())
                              : pr::encode_sigma(e, buf.data(), buf.size());
      break;
    }
    case Message::kStatus: {
      pr::StatusPayload s;
      s.mode = std::uint8_t(get("Mode"));
      s.counter = std::uint8_t(get("StatusCounter"));
      s.health = std::uint32_t(get("Health"));
      s.visibility = std::uint32_t(get("VisibilityFlags"));
      n = pr::encode_status(s, buf.data(), buf.size());
      break;
    }
    case Message::kCounters: {
      pr::CountersPayload c;
      c.slips = std::uint32_t(get("Slips"));
      c.overruns = std::uint32_t(get("Overruns"));
      c.rejected_samples = std::uint32_t(get("RejectedSamples"));
      c.dropped_frames = std::uint32_t(get("DroppedFrames"));
      n = pr::encode_counters(c, buf.data(), buf.size());
      break;
    }
    case Message::kCommand:
      n = pr::encode_command(bins::hal::Command(std::uint8_t(get("CmdCode"))), buf.data(), buf.size());
      break;
    case Message::kTick: {
      pr::TickPayload t;
      t.tick = std::uint32_t(get("TickCounter"));
      t.frames_read = std::uint32_t(get("TickFramesRead"));
      t.drain_frames = std::uint32_t(get("TickDrainFrames"));
      t.samples = std::uint32_t(get("TickSamples"));
      t.slips = std::uint32_t(get("TickSlips"));
      t.overruns = std::uint32_t(get("TickOverruns"));
      t.tx_failed = get("TickTxFailed") != 0;
      t.input_error = get("TickInputError") != 0;
      n = pr::encode_tick(t, buf.data(), buf.size());
      break;
    }
    case Message::kStart: {
      pr::StartPayload st;
      st.start_us = std::uint64_t(get("StartTime_us"));
      st.time_base = std::uint8_t(get("StartTimeBase"));
      st.exact = get("StartExact") != 0;
      n = pr::encode_start(st, buf.data(), buf.size());
      break;
    }
    default: break;
  }
  return std::vector<std::uint8_t>(buf.begin(), buf.begin() + std::ptrdiff_t(n));
}

bool codec_decode(Message m, const std::vector<std::uint8_t>& b, Values& v) {
  const std::uint8_t* p = b.data();
  const std::size_t n = b.size();
  switch (m) {
    case Message::kGyro: {
      pr::GyroPayload g;
      if (pr::decode_gyro(p, n, g) != pr::DecodeStatus::kOk) return false;
      v = {
          {"GyroX_dps", g.rate_dps[0]}, {"GyroY_dps", g.rate_dps[1]}, {"GyroZ_dps", g.rate_dps[2]}, {"GyroSeq", g.seq}};
      return true;
    }
    case Message::kRate: {
      pr::EstimatePayload e;
      if (pr::decode_rate(p, n, e) != pr::DecodeStatus::kOk) return false;
      v = {{"RateX_dps", e.rate_dps[0]},
           {"RateY_dps", e.rate_dps[1]},
           {"RateZ_dps", e.rate_dps[2]},
           {"RateCounter", e.counter}};
      return true;
    }
    case Message::kSigma: {
      pr::EstimatePayload e;
      if (pr::decode_sigma(p, n, e) != pr::DecodeStatus::kOk) return false;
      v = {{"SigmaX_dps", e.sigma_dps[0]},
           {"SigmaY_dps", e.sigma_dps[1]},
           {"SigmaZ_dps", e.sigma_dps[2]},
           {"SigmaCounter", e.counter},
           {"EstimateValid", e.valid ? 1 : 0}};
      return true;
    }
    case Message::kStatus: {
      pr::StatusPayload s;
      if (pr::decode_status(p, n, s) != pr::DecodeStatus::kOk) return false;
      v = {{"Mode", s.mode}, {"StatusCounter", s.counter}, {"Health", s.health}, {"VisibilityFlags", s.visibility}};
      return true;
    }
    case Message::kCounters: {
      pr::CountersPayload c;
      if (pr::decode_counters(p, n, c) != pr::DecodeStatus::kOk) return false;
      v = {{"Slips", c.slips},
           {"Overruns", c.overruns},
           {"RejectedSamples", c.rejected_samples},
           {"DroppedFrames", c.dropped_frames}};
      return true;
    }
    case Message::kCommand: {
      bins::hal::Command c{};
      if (pr::decode_command(p, n, c) != pr::DecodeStatus::kOk) return false;
      v = {{"CmdCode", double(c)}, {"CmdKey", 177}};
      return true;
    }
    case Message::kTick: {
      pr::TickPayload t;
      if (pr::decode_tick(p, n, t) != pr::DecodeStatus::kOk) return false;
      v = {{"TickCounter", t.tick},
           {"TickFramesRead", t.frames_read},
           {"TickDrainFrames", t.drain_frames},
           {"TickSamples", t.samples},
           {"TickSlips", t.slips},
           {"TickOverruns", t.overruns},
           {"TickTxFailed", t.tx_failed ? 1 : 0},
           {"TickInputError", t.input_error ? 1 : 0}};
      return true;
    }
    case Message::kStart: {
      pr::StartPayload st;
      if (pr::decode_start(p, n, st) != pr::DecodeStatus::kOk) return false;
      v = {{"StartTime_us", double(st.start_us)}, {"StartTimeBase", st.time_base}, {"StartExact", st.exact ? 1 : 0}};
      return true;
    }
    default: return false;
  }
}

bool is_crc(const std::string& n) { return n.size() > 3 && n.compare(n.size() - 3, 3, "Crc") == 0; }
bool is_derived(const std::string& n) { return is_crc(n) || n == "CmdKey" || n == "CmdCodeInv"; }

class DbcTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dbc_ = new std::map<std::string, DbcMessage>(parse_dbc(BINS_DBC_PATH)); }
  static void TearDownTestSuite() { delete dbc_; }
  static const DbcMessage& msg(Message m) {
    static const DbcMessage empty;
    auto it = dbc_->find(pr::message_def(m).name);
    return it == dbc_->end() ? empty : it->second;
  }
  static std::map<std::string, DbcMessage>* dbc_;
};
std::map<std::string, DbcMessage>* DbcTest::dbc_ = nullptr;

TEST_F(DbcTest, EveryCodecMessageIsInTheDbcAndViceVersa) {
  ASSERT_EQ(dbc_->size(), pr::kNumMessages);
  for (std::size_t i = 0; i < pr::kNumMessages; ++i) {
    const auto& def = pr::message_def(Message(i));
    ASSERT_TRUE(dbc_->count(def.name)) << def.name;
    const DbcMessage& d = dbc_->at(def.name);
    EXPECT_EQ(d.id, def.default_id) << def.name;
    EXPECT_EQ(d.dlc, def.dlc) << def.name;
    EXPECT_EQ(d.signals.size(), def.num_signals) << def.name;
  }
}

TEST_F(DbcTest, SignalTablesMatchFieldByField) {
  for (std::size_t i = 0; i < pr::kNumMessages; ++i) {
    const auto& def = pr::message_def(Message(i));
    const DbcMessage& d = msg(Message(i));
    for (std::size_t k = 0; k < def.num_signals; ++k) {
      const pr::SignalDef& c = def.signals[k];
      const DbcSignal* s = d.find(c.name);
      ASSERT_NE(s, nullptr) << def.name << "." << c.name;
      SCOPED_TRACE(std::string(def.name) + "." + c.name);
      EXPECT_EQ(s->start, c.start_bit);
      EXPECT_EQ(s->length, c.length);
      EXPECT_EQ(s->little_endian, c.little_endian);
      EXPECT_EQ(s->is_signed, c.is_signed);
      EXPECT_EQ(s->factor, c.factor);
      EXPECT_EQ(s->offset, c.offset);
      EXPECT_EQ(s->min, c.min);
      EXPECT_EQ(s->max, c.max);
      EXPECT_LE(s->start + s->length, d.dlc * 8);
    }
  }
}

TEST_F(DbcTest, SignalsDoNotOverlap) {
  for (const auto& [name, d] : *dbc_) {
    std::uint64_t used = 0;
    for (const auto& s : d.signals) {
      const std::uint64_t m = ((s.length == 64 ? ~0ull : (1ull << s.length) - 1)) << s.start;
      EXPECT_EQ(used & m, 0u) << name << "." << s.name;
      used |= m;
    }
  }
}

TEST_F(DbcTest, FixedNamesResolutionAndRangeRequirements) {
  for (const char* n : {"GyroX_dps", "GyroY_dps", "GyroZ_dps"}) {
    const DbcSignal* s = msg(Message::kGyro).find(n);
    ASSERT_NE(s, nullptr) << n;
    EXPECT_LE(s->factor, 0.01);
    EXPECT_LE(s->min, -300.0);
    EXPECT_GE(s->max, 300.0);
  }
  for (const char* n : {"RateX_dps", "RateY_dps", "RateZ_dps"}) {
    const DbcSignal* s = msg(Message::kRate).find(n);
    ASSERT_NE(s, nullptr) << n;
    EXPECT_LE(s->factor, 0.001);
    EXPECT_LE(s->min, -300.0);
    EXPECT_GE(s->max, 300.0);
  }
  for (const char* n : {"SigmaX_dps", "SigmaY_dps", "SigmaZ_dps"})
    EXPECT_NE(msg(Message::kSigma).find(n), nullptr) << n;
  EXPECT_NE(msg(Message::kStatus).find("Mode"), nullptr);
  const DbcSignal* vis = msg(Message::kStatus).find("VisibilityFlags");
  ASSERT_NE(vis, nullptr);
  EXPECT_EQ(vis->length, 32);
  EXPECT_NE(msg(Message::kGyro).find("GyroSeq"), nullptr);
  EXPECT_NE(msg(Message::kGyro).find("GyroCrc"), nullptr);
  // Every health bit fits the signal (18 bits: room beyond the assigned ones) and the four modes.
  const DbcSignal* health = msg(Message::kStatus).find("Health");
  ASSERT_NE(health, nullptr);
  EXPECT_EQ(health->length, int(bins::kHealthWireBits));
  EXPECT_GE(health->length, int(bins::kNumHealthBits));
  const DbcSignal* mode = msg(Message::kStatus).find("Mode");
  ASSERT_NE(mode, nullptr);
  EXPECT_EQ(mode->max, 3.0);
  EXPECT_GE(1 << mode->length, int(bins::Mode::kDegraded) + 1);
  // The replay records follow BinsCounters and carry a CRC like the others.
  EXPECT_EQ(msg(Message::kTick).id, msg(Message::kCounters).id + 1);
  EXPECT_EQ(msg(Message::kStart).id, msg(Message::kCounters).id + 2);
  EXPECT_NE(msg(Message::kTick).find("TickCrc"), nullptr);
  EXPECT_NE(msg(Message::kStart).find("StartCrc"), nullptr);
  const DbcSignal* t0 = msg(Message::kStart).find("StartTime_us");
  ASSERT_NE(t0, nullptr);
  EXPECT_GE(t0->max, 4.1e15);  // microseconds up to the year 2100
}

// Values at min, max, zero and random points of every signal survive
// codec-encode -> DBC-decode within half a resolution step, and values beyond
// the range are clamped to the DBC's limits.
TEST_F(DbcTest, CodecEncodeAgreesWithDbcDecode) {
  std::mt19937_64 rng(7);
  for (std::size_t i = 0; i < pr::kNumMessages; ++i) {
    const Message m = Message(i);
    const DbcMessage& d = msg(m);
    for (int trial = 0; trial < 200; ++trial) {
      Values in;
      for (const auto& s : d.signals) {
        if (is_derived(s.name)) continue;
        std::uniform_real_distribution<double> u(s.min, s.max);
        double v = trial == 0 ? s.min : trial == 1 ? s.max : trial == 2 ? std::clamp(0.0, s.min, s.max) : u(rng);
        if (s.factor == 1.0) v = std::round(v);
        in[s.name] = v;
      }
      if (m == Message::kCommand) in["CmdCode"] = 1 + trial % 2;
      const auto bytes = codec_encode(m, in);
      ASSERT_EQ(int(bytes.size()), d.dlc) << d.name;
      for (const auto& s : d.signals) {
        SCOPED_TRACE(d.name + "." + s.name);
        const double phys = to_phys(s, unpack(bytes, s));
        if (in.count(s.name)) { EXPECT_NEAR(phys, in[s.name], s.factor / 2 + 1e-9); }
        EXPECT_GE(phys, s.min - 1e-9);
        EXPECT_LE(phys, s.max + 1e-9);
      }
      if (const DbcSignal* crc =
              d.signals.back().name.size() > 3 && is_crc(d.signals.back().name) ? &d.signals.back() : nullptr) {
        std::vector<std::uint8_t> covered{pr::message_def(m).data_id};
        covered.insert(covered.end(), bytes.begin(), bytes.end() - 1);
        EXPECT_EQ(unpack(bytes, *crc), crc_sae_j1850(covered)) << d.name;
      }
    }
  }
}

TEST_F(DbcTest, CodecClampsBeyondRangeToDbcLimits) {
  for (Message m : {Message::kGyro, Message::kRate, Message::kSigma}) {
    const DbcMessage& d = msg(m);
    for (double sign : {-1.0, 1.0}) {
      Values in;
      for (const auto& s : d.signals) {
        if (s.factor != 1.0) in[s.name] = sign > 0 ? s.max + 1000 * s.factor : s.min - 1000 * s.factor;
      }
      const auto bytes = codec_encode(m, in);
      for (const auto& s : d.signals) {
        if (s.factor == 1.0) continue;
        EXPECT_DOUBLE_EQ(to_phys(s, unpack(bytes, s)), sign > 0 ? s.max : s.min) << s.name;
      }
    }
  }
}

// Frames packed independently from the DBC decode through the codec to the
// same physical values.
TEST_F(DbcTest, DbcEncodeAgreesWithCodecDecode) {
  std::mt19937_64 rng(11);
  for (std::size_t i = 0; i < pr::kNumMessages; ++i) {
    const Message m = Message(i);
    const DbcMessage& d = msg(m);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<std::uint8_t> bytes(std::size_t(d.dlc), 0);
      Values in;
      for (const auto& s : d.signals) {
        if (is_crc(s.name)) continue;
        std::uniform_real_distribution<double> u(s.min, s.max);
        double v = std::round((u(rng) - s.offset) / s.factor) * s.factor + s.offset;
        v = std::clamp(v, s.min, s.max);
        if (s.name == "CmdCode") v = 1 + trial % 2;
        if (s.name == "CmdKey") v = 177;
        if (s.name == "CmdCodeInv") v = double(std::uint8_t(~std::uint8_t(in["CmdCode"])));
        in[s.name] = v;
        pack(bytes, s, to_raw(s, v));
      }
      const auto& def = pr::message_def(m);
      if (def.data_id != 0) {
        std::vector<std::uint8_t> covered{def.data_id};
        covered.insert(covered.end(), bytes.begin(), bytes.end() - 1);
        pack(bytes, d.signals.back(), crc_sae_j1850(covered));
      }
      Values out;
      ASSERT_TRUE(codec_decode(m, bytes, out)) << d.name << " trial " << trial;
      for (const auto& [k, v] : out) {
        const DbcSignal* s = d.find(k);
        ASSERT_NE(s, nullptr) << k;
        EXPECT_NEAR(v, in[k], s->factor * 1e-6) << d.name << "." << k;
      }
    }
  }
}

}  // namespace
