#pragma once
// One loader per config section; each module owns its section's keys.
#include "bins/config/params.hpp"
#include "bins/config/table_reader.hpp"

namespace bins::config {

void load_filter_sections(TableReader& root, Params& p);    // [filter*], [calibration]
void load_program_section(TableReader& root, Params& p);    // [program]
void load_executive_section(TableReader& root, Params& p);  // [executive]
void load_sim_section(TableReader& root, Params& p);        // [sim], [sim.error_model]
// Sections added by later modules (CAN, GPIO, visibility); see load_modules.cpp.
void load_module_sections(TableReader& root, Params& p);

}  // namespace bins::config
