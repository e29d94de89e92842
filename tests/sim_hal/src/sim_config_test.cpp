// [sim.dynamics], the in-run [sim.error_model] keys and preset, and the
// Allan-derived [filter.flight] keys: loaded, range-checked with file:line:col,
// unknown keys rejected, and the shipped default.toml documents them.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "bins/config/config_loader.hpp"

namespace bins {
namespace {

ConfigResult load(const std::string& text, Params& p) { return load_config_string(text, "t.toml", p); }

void expect_error(const std::string& text, const std::string& key, const std::string& what) {
  Params p;
  p.sim.error_model.noise_sigma_dps = 0.123;  // sentinel: a failed load leaves the output alone
  const ConfigResult r = load(text, p);
  ASSERT_FALSE(r.ok) << text;
  EXPECT_NE(r.error.find(key), std::string::npos) << r.error;
  EXPECT_NE(r.error.find(what), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("t.toml:"), std::string::npos) << r.error;
  EXPECT_EQ(p.sim.error_model.noise_sigma_dps, 0.123);
}

TEST(SimConfig, DynamicsModelsAndKeys) {
  for (std::size_t i = 0; i < kDynamicsModelNames.size(); ++i) {
    Params p;
    const std::string name(kDynamicsModelNames[i]);
    ASSERT_TRUE(load("[sim.dynamics]\nmodel = \"" + name + "\"\n", p).ok) << name;
    EXPECT_EQ(static_cast<std::size_t>(p.sim.dynamics.model), i);
    EXPECT_STREQ(to_string(p.sim.dynamics.model), name.c_str());
  }
  Params p;
  ASSERT_TRUE(load("[sim.dynamics]\nmodel = \"dispersed\"\ndispersion_sigma_dps = 0.5\n"
                   "dispersion_fraction = 0.1\nstaging_jitter_s = 0\n",
                   p)
                  .ok);
  EXPECT_EQ(p.sim.dynamics.dispersion_sigma_dps, 0.5);
  EXPECT_EQ(p.sim.dynamics.dispersion_fraction, 0.1);
  EXPECT_EQ(p.sim.dynamics.staging_jitter_s, 0.0);
  EXPECT_EQ(Params{}.sim.dynamics.model, DynamicsModel::kPaper) << "paper is the default";
}

TEST(SimConfig, DynamicsErrors) {
  expect_error("[sim.dynamics]\nmodel = \"wobble\"\n", "sim.dynamics.model", "is not one of");
  expect_error("[sim.dynamics]\ndispersion_sigma_dps = 0.6\n", "sim.dynamics.dispersion_sigma_dps", "out of range");
  expect_error("[sim.dynamics]\nstaging_jitter_s = -1\n", "sim.dynamics.staging_jitter_s", "out of range");
  expect_error("[sim.dynamics]\nmodle = \"paper\"\n", "sim.dynamics.modle", "unknown key");
  expect_error("[sim]\ndynamics = \"paper\"\n", "sim.dynamics", "must be a table");
}

TEST(SimConfig, ErrorModelPresetThenOverrides) {
  Params p;
  ASSERT_TRUE(load("[sim.error_model]\npreset = \"adis16350\"\nquantisation_lsb_dps = 0.01\n", p).ok);
  const SimErrorModelParams a = SimErrorModelParams::adis16350();
  EXPECT_EQ(p.sim.error_model.bias_instability_dps, a.bias_instability_dps);
  EXPECT_EQ(p.sim.error_model.turn_on_bias_sigma_dps, a.turn_on_bias_sigma_dps);
  EXPECT_EQ(p.sim.error_model.random_drift_deg_per_sqrt_h, 0.0);
  EXPECT_EQ(p.sim.error_model.quantisation_lsb_dps, 0.01) << "a key after the preset overrides it";
  // Key order in the file does not matter: the preset is the base.
  Params q;
  ASSERT_TRUE(load("[sim.error_model]\nquantisation_lsb_dps = 0.01\npreset = \"adis16350\"\n", q).ok);
  EXPECT_EQ(q.sim.error_model.quantisation_lsb_dps, 0.01);
  Params r;
  ASSERT_TRUE(load("[sim.error_model]\npreset = \"paper\"\n", r).ok);
  EXPECT_EQ(r.sim.error_model.bias_sigma_dps, 0.015);
  EXPECT_EQ(r.sim.error_model.bias_instability_dps, 0.0);
}

TEST(SimConfig, InRunKeysAndTheirRanges) {
  Params p;
  ASSERT_TRUE(load("[sim.error_model]\nturn_on_bias_sigma_dps = 0.3\nbias_instability_dps = 0.01\n"
                   "bias_instability_tau_min_s = 10\nbias_instability_tau_max_s = 1e5\n"
                   "bias_gm_sigma_dps = 0.02\nbias_gm_tau_s = 50\nbias_rw_dps_per_sqrt_s = 1e-4\n"
                   "quantisation_lsb_dps = 0.07326\n",
                   p)
                  .ok);
  const SimErrorModelParams& e = p.sim.error_model;
  EXPECT_EQ(e.turn_on_bias_sigma_dps, 0.3);
  EXPECT_EQ(e.bias_instability_tau_max_s, 1e5);
  EXPECT_EQ(e.bias_gm_tau_s, 50.0);
  EXPECT_EQ(e.quantisation_lsb_dps, 0.07326);
  expect_error("[sim.error_model]\npreset = \"mpu6000\"\n", "sim.error_model.preset", "is not one of");
  expect_error("[sim.error_model]\nbias_instability_tau_min_s = 10\nbias_instability_tau_max_s = 100\n",
               "sim.error_model.bias_instability_tau_max_s", "2 to 8 decades");
  expect_error("[sim.error_model]\nbias_gm_tau_s = 0\n", "sim.error_model.bias_gm_tau_s", "out of range");
  expect_error("[sim.error_model]\nbias_rw_dps_per_sqrt_s = -1e-4\n", "sim.error_model.bias_rw_dps_per_sqrt_s",
               "out of range");
  expect_error("[sim.error_model]\nquantisation_lsb_dps = \"0.07\"\n", "sim.error_model.quantisation_lsb_dps",
               "must be a number");
}

TEST(SimConfig, FlightFilterAllanKeys) {
  Params p;
  EXPECT_EQ(p.filter.flight.bias_gm_sigma_dps, 0.04);  // the default sensor (ADIS16350 class)
  EXPECT_EQ(p.filter.flight.bias_rw_dps_per_sqrt_s, 5e-4);
  ASSERT_TRUE(
      load("[filter.flight]\nbias_gm_sigma_dps = 0.024\nbias_gm_tau_s = 73\nbias_rw_dps_per_sqrt_s = 5e-4\n", p).ok);
  EXPECT_EQ(p.filter.flight.bias_gm_sigma_dps, 0.024);
  EXPECT_EQ(p.filter.flight.bias_gm_tau_s, 73.0);
  EXPECT_EQ(p.filter.flight.bias_rw_dps_per_sqrt_s, 5e-4);
  expect_error("[filter.flight]\nbias_gm_sigma_dps = 11\n", "filter.flight.bias_gm_sigma_dps", "out of range");
  expect_error("[filter.flight]\nbias_gm_tau_s = 0\n", "filter.flight.bias_gm_tau_s", "out of range");
  expect_error("[filter.flight]\nbias_rw_dps_per_sqrt_s = 2\n", "filter.flight.bias_rw_dps_per_sqrt_s", "out of range");
}

TEST(SimConfig, ShippedDefaultsDocumentEveryNewKeyWithItsDefault) {
  std::ifstream f(BINS_DEFAULT_CONFIG);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  for (const char* key :
       {"[sim.dynamics]", "model = \"paper\"", "dispersion_sigma_dps", "staging_jitter_s", "preset = \"paper\"",
        "turn_on_bias_sigma_dps", "bias_instability_dps", "bias_instability_tau_min_s", "bias_instability_tau_max_s",
        "quantisation_lsb_dps", "bias_gm_sigma_dps", "bias_gm_tau_s", "bias_rw_dps_per_sqrt_s"}) {
    EXPECT_NE(text.find(key), std::string::npos) << key;
  }
  Params p, d;
  ASSERT_TRUE(load_config_file(BINS_DEFAULT_CONFIG, p).ok);
  EXPECT_EQ(p.sim.dynamics.model, d.sim.dynamics.model);
  EXPECT_EQ(p.sim.dynamics.dispersion_sigma_dps, d.sim.dynamics.dispersion_sigma_dps);
  EXPECT_EQ(p.sim.error_model.bias_instability_tau_max_s, d.sim.error_model.bias_instability_tau_max_s);
  EXPECT_EQ(p.sim.error_model.bias_gm_tau_s, d.sim.error_model.bias_gm_tau_s);
  EXPECT_EQ(p.filter.flight.bias_gm_tau_s, d.filter.flight.bias_gm_tau_s);
}

}  // namespace
}  // namespace bins
