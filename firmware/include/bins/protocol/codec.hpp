#pragma once
// Encoder/decoder of every BINS CAN frame. firmware/protocol/bins.dbc is the
// single source of truth; the signal tables (codec_fixed.hpp) mirror it and
// tests/firmware/protocol checks them (and the behaviour of every encode/decode) against
// the DBC file field by field.
//
// Contract: pure functions over caller-owned byte buffers. No heap, no
// exceptions, no global state; every decode takes (buffer, length) and checks
// the length first, so any byte string is safe input (fuzzable).
// Byte order: every signal is little-endian (DBC "@1"); bit n of the frame is
// bit (n % 8) of data byte n / 8.
// Encoding: raw = round((phys - offset) / factor), clamped to the DBC's
// [min, max]; NaN encodes as the message's "not available" raw value (see the
// DBC comments) and decodes back to NaN.
#include <array>
#include <cstddef>
#include <cstdint>

#include "bins/hal/command_input.hpp"

namespace bins::protocol {

struct SignalDef {
  const char* name;
  std::uint8_t start_bit;  // LSB position (Intel)
  std::uint8_t length;     // bits
  bool is_signed;
  bool little_endian;  // always true in this protocol
  double factor;
  double offset;
  double min;  // physical range, DBC [min|max]
  double max;
};

// Appended, never renumbered (the order indexes the tables; ids are the DBC's).
enum class Message : std::uint8_t { kGyro = 0, kRate, kSigma, kStatus, kCounters, kCommand, kTick, kStart, kCount };

struct MessageDef {
  const char* name;
  std::uint32_t default_id;  // 11-bit; configurable (CanParams)
  std::uint8_t dlc;
  std::uint8_t data_id;  // first byte fed to the CRC; 0: message has no CRC
  const SignalDef* signals;
  std::size_t num_signals;
};

inline constexpr std::size_t kNumMessages = static_cast<std::size_t>(Message::kCount);
const MessageDef& message_def(Message m);

// CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF) over data_id then bytes.
std::uint8_t crc8(std::uint8_t data_id, const std::uint8_t* bytes, std::size_t n);

// Bit-field access shared by the codec (exposed for tests and tools).
std::uint64_t get_raw(const std::uint8_t* buf, const SignalDef& s);
void put_raw(std::uint8_t* buf, const SignalDef& s, std::uint64_t raw);
// Physical <-> raw with the signal's factor/offset/range (see the header comment).
std::uint64_t phys_to_raw(const SignalDef& s, double phys);
double raw_to_phys(const SignalDef& s, std::uint64_t raw);

enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kBadLength = 1,  // DLC differs from the DBC's
  kBadCrc = 2,
  kBadKey = 3,   // command key byte or inverted code wrong
  kBadCode = 4,  // command code unknown
};

inline constexpr std::size_t kMaxDlc = 8;
using Payload = std::array<std::uint8_t, kMaxDlc>;

// --- Gyro sample (sensor -> firmware) -------------------------------------------------
struct GyroPayload {
  std::array<double, 3> rate_dps{};  // NaN: axis invalid
  std::uint8_t seq = 0;
};
// Returns the DLC written (8), 0 if cap is too small.
inline std::size_t encode_gyro(const GyroPayload& in, std::uint8_t* buf, std::size_t cap);
inline DecodeStatus decode_gyro(const std::uint8_t* buf, std::size_t len, GyroPayload& out);

// --- Rate estimate (two frames per tick: BinsRate then BinsSigma) ------------------------
struct EstimatePayload {
  std::array<double, 3> rate_dps{};   // NaN: not available
  std::array<double, 3> sigma_dps{};  // NaN: not available; saturates at 6.5534
  std::uint8_t counter = 0;           // tick mod 16
  bool valid = false;                 // a sample was folded in this tick
};
inline std::size_t encode_rate(const EstimatePayload& in, std::uint8_t* buf, std::size_t cap);
inline std::size_t encode_sigma(const EstimatePayload& in, std::uint8_t* buf, std::size_t cap);
// decode_rate fills rate_dps and counter; decode_sigma fills sigma_dps, counter, valid.
inline DecodeStatus decode_rate(const std::uint8_t* buf, std::size_t len, EstimatePayload& out);
inline DecodeStatus decode_sigma(const std::uint8_t* buf, std::size_t len, EstimatePayload& out);

// --- Status and counters (once per tick) -----------------------------------------------
struct StatusPayload {
  std::uint8_t mode = 0;         // bins::Mode (2 bits; higher bits dropped)
  std::uint8_t counter = 0;      // tick mod 16
  std::uint32_t health = 0;      // bins::HealthBit bits 0..17 (higher bits dropped)
  std::uint32_t visibility = 0;  // 32 visibility flags
};
inline std::size_t encode_status(const StatusPayload& in, std::uint8_t* buf, std::size_t cap);
inline DecodeStatus decode_status(const std::uint8_t* buf, std::size_t len, StatusPayload& out);

struct CountersPayload {  // saturating copies of the loop counters
  std::uint32_t slips = 0, overruns = 0, rejected_samples = 0, dropped_frames = 0;
};
inline std::size_t encode_counters(const CountersPayload& in, std::uint8_t* buf, std::size_t cap);
inline DecodeStatus decode_counters(const std::uint8_t* buf, std::size_t len, CountersPayload& out);

// --- Replay records (firmware -> bus; firmware/protocol/README.md) -------------------------
// BinsTick, once per tick after BinsCounters: the tick's timing as a replay of
// the log needs it. Counters are cumulative since start and go on the wire
// modulo their width (the encoder masks; the decoder returns the wire value).
struct TickPayload {
  std::uint32_t tick = 0;          // executive tick number (12 bits on the wire)
  std::uint32_t frames_read = 0;   // frames the gyro input read since start (12 bits)
  std::uint32_t drain_frames = 0;  // of which read in this tick's drain (8 bits, saturating)
  std::uint32_t samples = 0;       // samples handed to the executive since start (8 bits)
  std::uint32_t slips = 0;         // deadlines skipped since start (12 bits)
  std::uint32_t overruns = 0;      // overrun cycles since start (2 bits)
  bool tx_failed = false;          // the previous tick's publish was refused
  bool input_error = false;        // this tick's drain ended on an input error
};
inline std::size_t encode_tick(const TickPayload& in, std::uint8_t* buf, std::size_t cap);
inline DecodeStatus decode_tick(const std::uint8_t* buf, std::size_t len, TickPayload& out);

// BinsStart, before the first tick's estimate and after every step of the
// receive time base: the executive's time origin on the logger's time base.
struct StartPayload {
  std::uint64_t start_us = 0;  // us since the Unix epoch (52 bits)
  std::uint8_t time_base = 0;  // receive time-base generation (3 bits)
  bool exact = false;          // kernel stamps and a whole-us origin: the log replays exactly
};
inline std::size_t encode_start(const StartPayload& in, std::uint8_t* buf, std::size_t cap);
inline DecodeStatus decode_start(const std::uint8_t* buf, std::size_t len, StartPayload& out);

// --- Command (bus -> firmware) ------------------------------------------------------------
inline constexpr std::uint8_t kCommandKey = 0xB1;
inline std::size_t encode_command(hal::Command cmd, std::uint8_t* buf, std::size_t cap);
// kOk only for a known code with the right DLC, key, inverted code and CRC.
inline DecodeStatus decode_command(const std::uint8_t* buf, std::size_t len, hal::Command& out);

}  // namespace bins::protocol

// The per-message functions above, inline (the bus adapters encode and decode
// with no call and no payload copy).
#include "bins/protocol/codec_fixed.hpp"  // IWYU pragma: export
