#include "bins/executive/filter_bank.hpp"

#include "bins/estimation/flight_filter.hpp"
#include "bins/estimation/paper_filter.hpp"

namespace bins {

struct FilterBank::Impl {
  PaperFilter paper;
  FlightFilter flight;
  FilterConfigStatus status = FilterConfigStatus::kOk;
  const char* failed = nullptr;
};

FilterBank::FilterBank(const Params& p) : impl_(std::make_unique<Impl>()) {
  Impl& i = *impl_;
  FilterConfigStatus s = i.paper.configure(p.filter.paper, p.program, p.calibration);
  if (s != FilterConfigStatus::kOk && i.failed == nullptr) {
    i.status = s;
    i.failed = "paper";
  }
  s = i.flight.configure(p.filter.flight, p.program, p.calibration);
  if (s != FilterConfigStatus::kOk && i.failed == nullptr) {
    i.status = s;
    i.failed = "flight";
  }
}

FilterBank::~FilterBank() = default;

bool FilterBank::ok() const { return impl_->failed == nullptr; }

std::string FilterBank::error() const {
  if (ok()) return "";
  return std::string("filter '") + impl_->failed + "' rejected its parameters: " + to_string(impl_->status);
}

RateFilter& FilterBank::get(FilterKind kind) {
  switch (kind) {
    case FilterKind::kPaper: return impl_->paper;
    case FilterKind::kFlight: break;
  }
  return impl_->flight;
}

}  // namespace bins
