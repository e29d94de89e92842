#pragma once
// Static wiring of the rate filters: one object of each kind, built once at
// init from Params; the executive is handed the one the config selects.
#include <memory>
#include <string>

#include "bins/config/params.hpp"
#include "bins/estimation/rate_filter.hpp"

namespace bins {

class FilterBank {
 public:
  explicit FilterBank(const Params& p);
  ~FilterBank();
  FilterBank(const FilterBank&) = delete;
  FilterBank& operator=(const FilterBank&) = delete;
  // false when a filter rejected its parameters (a start-up error: the
  // config loader's ranges should make this unreachable).
  bool ok() const;
  std::string error() const;
  RateFilter& get(FilterKind kind);

 private:
  struct Impl;
  // Allocated once here, at init; never on the flight path.
  std::unique_ptr<Impl> impl_;
};

}  // namespace bins
