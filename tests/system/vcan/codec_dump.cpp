// bins-codec-dump LOG: every frame of a candump -l log decoded by the
// project's codec (the typed decoders the firmware and bins-replay use), one
// line per frame, for dbc_codec_check.py to compare with an independent
// decoder (python-can + canmatrix, through bins.dbc):
//   <index> <id hex> <status> [Signal=value ...]
// status: ok, bad_length, bad_crc, bad_key, bad_code (the codec's verdict), or
// unknown (no message with that default id). Signal names are the DBC's;
// values are physical (%.17g, "nan" for the not-available raw value). A
// message without a typed decoder here is decoded through the codec's signal
// tables (get_raw / raw_to_phys) and marked "table".
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bins/protocol/candump_log.hpp"
#include "bins/protocol/codec.hpp"

using namespace bins;
using namespace bins::protocol;

namespace {

const char* status_name(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kBadLength: return "bad_length";
    case DecodeStatus::kBadCrc: return "bad_crc";
    case DecodeStatus::kBadKey: return "bad_key";
    case DecodeStatus::kBadCode: return "bad_code";
  }
  return "?";
}

struct Line {
  std::string text;
  void num(const char* name, double v) {
    char b[64];
    if (std::isnan(v)) std::snprintf(b, sizeof b, " %s=nan", name);
    else std::snprintf(b, sizeof b, " %s=%.17g", name, v);
    text += b;
  }
  void uint(const char* name, unsigned long long v) {
    char b[64];
    std::snprintf(b, sizeof b, " %s=%llu", name, v);
    text += b;
  }
};

void xyz(Line& l, const char* const names[3], const std::array<double, 3>& v) {
  for (int i = 0; i < 3; ++i) l.num(names[i], v[static_cast<std::size_t>(i)]);
}

// The typed decoders; false when this program has none for `m`.
bool typed(Message m, const std::uint8_t* d, std::size_t n, DecodeStatus& st, Line& l) {
  static const char* const kGyro[3] = {"GyroX_dps", "GyroY_dps", "GyroZ_dps"};
  static const char* const kRate[3] = {"RateX_dps", "RateY_dps", "RateZ_dps"};
  static const char* const kSigma[3] = {"SigmaX_dps", "SigmaY_dps", "SigmaZ_dps"};
  switch (m) {
    case Message::kGyro: {
      GyroPayload p;
      if ((st = decode_gyro(d, n, p)) == DecodeStatus::kOk) {
        xyz(l, kGyro, p.rate_dps);
        l.uint("GyroSeq", p.seq);
      }
      return true;
    }
    case Message::kRate: {
      EstimatePayload p;
      if ((st = decode_rate(d, n, p)) == DecodeStatus::kOk) {
        xyz(l, kRate, p.rate_dps);
        l.uint("RateCounter", p.counter);
      }
      return true;
    }
    case Message::kSigma: {
      EstimatePayload p;
      if ((st = decode_sigma(d, n, p)) == DecodeStatus::kOk) {
        xyz(l, kSigma, p.sigma_dps);
        l.uint("SigmaCounter", p.counter);
        l.uint("EstimateValid", p.valid ? 1 : 0);
      }
      return true;
    }
    case Message::kStatus: {
      StatusPayload p;
      if ((st = decode_status(d, n, p)) == DecodeStatus::kOk) {
        l.uint("Mode", p.mode);
        l.uint("StatusCounter", p.counter);
        l.uint("Health", static_cast<unsigned long long>(p.health));
        l.uint("VisibilityFlags", p.visibility);
      }
      return true;
    }
    case Message::kCounters: {
      CountersPayload p;
      if ((st = decode_counters(d, n, p)) == DecodeStatus::kOk) {
        l.uint("Slips", p.slips);
        l.uint("Overruns", p.overruns);
        l.uint("RejectedSamples", p.rejected_samples);
        l.uint("DroppedFrames", p.dropped_frames);
      }
      return true;
    }
    case Message::kCommand: {
      hal::Command c{};
      if ((st = decode_command(d, n, c)) == DecodeStatus::kOk) l.uint("CmdCode", static_cast<unsigned>(c));
      return true;
    }
    default: return false;
  }
}

// Through the signal tables: length and CRC checked as the codec does.
void table(const MessageDef& def, const std::uint8_t* d, std::size_t n, DecodeStatus& st, Line& l) {
  st = DecodeStatus::kOk;
  if (n != def.dlc) {
    st = DecodeStatus::kBadLength;
    return;
  }
  if (def.data_id != 0 && crc8(def.data_id, d, n - 1) != d[n - 1]) {
    st = DecodeStatus::kBadCrc;
    return;
  }
  // The CRC (the last byte, as the codec places it) is the verdict checked
  // above, not a value: as the typed path.
  const std::size_t crc_bit = 8 * (n - 1);
  for (std::size_t i = 0; i < def.num_signals; ++i) {
    if (def.data_id != 0 && def.signals[i].start_bit == crc_bit) continue;
    l.num(def.signals[i].name, raw_to_phys(def.signals[i], get_raw(d, def.signals[i])));
  }
  l.text += " table";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bins-codec-dump CANDUMP_LOG\n");
    return 2;
  }
  std::vector<CandumpRecord> recs;
  const CandumpLoad ld = load_candump_file(argv[1], recs);
  if (!ld.ok) {
    std::fprintf(stderr, "bins-codec-dump: %s\n", ld.error.c_str());
    return 1;
  }
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const hal::CanFrame& f = recs[i].frame;
    Line l;
    const char* st_name = "unknown";
    for (std::size_t k = 0; k < kNumMessages; ++k) {
      const auto m = static_cast<Message>(k);
      const MessageDef& def = message_def(m);
      if (def.default_id != f.id || f.extended || f.error) continue;
      DecodeStatus st{};
      if (!typed(m, f.data.data(), f.dlc, st, l)) table(def, f.data.data(), f.dlc, st, l);
      st_name = status_name(st);
      break;
    }
    std::printf("%zu %X %s%s\n", i, static_cast<unsigned>(f.id), st_name, l.text.c_str());
  }
  return 0;
}
