#include "load_sections.hpp"

#include "bins/protocol/can_params.hpp"
#include "bins/visibility/flag_source.hpp"

namespace bins::config {

// Later modules (protocol/CAN, GPIO, visibility) add their section loaders here.
void load_module_sections(TableReader& root, Params& p) {
  load_can_section(root, p.can);                            // [can]: firmware/protocol/can_config.cpp
  load_runtime_section(root, p.runtime);                    // [runtime]: same file
  visibility::load_visibility_section(root, p.visibility);  // [visibility]: firmware/visibility
  hal_linux::load_gpio_section(root, p.gpio);               // [gpio]: load_gpio.cpp
}

}  // namespace bins::config
