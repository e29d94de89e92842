#include "bins/estimation/paper_filter.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace bins {

namespace {
constexpr double kMaxAbsInputDps = 1e4;
constexpr double kMaxVarianceDps2 = 1e6;
}  // namespace

PaperFilter::PaperFilter() { reset(); }

FilterConfigStatus PaperFilter::configure(const PaperFilterParams& p, const FlightProgram& program,
                                          const GyroCalibration& cal) {
  using est_detail::finite_in;
  if (!finite_in(p.process_noise_dps2, 0.0, 1.0) || !finite_in(p.measurement_noise_dps2, 1e-12, 100.0) ||
      !finite_in(p.initial_variance_dps2, 1e-15, 100.0)) {
    return FilterConfigStatus::kBadNoise;
  }
  if (!est_detail::finite_vec(p.initial_rate_dps, 300.0)) return FilterConfigStatus::kBadRate;
  if (!est_detail::program_ok(program)) return FilterConfigStatus::kBadProgram;
  Mat3 inv;
  if (!est_detail::calibration_inverse(cal.matrix, cal.bias_dps, inv)) return FilterConfigStatus::kBadCalibration;
  params_ = p;
  program_ = program;
  const bool calibrated = p.measurement_matrix == MeasurementMatrix::kCalibrated;
  h_ = calibrated ? cal.matrix : Mat3::Identity();
  z_bias_dps_ = calibrated ? cal.bias_dps : Vec3::Zero();
  reset();
  return FilterConfigStatus::kOk;
}

void PaperFilter::restart(const Vec3& x) {
  x_ = x;
  p_ = Mat3::Identity() * params_.initial_variance_dps2;
}

void PaperFilter::reset() {
  restart(params_.initial_rate_dps);
  stages_.reset();
  started_ = params_.start == PaperFilterStart::kPowerOn;
  reopened_ = false;
}

void PaperFilter::on_liftoff(double /*t_s*/) {
  // Stage changes are taken from each sample's flight time (step 1); lift-off
  // only matters here for start = lift-off.
  if (!started_) {
    started_ = true;
    restart(params_.initial_rate_dps);
  }
}

void PaperFilter::resume_in_flight(const FlightResume& r) {
  reset();
  if (!r.liftoff_known) stages_.finish(program_);
}

void PaperFilter::bound_covariance() {
  p_ = 0.5 * (p_ + p_.transpose());
  bool repaired = false;
  for (int i = 0; i < 3; ++i) {
    if (!(p_(i, i) > 0.0)) {
      p_(i, i) = params_.initial_variance_dps2 * 1e-6;
      repaired = true;
    } else if (p_(i, i) > kMaxVarianceDps2) {
      p_(i, i) = kMaxVarianceDps2;
      repaired = true;
    }
  }
  if (repaired) ++counters_.covariance_repairs;
}

StepResult PaperFilter::step(const FilterInput& in) {
  ++counters_.steps;
  reopened_ = false;
  if (!started_ && in.in_flight) on_liftoff(in.t_s);
  if (!started_) return StepResult::kPredictOnly;

  if (stages_.advance(program_, in.in_flight, in.flight_time_s) && params_.restart_at_stage) {
    restart(program_.stages[static_cast<std::size_t>(stages_.stage())].rate_dps);
    reopened_ = true;
    ++counters_.reopenings;
  }

  p_.diagonal().array() += params_.process_noise_dps2;  // F = I, Q = qe I
  if (!in.has_measurement) {
    bound_covariance();
    return StepResult::kPredictOnly;
  }
  if (!est_detail::finite_vec(in.z_dps, kMaxAbsInputDps)) {
    ++counters_.rejected_invalid;
    bound_covariance();
    return StepResult::kRejectedInvalid;
  }
  const Vec3 z = in.z_dps - z_bias_dps_;
  const Mat3 r = Mat3::Identity() * params_.measurement_noise_dps2;
  const Mat3 s = h_ * p_ * h_.transpose() + r;
  const Eigen::LLT<Mat3> llt(s);
  if (llt.info() != Eigen::Success) {
    // Cannot happen with R > 0 and P symmetric PSD; repair and skip the update.
    ++counters_.covariance_repairs;
    p_ = Mat3::Identity() * params_.initial_variance_dps2;
    return StepResult::kRejectedInvalid;
  }
  const Mat3 k = llt.solve(h_ * p_).transpose();  // P H^T S^-1 (S, P symmetric)
  x_ += k * (z - h_ * x_);
  const Mat3 a = Mat3::Identity() - k * h_;
  p_ = a * p_ * a.transpose() + k * r * k.transpose();
  bound_covariance();
  ++counters_.accepted;
  return StepResult::kAccepted;
}

}  // namespace bins
