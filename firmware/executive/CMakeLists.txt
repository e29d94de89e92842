add_library(bins_executive STATIC executive.cpp)
target_link_libraries(bins_executive PUBLIC bins_fw_options PRIVATE bins_fw_flight_path)

# Init-time wiring of the filters (allocates once, at start-up).
add_library(bins_filter_bank STATIC filter_bank.cpp)
target_link_libraries(bins_filter_bank PUBLIC bins_fw_options bins_estimation)
