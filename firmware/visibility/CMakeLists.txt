# Ground-station visibility: TLE parsing, SGP4/SDP4, frames, constellations,
# schedule (fast and scan), flag source. HAL-free, no heap after init.
add_library(bins_visibility STATIC
  tle.cpp sgp4.cpp)
target_link_libraries(bins_visibility PUBLIC bins_fw_options PRIVATE bins_fw_flight_path)
