#include "gpio_discrete.hpp"

#include <gpiod.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace bins::hal_linux {

GpiodDiscrete::~GpiodDiscrete() { close(); }

void GpiodDiscrete::close() {
  if (chip_ != nullptr) gpiod_chip_close(chip_);  // releases every requested line
  chip_ = nullptr;
  out_lines_.fill(nullptr);
  in_line_ = nullptr;
}

bool GpiodDiscrete::open(const GpioParams& p, hal::Clock& clock, std::string& error) {
  close();
  p_ = p;
  clock_ = &clock;
  c_ = {};
  have_written_ = false;
  error = validate(p);
  if (!error.empty()) return false;
  if (!p.enabled) return true;
  chip_ = gpiod_chip_open_lookup(p.chip.c_str());
  if (chip_ == nullptr) {
    c_.last_errno = errno;
    error = "gpio: cannot open chip '" + p.chip + "': " + std::strerror(errno);
    return false;
  }
  const unsigned nlines = gpiod_chip_num_lines(chip_);
  auto line_error = [&](std::uint32_t off, const char* what) {
    c_.last_errno = errno;
    error = "gpio: chip '" + p.chip + "' offset " + std::to_string(off) + ": " + what + ": " +
            (errno != 0 ? std::strerror(errno) : "failed");
    close();
    return false;
  };
  // One request for all output lines: gpiod_line_set_value_bulk() writes
  // through the first line's request handle, so lines requested one by one
  // would silently keep their initial level (seen on the PL061: only line 0
  // followed the firmware). Together they also change in one ioctl.
  gpiod_line_bulk bulk{};
  gpiod_line_bulk_init(&bulk);
  int initial[16] = {};
  for (std::uint32_t i = 0; i < p.num_outputs; ++i) {
    const GpioOutputLine& o = p.outputs[i];
    errno = 0;
    if (o.offset >= nlines) {
      errno = ERANGE;
      return line_error(o.offset, "no such line");
    }
    gpiod_line* l = gpiod_chip_get_line(chip_, o.offset);
    if (l == nullptr) return line_error(o.offset, "cannot get line");
    if (gpiod_line_is_used(l)) {  // name the line the bulk request would fail on
      errno = EBUSY;
      const char* holder = gpiod_line_consumer(l);
      return line_error(
          o.offset,
          (std::string("request as output failed (held by '") + (holder != nullptr ? holder : "?") + "')").c_str());
    }
    gpiod_line_bulk_add(&bulk, l);
    initial[i] = o.active_low ? 1 : 0;
    out_lines_[i] = l;
  }
  if (p.num_outputs > 0 && gpiod_line_request_bulk_output(&bulk, kConsumer, initial) != 0) {
    std::string offs;
    for (std::uint32_t i = 0; i < p.num_outputs; ++i) offs += (i ? "," : "") + std::to_string(p.outputs[i].offset);
    c_.last_errno = errno;
    error = "gpio: chip '" + p.chip + "' offsets " + offs +
            ": request as outputs failed: " + (errno != 0 ? std::strerror(errno) : "failed");
    close();
    return false;
  }
  if (p.liftoff_enabled) {
    errno = 0;
    if (p.liftoff_offset >= nlines) {
      errno = ERANGE;
      return line_error(p.liftoff_offset, "no such line");
    }
    in_line_ = gpiod_chip_get_line(chip_, p.liftoff_offset);
    if (in_line_ == nullptr) return line_error(p.liftoff_offset, "cannot get line");
    if (gpiod_line_request_both_edges_events(in_line_, kConsumer) != 0)
      return line_error(p.liftoff_offset, "request for edge events failed");
    const int v = gpiod_line_get_value(in_line_);
    if (v < 0) return line_error(p.liftoff_offset, "cannot read initial level");
    deb_.configure(static_cast<std::int64_t>(p.debounce_ms * 1e6), p.liftoff_active_low);
    deb_.reset(v != 0, clock.now());
  }
  return true;
}

hal::Status GpiodDiscrete::read_inputs(hal::DiscreteInputs& out) {
  if (in_line_ != nullptr) {
    const timespec zero{0, 0};
    gpiod_line_event ev[kMaxEventsPerRead];
    const int w = gpiod_line_event_wait(in_line_, &zero);
    if (w < 0) {
      ++c_.read_errors;
      c_.last_errno = errno;
      return hal::Status::kError;
    }
    if (w > 0) {
      const int n = gpiod_line_event_read_multiple(in_line_, ev, kMaxEventsPerRead);
      if (n < 0) {
        ++c_.read_errors;
        c_.last_errno = errno;
        return hal::Status::kError;
      }
      for (int i = 0; i < n; ++i) {
        const std::int64_t t = static_cast<std::int64_t>(ev[i].ts.tv_sec) * 1'000'000'000 + ev[i].ts.tv_nsec;
        deb_.edge(ev[i].event_type == GPIOD_LINE_EVENT_RISING_EDGE, t);
      }
    }
    deb_.update(clock_->now());
    c_.edges = deb_.edges();
    c_.bounces_filtered = deb_.bounces_filtered();
  }
  deb_.publish(out, hal::kInLiftoff);
  return hal::Status::kOk;
}

hal::Status GpiodDiscrete::write_outputs(std::uint64_t word) {
  if (p_.num_outputs == 0 || chip_ == nullptr) return hal::Status::kOk;
  std::uint64_t mask = 0;
  for (std::uint32_t i = 0; i < p_.num_outputs; ++i) mask |= 1ull << p_.outputs[i].bit;
  if (have_written_ && ((word ^ last_word_) & mask) == 0) return hal::Status::kOk;
  gpiod_line_bulk bulk{};
  gpiod_line_bulk_init(&bulk);
  int values[16] = {};
  for (std::uint32_t i = 0; i < p_.num_outputs; ++i) {
    gpiod_line_bulk_add(&bulk, out_lines_[i]);
    const bool on = ((word >> p_.outputs[i].bit) & 1u) != 0;
    values[i] = (on != p_.outputs[i].active_low) ? 1 : 0;
  }
  ++c_.writes;
  if (gpiod_line_set_value_bulk(&bulk, values) != 0) {
    ++c_.write_errors;
    c_.last_errno = errno;
    return hal::Status::kError;
  }
  have_written_ = true;
  last_word_ = word;
  return hal::Status::kOk;
}

}  // namespace bins::hal_linux
