# Rate filters (paper, flight, flight-agnostic). Flight path: no heap after
# configure(), no exceptions, no RTTI.
add_library(bins_estimation STATIC paper_filter.cpp flight_filter.cpp)
target_link_libraries(bins_estimation PUBLIC bins_fw_options PRIVATE bins_fw_flight_path)
