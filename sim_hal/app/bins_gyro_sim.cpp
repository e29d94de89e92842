// bins-gyro-sim: the simulated rate gyro on a real CAN interface. Sends one
// GyroSample frame per period on absolute deadlines (CLOCK_MONOTONIC), from
// the sim HAL's truth and error model (paper eq. 3-4, Table 2; the config's
// [sim.dynamics] / --dynamics vehicle motion and [sim.error_model] terms),
// sends the lift-off command at the end of the pad phase, and can inject faults.
//
//   --faults SPEC: comma-separated list of
//     crc:P  dlc:P  gap:P  dup:P  ooo:P  nan:P  sat:P   per-sample probability P
//     silence:T+L                                no frames for L s from T s
//     flood:T+L[@FPS]                            unknown-id (0x555) frames at
//                                                FPS (default 8000 = 1 Mbit/s
//                                                bus capacity) for L s from T s
//     crc@N dlc@N gap@N dup@N ooo@N nan@N sat@N  one-shot: sample N only
//     silence@N+L                                one-shot: samples N..N+L-1 not sent
//   (T = time since the first sample, s; N = sample index, 0 = first sample;
//   one-shots may repeat.) ooo = out of order: sample N is held back and sent
//   right after sample N+1. Random faults are drawn from their own stream
//   seeded by --seed, so a run is reproducible; one-shots draw nothing. Every
//   one-shot prints "bins-gyro-sim: inject KIND sample=N seq=S unix_s=T" on
//   stderr when it takes effect (T = CLOCK_REALTIME, the clock candump uses),
//   and "bins-gyro-sim: first sample unix_s=T" before the first sample.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include "cli.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <vector>

#include "bins/config/config_loader.hpp"
#include "bins/protocol/codec.hpp"
#include "bins/sim/gyro_model.hpp"
#include "posix_clock.hpp"
#include "socketcan_iface.hpp"

using namespace bins;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

enum class Kind : std::uint8_t { kCrc, kDlc, kGap, kDup, kOoo, kNan, kSat, kSilence };
constexpr const char* kKindNames[] = {"crc", "dlc", "gap", "dup", "ooo", "nan", "sat", "silence"};

struct OneShot {
  Kind kind;
  std::uint64_t first, count;  // sample indices first .. first+count-1
};

struct Faults {
  double crc = 0, dlc = 0, gap = 0, dup = 0, ooo = 0, nan = 0, sat = 0;
  std::vector<OneShot> shots;
  double silence_t = -1, silence_len = 0;
  double flood_t = -1, flood_len = 0, flood_fps = 8000;
};

bool parse_window(const std::string& v, double& t, double& len, double* fps) {
  std::string s = v;
  if (fps != nullptr) {
    const auto at = s.find('@');
    if (at != std::string::npos) {
      *fps = std::atof(s.substr(at + 1).c_str());
      s = s.substr(0, at);
      if (!(*fps > 0 && *fps <= 100000)) return false;
    }
  }
  const auto plus = s.find('+');
  if (plus == std::string::npos) return false;
  char* e1 = nullptr;
  char* e2 = nullptr;
  const std::string a = s.substr(0, plus), b = s.substr(plus + 1);
  t = std::strtod(a.c_str(), &e1);
  len = std::strtod(b.c_str(), &e2);
  return *e1 == '\0' && *e2 == '\0' && t >= 0 && len > 0;
}

std::string parse_faults(const std::string& spec, Faults& f) {
  std::size_t pos = 0;
  while (pos < spec.size()) {
    std::size_t end = spec.find(',', pos);
    if (end == std::string::npos) end = spec.size();
    const std::string item = spec.substr(pos, end - pos);
    pos = end + 1;
    const auto at = item.find('@');
    if (at != std::string::npos && item.find(':') == std::string::npos) {
      const std::string k = item.substr(0, at), v = item.substr(at + 1);
      int kind = -1;
      for (int i = 0; i < 8; ++i)
        if (k == kKindNames[i]) kind = i;
      if (kind < 0) return "fault '" + item + "': unknown one-shot kind (crc dlc gap dup ooo nan sat silence)";
      OneShot o{static_cast<Kind>(kind), 0, 1};
      char* e = nullptr;
      const std::string n = v.substr(0, v.find('+'));
      o.first = std::strtoull(n.c_str(), &e, 10);
      if (n.empty() || *e != '\0') return "fault '" + item + "': expected KIND@N (sample index)";
      if (o.kind == Kind::kSilence) {
        if (v.find('+') == std::string::npos) return "fault '" + item + "': expected silence@N+L (L samples)";
        const std::string l = v.substr(v.find('+') + 1);
        o.count = std::strtoull(l.c_str(), &e, 10);
        if (l.empty() || *e != '\0' || o.count == 0) return "fault '" + item + "': expected silence@N+L, L >= 1";
      } else if (v.find('+') != std::string::npos) {
        return "fault '" + item + "': only silence takes a length";
      }
      f.shots.push_back(o);
      continue;
    }
    const auto colon = item.find(':');
    if (colon == std::string::npos) return "fault '" + item + "': expected KIND:VALUE or KIND@N";
    const std::string k = item.substr(0, colon), v = item.substr(colon + 1);
    double* prob = k == "crc"   ? &f.crc
                   : k == "dlc" ? &f.dlc
                   : k == "gap" ? &f.gap
                   : k == "dup" ? &f.dup
                   : k == "ooo" ? &f.ooo
                   : k == "nan" ? &f.nan
                   : k == "sat" ? &f.sat
                                : nullptr;
    if (prob != nullptr) {
      char* e = nullptr;
      *prob = std::strtod(v.c_str(), &e);
      if (*e != '\0' || !(*prob >= 0 && *prob <= 1)) return "fault '" + item + "': probability must be in [0, 1]";
    } else if (k == "silence") {
      if (!parse_window(v, f.silence_t, f.silence_len, nullptr)) return "fault '" + item + "': expected silence:T+L";
    } else if (k == "flood") {
      if (!parse_window(v, f.flood_t, f.flood_len, &f.flood_fps))
        return "fault '" + item + "': expected flood:T+L[@FPS]";
    } else {
      return "fault '" + item + "': unknown kind (crc dlc gap dup ooo nan sat silence flood)";
    }
  }
  return "";
}

struct Stats {
  unsigned long sent = 0, crc = 0, dlc = 0, gap = 0, dup = 0, ooo = 0, nan = 0, sat = 0, silent = 0;
  unsigned long flood = 0, tx_full = 0, tx_down = 0, commands = 0;
};

}  // namespace

int main(int argc, char** argv) {
  bins::cli::App app{"bins-gyro-sim: simulated rate gyro (paper error model) on a CAN interface"};
  std::string iface = "vcan0", profile = "paper2012", dynamics, truth_out, faults_spec, config_path;
  std::uint64_t seed = 1;
  double pad_s = NAN, duration_s = NAN;
  bool no_liftoff_command = false;
  app.add_option("--iface", iface, "CAN interface").show_default();
  app.add_option("--profile", profile, "truth profile").one_of({"paper2012"}).show_default();
  app.add_option("--seed", seed, "seed of the error model and the faults").show_default();
  app.add_option("--pad-s", pad_s, "seconds on the pad before lift-off (default: sim.pad_s, 60)");
  app.add_option("--duration-s", duration_s, "seconds in all (default: pad + program end)");
  app.add_option("--dynamics", dynamics, "truth vehicle motion (default: the config's sim.dynamics.model, paper)")
      .one_of(std::vector<std::string>(kDynamicsModelNames.begin(), kDynamicsModelNames.end()));
  app.add_option("--truth-out", truth_out,
                 "truth CSV, one row per sample sent: unix_time_s,flight_time_s,wx_dps,wy_dps,wz_dps (truth),"
                 "t_s (power-on time),mx_dps,my_dps,mz_dps (sensor model output, before faults and CAN "
                 "encoding),nx_dps,ny_dps,nz_dps ([program] rate)");
  app.add_option(
      "--faults", faults_spec,
      "faults, e.g. crc:0.01,dlc:0.01,gap:0.01,dup:0.01,ooo:0.01,nan:0.01,sat:0.01,silence:20+1,flood:30+5@8000; "
      "one-shots at sample N: crc@N,ooo@N,silence@N+L (see the header)");
  app.add_option("--config", config_path, "TOML config ([sim], [program], [can] ids)").existing_file();
  app.add_flag("--no-liftoff-command", no_liftoff_command, "do not send the lift-off command frame");
  if (const auto rc = app.parse(argc, argv)) return *rc;

  Params params;
  if (!config_path.empty()) {
    const ConfigResult r = load_config_file(config_path, params);
    if (!r.ok) {
      std::cerr << "bins-gyro-sim: " << r.error << "\n";
      return 2;
    }
  }
  for (std::size_t i = 0; i < kDynamicsModelNames.size(); ++i) {
    if (dynamics == kDynamicsModelNames[i]) params.sim.dynamics.model = static_cast<DynamicsModel>(i);
  }
  if (!std::isnan(pad_s)) {
    if (!(pad_s >= 0 && pad_s <= 86400)) {
      std::cerr << "bins-gyro-sim: --pad-s must be in [0, 86400]\n";
      return 2;
    }
    params.sim.pad_s = pad_s;
  }
  Faults faults;
  if (const std::string e = parse_faults(faults_spec, faults); !e.empty()) {
    std::cerr << "bins-gyro-sim: --faults: " << e << "\n";
    return 2;
  }
  const double total_s = !std::isnan(duration_s) ? duration_s : params.sim.pad_s + params.program.end_s;
  if (!(total_s > 0)) {
    std::cerr << "bins-gyro-sim: --duration-s must be > 0\n";
    return 2;
  }
  const double period_s = params.executive.period_s;
  const auto period_ns = static_cast<std::int64_t>(std::llround(period_s * 1e9));

  std::FILE* truth = nullptr;
  if (!truth_out.empty()) {
    truth = std::fopen(truth_out.c_str(), "w");
    if (truth == nullptr) {
      std::perror(("bins-gyro-sim: " + truth_out).c_str());
      return 2;
    }
    std::fprintf(truth,
                 "unix_time_s,flight_time_s,wx_dps,wy_dps,wz_dps,t_s,mx_dps,my_dps,mz_dps,nx_dps,ny_dps,nz_dps\n");
  }

  hal_linux::PosixClock clock;
  hal_linux::SocketCanConfig cc;
  cc.interface = iface.c_str();
  cc.receive_enabled = false;
  hal_linux::SocketCanIface can(clock, cc);
  const hal::Status ost = can.open();
  if (ost != hal::Status::kOk) {
    std::cerr << "bins-gyro-sim: cannot open " << iface << ": " << hal::to_string(ost) << " ("
              << std::strerror(can.counters().last_errno) << ")\n";
    return 1;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);

  // Flood frames go out in batches through sendmmsg on a second raw socket:
  // one system call per batch, so the generator itself (inside UML, where a
  // system call costs ~0.2 ms) neither starves nor delays the sensor frames.
  int flood_fd = -1;
  std::vector<can_frame> flood_frames;
  std::vector<iovec> flood_iov;
  std::vector<mmsghdr> flood_msgs;
  if (faults.flood_t >= 0) {
    flood_fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    ifreq ifr{};
    std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", iface.c_str());
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    if (flood_fd < 0 || ::ioctl(flood_fd, SIOCGIFINDEX, &ifr) < 0 ||
        (addr.can_ifindex = ifr.ifr_ifindex, ::bind(flood_fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0)) {
      std::perror("bins-gyro-sim: flood socket");
      return 1;
    }
    ::setsockopt(flood_fd, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
    const std::size_t per_slot = static_cast<std::size_t>(std::lround(faults.flood_fps * period_s / 8));
    flood_frames.resize(per_slot > 0 ? per_slot : 1);
    flood_iov.resize(flood_frames.size());
    flood_msgs.resize(flood_frames.size());
    for (std::size_t i = 0; i < flood_frames.size(); ++i) {
      flood_frames[i] = can_frame{};
      flood_frames[i].can_id = 0x555;
      flood_frames[i].can_dlc = 8;
      flood_frames[i].data[0] = static_cast<std::uint8_t>(i);
      flood_iov[i] = iovec{&flood_frames[i], sizeof(can_frame)};
      flood_msgs[i] = mmsghdr{};
      flood_msgs[i].msg_hdr.msg_iov = &flood_iov[i];
      flood_msgs[i].msg_hdr.msg_iovlen = 1;
    }
  }

  sim::GyroModel model(params.sim, params.program);
  model.start_run(seed, 0);
  std::mt19937_64 frng(seed ^ 0x9E3779B97F4A7C15ull);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Stats st;
  auto send = [&](const hal::CanFrame& f) {
    const hal::Status s = can.send(f);
    if (s == hal::Status::kTxFull) ++st.tx_full;
    else if (s == hal::Status::kDown || s == hal::Status::kNoDevice) ++st.tx_down;
    return s == hal::Status::kOk;
  };

  const std::uint64_t n = static_cast<std::uint64_t>(std::floor(total_s / period_s + 1e-9));
  const hal::MonoNs t0 = clock.now() + period_ns;
  // When the first sample goes out, on the bus logger's clock: scripts time
  // their actions from it, not from this program's launch (which takes 0.3-3 s
  // in UML on a loaded host).
  std::fprintf(stderr, "bins-gyro-sim: first sample unix_s=%.6f\n",
               static_cast<double>(clock.utc_now() + period_ns) / 1e9);
  bool liftoff_sent = no_liftoff_command;
  std::uint8_t seq = 0;
  hal::CanFrame held;
  bool have_held = false;
  for (std::uint64_t k = 1; k <= n && g_stop == 0; ++k) {
    const hal::MonoNs deadline = t0 + static_cast<std::int64_t>(k - 1) * period_ns;
    clock.sleep_until(deadline);
    const double t_s = static_cast<double>(k) * period_s;        // power-on time of this sample
    const double rel_s = static_cast<double>(k - 1) * period_s;  // since the first sample
    const sim::GyroTruthSample ts = model.sample(t_s);
    if (!liftoff_sent && ts.flight_time_s >= 0.0) {
      hal::CanFrame c;
      c.id = params.can.command_id;
      c.dlc = static_cast<std::uint8_t>(protocol::encode_command(hal::Command::kLiftoff, c.data.data(), 8));
      if (send(c)) ++st.commands;
      liftoff_sent = true;
    }
    const std::uint64_t idx = k - 1;
    // One-shots: `active` = this sample is in the shot's range; `note` prints
    // the injection once, at the first sample of the range.
    auto active = [&](Kind kd) {
      for (const OneShot& o : faults.shots)
        if (o.kind == kd && idx >= o.first && idx - o.first < o.count) return true;
      return false;
    };
    protocol::GyroPayload g;
    for (int a = 0; a < 3; ++a) g.rate_dps[static_cast<std::size_t>(a)] = ts.measured_dps[a];
    g.seq = seq++;
    auto note = [&](Kind kd) {
      for (const OneShot& o : faults.shots) {
        if (o.kind == kd && o.first == idx) {
          std::fprintf(stderr, "bins-gyro-sim: inject %s sample=%llu seq=%u unix_s=%.6f\n",
                       kKindNames[static_cast<int>(kd)], static_cast<unsigned long long>(idx),
                       static_cast<unsigned>(g.seq), static_cast<double>(clock.utc_now()) / 1e9);
          return;
        }
      }
    };
    const bool silent_shot = active(Kind::kSilence);
    const bool silent = silent_shot || (faults.silence_t >= 0 && rel_s >= faults.silence_t &&
                                        rel_s < faults.silence_t + faults.silence_len);
    if (silent) {
      ++st.silent;
      if (silent_shot) note(Kind::kSilence);
    } else if (active(Kind::kGap) || (faults.gap > 0 && u01(frng) < faults.gap)) {
      ++st.gap;  // lost sample: the sequence number is used up, nothing sent
      note(Kind::kGap);
    } else {
      if (active(Kind::kNan) || (faults.nan > 0 && u01(frng) < faults.nan)) {
        g.rate_dps[0] = NAN;
        ++st.nan;
        note(Kind::kNan);
      }
      if (active(Kind::kSat) || (faults.sat > 0 && u01(frng) < faults.sat)) {
        g.rate_dps = {1e6, 1e6, 1e6};
        ++st.sat;
        note(Kind::kSat);
      }
      hal::CanFrame f;
      f.id = params.can.gyro_id;
      f.dlc = static_cast<std::uint8_t>(protocol::encode_gyro(g, f.data.data(), 8));
      if (active(Kind::kCrc) || (faults.crc > 0 && u01(frng) < faults.crc)) {
        f.data[7] ^= 0x5A;
        ++st.crc;
        note(Kind::kCrc);
      }
      if (active(Kind::kDlc) || (faults.dlc > 0 && u01(frng) < faults.dlc)) {
        f.dlc = 7;
        ++st.dlc;
        note(Kind::kDlc);
      }
      const bool dup = active(Kind::kDup) || (faults.dup > 0 && u01(frng) < faults.dup);
      const bool hold = !have_held && (active(Kind::kOoo) || (faults.ooo > 0 && u01(frng) < faults.ooo));
      if (hold) {
        held = f;  // sent right after the next frame: out of order on the bus
        have_held = true;
        ++st.ooo;
        note(Kind::kOoo);
      } else {
        if (send(f)) ++st.sent;
        if (dup && send(f)) {
          ++st.dup;
          note(Kind::kDup);
        }
        if (have_held && !hold) {
          if (send(held)) ++st.sent;
          have_held = false;
        }
      }
      if (truth != nullptr) {
        std::fprintf(truth, "%.6f,%.6f,%.9g,%.9g,%.9g,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                     static_cast<double>(clock.utc_now()) / 1e9, ts.flight_time_s, ts.truth_dps[0], ts.truth_dps[1],
                     ts.truth_dps[2], ts.t_s, ts.measured_dps[0], ts.measured_dps[1], ts.measured_dps[2],
                     ts.nominal_dps[0], ts.nominal_dps[1], ts.nominal_dps[2]);
      }
    }
    if (faults.flood_t >= 0 && rel_s >= faults.flood_t && rel_s < faults.flood_t + faults.flood_len) {
      // Spread this period's share of the flood over 8 sub-slots up to the next sample.
      const int slots = 8;
      for (int sl = 0; sl < slots && g_stop == 0; ++sl) {
        clock.sleep_until(deadline + sl * (period_ns / slots) + period_ns / (2 * slots));
        std::size_t done = 0;
        while (done < flood_msgs.size()) {
          const int r = ::sendmmsg(flood_fd, flood_msgs.data() + done, static_cast<unsigned>(flood_msgs.size() - done),
                                   MSG_DONTWAIT);
          if (r <= 0) {
            st.tx_full += flood_msgs.size() - done;  // queue full: the rest of this batch is dropped
            break;
          }
          done += static_cast<std::size_t>(r);
          st.flood += static_cast<unsigned long>(r);
        }
      }
    }
  }
  if (have_held && send(held)) ++st.sent;  // the run ended right after an ooo sample
  if (flood_fd >= 0) ::close(flood_fd);
  if (truth != nullptr && std::fclose(truth) != 0) {
    std::perror("bins-gyro-sim: truth CSV");
    return 1;
  }
  std::fprintf(stderr,
               "bins-gyro-sim: final sent=%lu commands=%lu crc=%lu dlc=%lu gap=%lu dup=%lu ooo=%lu nan=%lu sat=%lu "
               "silent=%lu flood=%lu tx_full=%lu tx_down=%lu reopens=%llu\n",
               st.sent, st.commands, st.crc, st.dlc, st.gap, st.dup, st.ooo, st.nan, st.sat, st.silent, st.flood,
               st.tx_full, st.tx_down, static_cast<unsigned long long>(can.counters().reopens));
  return 0;
}
