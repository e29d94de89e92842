#include <cstring>
#include <string>

#include "bins/config/table_reader.hpp"
#include "bins/protocol/can_params.hpp"

namespace bins::protocol {

bool set_interface(CanParams& p, const char* name) {
  const std::size_t n = name != nullptr ? std::strlen(name) : 0;
  if (n == 0 || n > kIfNameMax) return false;
  p.interface.fill('\0');
  std::memcpy(p.interface.data(), name, n);
  return true;
}

}  // namespace bins::protocol

namespace bins::config {

void load_can_section(TableReader& root, protocol::CanParams& p) {
  TableReader t = root.sub("can");
  std::string ifname = p.interface.data();
  t.string("interface", ifname, protocol::kIfNameMax);
  if (!t.failed() && !protocol::set_interface(p, ifname.c_str())) {
    t.fail("interface", "must be 1.." + std::to_string(protocol::kIfNameMax) + " characters");
  }
  std::uint32_t* ids[] = {&p.gyro_id,     &p.rate_id,    &p.sigma_id, &p.status_id,
                          &p.counters_id, &p.command_id, &p.tick_id,  &p.start_id};
  const char* names[] = {"gyro_id",     "rate_id",    "sigma_id", "status_id",
                         "counters_id", "command_id", "tick_id",  "start_id"};
  constexpr std::size_t kIds = sizeof names / sizeof names[0];
  for (std::size_t i = 0; i < kIds; ++i) t.integer(names[i], *ids[i], 0, 0x7FF);
  for (std::size_t i = 0; i < kIds && !t.failed(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (*ids[i] == *ids[j]) {
        t.fail(names[i], std::string("must differ from can.") + names[j]);
        break;
      }
    }
  }
  t.integer("max_frames_per_poll", p.max_frames_per_poll, 1, 4096);
  t.number("reopen_interval_s", p.reopen_interval_s, 0.01, 10.0);
  t.finish();
}

void load_runtime_section(TableReader& root, protocol::RuntimeParams& p) {
  TableReader t = root.sub("runtime");
  t.integer("rt_priority", p.rt_priority, 0, 99);
  t.boolean("lock_memory", p.lock_memory);
  t.number("stats_interval_s", p.stats_interval_s, 0.0, 3600.0);
  std::string path = p.restart_record_path.data();
  t.string("restart_record_path", path, protocol::kRestartPathMax);
  if (!t.failed() && !path.empty() && (path[0] != '/' || path.back() == '/')) {
    t.fail("restart_record_path", "must be empty or an absolute file path");
  } else if (!t.failed()) {
    p.restart_record_path = protocol::RuntimeParams::make_path(path.c_str());
  }
  t.finish();
}

}  // namespace bins::config
