# Command-line parsing of every program: CLI11 compiled once (cli.hpp says why).
# Start-up code, with exceptions: not linked into the flight-path libraries.
add_library(bins_cli STATIC cli.cpp)
target_include_directories(bins_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_cli PRIVATE bins_cli11 bins_warnings)
