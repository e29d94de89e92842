// toml++ compiled once. Debian 12's libtomlplusplus-dev is used header-only
// (TOML_HEADER_ONLY=1) in every file that includes it unless one translation
// unit carries the implementation; that costs 3-4 CPU-seconds per including
// file per build tree. Here is that unit, with the project's flags and
// TOML_EXCEPTIONS=0 (the Debian shared library is built with exceptions and
// without the sanitizers of the fuzz tree, so it is not used).
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
