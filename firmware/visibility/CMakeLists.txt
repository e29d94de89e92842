# Ground-station visibility: TLE parsing, SGP4/SDP4, frames, constellations,
# schedule (fast and scan), flag source. HAL-free, no heap after init.
add_library(bins_visibility STATIC
  tle.cpp sgp4.cpp frames.cpp constellation.cpp schedule.cpp flag_source.cpp)
target_link_libraries(bins_visibility PUBLIC bins_fw_options PRIVATE bins_fw_flight_path)

add_executable(bins-visibility tools/bins_visibility.cpp tools/timeline_plot.cpp)
target_link_libraries(bins-visibility PRIVATE bins_visibility bins_config bins_fw_options bins_cli)

# Config section loader (init only). The lead links it into bins_config and
# calls load_visibility_section() from load_module_sections().
add_library(bins_visibility_config STATIC load_visibility.cpp)
target_link_libraries(bins_visibility_config PUBLIC bins_visibility bins_fw_options bins_config
  PRIVATE bins_fw_flight_path)
