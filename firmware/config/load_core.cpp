#include <Eigen/LU>
#include <cmath>

#include "load_sections.hpp"

namespace bins::config {

void load_filter_sections(TableReader& root, Params& p) {
  TableReader f = root.sub("filter");
  f.enumeration("kind", p.filter.kind, {"paper", "flight"});
  {
    TableReader t = f.sub("paper");
    PaperFilterParams& q = p.filter.paper;
    t.number("process_noise_dps2", q.process_noise_dps2, 0.0, 1.0);
    t.positive("measurement_noise_dps2", q.measurement_noise_dps2, 100.0);
    t.positive("initial_variance_dps2", q.initial_variance_dps2, 100.0);
    t.vec3("initial_rate_dps", q.initial_rate_dps, -300.0, 300.0);
    t.enumeration("measurement_matrix", q.measurement_matrix, {"identity", "calibrated"});
    t.boolean("restart_at_stage", q.restart_at_stage);
    t.enumeration("start", q.start, {"power-on", "liftoff"});
    t.finish();
  }
  {
    TableReader t = f.sub("flight");
    FlightFilterParams& q = p.filter.flight;
    for (const NumberSpec<FlightFilterParams>& n : kFlightFilterNumbers) t.number(n.key, q.*(n.field), n.lo, n.hi);
    if (!t.failed() && q.persistent_gate_samples != std::floor(q.persistent_gate_samples)) {
      t.fail("persistent_gate_samples", "must be a whole number of samples");
    }
    t.enumeration("drift_time_origin", q.drift_time_origin, {"power-on", "stage-start", "liftoff"});
    t.vec3("earth_rate_dps", q.earth_rate_dps, -1.0, 1.0);
    t.finish();
  }
  f.finish();

  TableReader c = root.sub("calibration");
  c.mat3("matrix", p.calibration.matrix, -2.0, 2.0);
  c.vec3("bias_dps", p.calibration.bias_dps, -10.0, 10.0);
  if (!c.failed() && std::abs(p.calibration.matrix.determinant()) < 0.5) {
    c.fail("matrix", "is (near) singular: |det| must be >= 0.5");
  }
  c.finish();
}

void load_program_section(TableReader& root, Params& p) {
  if (!root.has("program")) return;
  TableReader t = root.sub("program");
  FlightProgram prog;
  t.table_array("stage", FlightProgram::kMaxStages, [&](TableReader& s, std::size_t i) {
    ProgramStage st;
    s.number("start_s", st.start_s, 0.0, 1e6);
    s.vec3("rate_dps", st.rate_dps, -300.0, 300.0);
    if (!s.has("start_s")) s.fail("start_s", "is required");
    if (i > 0 && st.start_s <= prog.stages[i - 1].start_s) {
      s.fail("start_s", "must be greater than the previous stage's start_s");
    }
    prog.stages[i] = st;
    prog.num_stages = i + 1;
  });
  t.number("end_s", prog.end_s, 0.0, 1e6);
  if (!t.failed()) {
    if (prog.num_stages == 0) t.fail("stage", "at least one [[program.stage]] is required");
    else if (prog.stages[0].start_s != 0.0) t.fail("stage", "the first stage must start at 0 s");
    else if (!(prog.end_s > prog.stages[prog.num_stages - 1].start_s))
      t.fail("end_s", "is required and must be after the last stage's start_s");
  }
  t.finish();
  if (!t.failed()) p.program = prog;
}

void load_executive_section(TableReader& root, Params& p) {
  TableReader t = root.sub("executive");
  ExecutiveParams& e = p.executive;
  t.number("period_s", e.period_s, 0.001, 1.0);
  t.integer("max_samples_per_tick", e.max_samples_per_tick, 1, 64);
  t.integer("max_commands_per_tick", e.max_commands_per_tick, 1, 64);
  t.integer("silence_limit_samples", e.silence_limit_samples, 1, 10000);
  t.integer("reject_limit_samples", e.reject_limit_samples, 1, 10000);
  t.integer("recover_good_samples", e.recover_good_samples, 1, 10000);
  t.number("max_abs_rate_dps", e.max_abs_rate_dps, 1.0, 10000.0);
  t.number("liftoff_time_s", e.liftoff_time_s, -1.0, 1e6);
  t.boolean("liftoff_from_discrete", e.liftoff_from_discrete);
  t.boolean("liftoff_from_command", e.liftoff_from_command);
  t.number("warn_interval_s", e.warn_interval_s, 0.0, 3600.0);
  t.boolean("phase_lock", e.phase_lock);
  t.number("phase_margin_s", e.phase_margin_s, -0.01, 0.02);
  t.number("sample_wait_s", e.sample_wait_s, 0.0, 0.03);
  t.number("phase_gain", e.phase_gain, 0.01, 1.0);
  t.number("restart_max_age_s", e.restart_max_age_s, 1.0, 86400.0);
  if (!t.failed() && !(e.sample_wait_s < e.period_s)) t.fail("sample_wait_s", "must be shorter than period_s");
  t.finish();
}

void load_sim_section(TableReader& root, Params& p) {
  TableReader t = root.sub("sim");
  SimParams& s = p.sim;
  t.number("pad_s", s.pad_s, 0.0, 86400.0);
  t.integer64("seed", s.seed);
  t.number("duration_s", s.duration_s, 0.0, 1e6);
  t.vec3("earth_rate_dps", s.earth_rate_dps, -1.0, 1.0);
  {
    TableReader m = t.sub("error_model");
    SimErrorModelParams& e = s.error_model;
    ErrorModelPreset preset = ErrorModelPreset::kPaper;  // first: the other keys override it
    m.enumeration("preset", preset, {"paper", "adis16350"});
    if (m.has("preset"))
      e = preset == ErrorModelPreset::kAdis16350 ? SimErrorModelParams::adis16350() : SimErrorModelParams{};
    m.number("scale_factor_sigma", e.scale_factor_sigma, 0.0, 0.5);
    m.number("misalignment_sigma_deg", e.misalignment_sigma_deg, 0.0, 10.0);
    m.enumeration("misalignment_units", e.misalignment_units, {"radians", "degrees-as-number"});
    m.number("bias_sigma_dps", e.bias_sigma_dps, 0.0, 10.0);
    m.number("random_drift_deg_per_sqrt_h", e.random_drift_deg_per_sqrt_h, 0.0, 1000.0);
    m.enumeration("drift_time_origin", e.drift_time_origin, {"power-on", "stage-start", "liftoff"});
    m.number("noise_sigma_dps", e.noise_sigma_dps, 0.0, 100.0);
    m.number("truth_process_noise_dps2", e.truth_process_noise_dps2, 0.0, 1.0);
    m.boolean("truncate_at_3sigma", e.truncate_at_3sigma);
    m.number("stage_rate_dispersion_dps", e.stage_rate_dispersion_dps, 0.0, 10.0);
    m.number("turn_on_bias_sigma_dps", e.turn_on_bias_sigma_dps, 0.0, 10.0);
    m.number("bias_instability_dps", e.bias_instability_dps, 0.0, 1.0);
    m.number("bias_instability_tau_min_s", e.bias_instability_tau_min_s, 0.01, 1e5);
    m.number("bias_instability_tau_max_s", e.bias_instability_tau_max_s, 1.0, 1e7);
    if (!m.failed() && !(e.bias_instability_tau_max_s >= 100.0 * e.bias_instability_tau_min_s &&
                         e.bias_instability_tau_max_s < 1e8 * e.bias_instability_tau_min_s)) {
      m.fail(m.has("bias_instability_tau_max_s") ? "bias_instability_tau_max_s" : "bias_instability_tau_min_s",
             "the bias-instability band must span 2 to 8 decades (tau_max / tau_min in [100, 1e8))");
    }
    m.number("bias_gm_sigma_dps", e.bias_gm_sigma_dps, 0.0, 10.0);
    m.number("bias_gm_tau_s", e.bias_gm_tau_s, 1e-3, 1e7);
    m.number("bias_rw_dps_per_sqrt_s", e.bias_rw_dps_per_sqrt_s, 0.0, 1.0);
    m.number("quantisation_lsb_dps", e.quantisation_lsb_dps, 0.0, 10.0);
    m.finish();
  }
  {
    TableReader d = t.sub("dynamics");
    SimDynamicsParams& y = s.dynamics;
    d.enumeration("model", y.model, kDynamicsModelNames);
    d.number("dispersion_sigma_dps", y.dispersion_sigma_dps, 0.0, 0.5);
    d.number("dispersion_fraction", y.dispersion_fraction, 0.0, 0.5);
    d.number("staging_jitter_s", y.staging_jitter_s, 0.0, 10.0);
    d.finish();
  }
  t.finish();
}

}  // namespace bins::config
