// The executive's restart path (executive.hpp, "Restart"): start-up only,
// and the one record write after lift-off. Never on a steady tick.
#include <cmath>

#include "bins/executive/executive.hpp"
#include "executive_detail.hpp"

namespace bins {

using exec_detail::kWarnRestart;

void Executive::restore(hal::MonoNs now) {
  if (w_.restart != nullptr) {
    have_boot_id_ = w_.restart->boot_id(boot_id_) == hal::Status::kOk;
    std::array<std::uint8_t, hal::kRestartStoreMaxBytes> buf{};
    std::size_t n = 0;
    const hal::Status st = have_boot_id_ ? w_.restart->read(buf.data(), buf.size(), n) : hal::Status::kError;
    if (!have_boot_id_) {
      warn(kWarnRestart, now, "restart record: boot id unreadable; no record read or written");
    } else if (st == hal::Status::kOk) {
      RestartRecord r;
      record_status_ = decode_restart_record(buf.data(), n, boot_id_, now, p_.restart_max_age_s, r);
      if (record_status_ == RecordStatus::kOk && r.filter != w_.filter->kind())
        record_status_ = RecordStatus::kBadField;
      if (record_status_ == RecordStatus::kOk) {
        resume_from(r, now);
        return;
      }
      ++counters_.restart_records_rejected;
      warn(kWarnRestart, now, "restart record ignored: %s", to_string(record_status_));
    } else if (st != hal::Status::kEmpty) {
      ++counters_.restart_records_rejected;
      warn(kWarnRestart, now, "restart record unreadable: %s", hal::to_string(st));
    }
  }
  // No record: a lift-off discrete already asserted gives no edge to wait for.
  if (w_.discretes == nullptr || !p_.liftoff_from_discrete) return;
  hal::DiscreteInputs in;
  if (w_.discretes->read_inputs(in) != hal::Status::kOk) {
    ++counters_.input_errors;
    return;
  }
  if ((in.levels & (1u << hal::kInLiftoff)) != 0) enter_flight_unknown(now);
}

void Executive::resume_from(const RestartRecord& r, hal::MonoNs now) {
  lifted_off_ = true;
  liftoff_ns_ = r.liftoff_ns;
  have_origin_ = true;
  sensor_origin_ns_ = r.sensor_origin_ns;
  FlightResume fr;
  fr.liftoff_known = true;
  fr.flight_time_s = static_cast<double>(now - r.liftoff_ns) / kNsPerS;
  fr.has_alignment = r.has_alignment;
  fr.align = r.align;
  w_.filter->resume_in_flight(fr);
  entry_ = FlightEntry::kResumed;
  persistent_ |= health_mask(kHealthRestarted);
  counters_.restart_resumed = 1;
  warn(kWarnRestart, now, "resumed in flight from the restart record: lift-off %.3f s ago", fr.flight_time_s);
}

void Executive::enter_flight_unknown(hal::MonoNs now) {
  // Lift-off taken as now; the filter neither follows the programme nor
  // trusts a pad alignment it never made. No record is written: its lift-off
  // time would be a guess.
  lifted_off_ = true;
  liftoff_ns_ = now;
  FlightResume fr;
  fr.liftoff_known = false;
  w_.filter->resume_in_flight(fr);
  entry_ = FlightEntry::kLiftoffUnknown;
  persistent_ |= health_mask(kHealthRestarted);
  counters_.restart_liftoff_unknown = 1;
  warn(kWarnRestart, now,
       "lift-off discrete asserted at start-up and no valid restart record: "
       "in flight, lift-off time unknown (programme not followed, bias from the nominal)");
}

void Executive::write_record(hal::MonoNs now) {
  record_due_ = false;
  RestartRecord r;
  r.boot_id = boot_id_;
  r.liftoff_ns = liftoff_ns_;
  r.sensor_origin_ns = sensor_origin_ns_;
  r.filter = w_.filter->kind();
  r.has_alignment = w_.filter->liftoff_alignment(r.align);
  std::array<std::uint8_t, kRestartRecordBytes> buf{};
  const std::size_t n = encode_restart_record(r, buf.data(), buf.size());
  const hal::Status st = have_boot_id_ ? w_.restart->write(buf.data(), n) : hal::Status::kError;
  if (st == hal::Status::kOk) {
    ++counters_.restart_writes;
    return;
  }
  ++counters_.restart_write_errors;
  warn(kWarnRestart, now, "restart record not written (%s): a restart in this flight cannot resume",
       have_boot_id_ ? hal::to_string(st) : "boot id unknown");
}

}  // namespace bins
