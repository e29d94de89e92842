add_library(bins_executive STATIC executive.cpp executive_restart.cpp restart_record.cpp)
target_link_libraries(bins_executive PUBLIC bins_fw_options PRIVATE bins_fw_flight_path)
# The tick driver runs every period: -O3 as the estimation library
# (measured: tests/perf/tick_cost.py, -57 instructions a tick).
target_compile_options(bins_executive PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)

# Init-time wiring of the filters (allocates once, at start-up).
add_library(bins_filter_bank STATIC filter_bank.cpp)
target_link_libraries(bins_filter_bank PUBLIC bins_fw_options bins_estimation)
