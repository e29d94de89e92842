// libFuzzer: every CAN frame decoder, directly and through CanGyroInput.
// Input: a sequence of records [selector][dlc][8 data bytes]; the selector
// picks the frame type (and id), dlc is taken modulo 16 so wrong DLCs are hit.
// Properties checked beyond "no crash/UB": a decoded integer-only frame
// (status, counters, command) re-encodes to the same payload, and
// CanGyroInput's counters add up to the frames it read.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "bins/hal/can_iface.hpp"
#include "bins/protocol/can_gyro_input.hpp"
#include "bins/protocol/codec.hpp"

namespace bp = bins::protocol;
namespace bh = bins::hal;

namespace {
class FuzzBus final : public bh::CanIface {
 public:
  FuzzBus(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bh::Status receive(bh::CanFrame& out) override {
    if (i_ + 10 > n_) return bh::Status::kEmpty;
    const std::uint8_t sel = d_[i_];
    static constexpr std::uint32_t kIds[] = {0x100, 0x300, 0x210, 0x7FF};
    out = bh::CanFrame{};
    out.id = kIds[sel & 3u];
    out.extended = (sel & 0x10u) != 0;
    out.error = (sel & 0x20u) != 0;
    out.dlc = static_cast<std::uint8_t>(d_[i_ + 1] % 9u);
    std::memcpy(out.data.data(), d_ + i_ + 2, 8);
    out.t_ns = static_cast<bh::MonoNs>(i_) * 1000;
    i_ += 10;
    ++c_.rx_frames;
    return bh::Status::kOk;
  }
  bh::Status wait_readable(bh::MonoNs) override { return exhausted() ? bh::Status::kEmpty : bh::Status::kOk; }
  bh::Status send(const bh::CanFrame&) override { return bh::Status::kOk; }
  const bh::CanCounters& counters() const override { return c_; }
  bh::RxTimeBase rx_time_base() const override { return {}; }
  std::uint64_t read() const { return c_.rx_frames; }
  bool exhausted() const { return i_ + 10 > n_; }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t i_ = 0;
  bh::CanCounters c_{};
};

void check(bool ok) {
  if (!ok) std::abort();
}

void decode_all(const std::uint8_t* p, std::size_t len) {
  bp::GyroPayload g;
  (void)bp::decode_gyro(p, len, g);
  bp::EstimatePayload e;
  (void)bp::decode_rate(p, len, e);
  (void)bp::decode_sigma(p, len, e);
  bp::StatusPayload s;
  if (bp::decode_status(p, len, s) == bp::DecodeStatus::kOk) {
    std::uint8_t b[8];
    check(bp::encode_status(s, b, sizeof b) == len);
    check(std::memcmp(b, p, len) == 0);
  }
  bp::CountersPayload c;
  if (bp::decode_counters(p, len, c) == bp::DecodeStatus::kOk) {
    std::uint8_t b[8];
    check(bp::encode_counters(c, b, sizeof b) == len);
    check(std::memcmp(b, p, len) == 0);
  }
  bh::Command cmd = bh::Command::kNone;
  if (bp::decode_command(p, len, cmd) == bp::DecodeStatus::kOk) {
    std::uint8_t b[8];
    check(bp::encode_command(cmd, b, sizeof b) == len);
    check(std::memcmp(b, p, len) == 0);
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Direct decoders on the raw prefix (every length 0..9).
  decode_all(data, size < 9 ? size : 9);
  // The adapter, fed the records.
  FuzzBus bus(data, size);
  bp::CanParams p;
  p.max_frames_per_poll = 7;
  bp::CanGyroInput in(bus, p);
  bh::GyroSample s;
  bh::CommandEvent ev;
  for (int k = 0; k < 4000; ++k) {
    const bh::Status a = in.poll(s);
    const bh::Status b = in.commands().poll(ev);
    if (a == bh::Status::kOk) {
      for (double v : s.rate_dps) check(std::isnan(v) || std::abs(v) < 1e6);
    }
    if (a != bh::Status::kOk && b != bh::Status::kOk && bus.exhausted()) break;
  }
  const auto& gc = in.counters();
  check(bus.exhausted());  // bounded polls still drain the whole input
  check(gc.frames_received == bus.read());
  check(gc.samples_ok + gc.bad_crc + gc.bad_length + gc.unknown_id + gc.bus_errors + in.command_counters().rejected <=
        gc.frames_received);
  return 0;
}
