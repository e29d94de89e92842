#include "load_sections.hpp"

namespace bins::config {

// Later modules (protocol/CAN, GPIO, visibility) add their section loaders here.
void load_module_sections(TableReader& root, Params& p) {
  (void)root;
  (void)p;
}

}  // namespace bins::config
