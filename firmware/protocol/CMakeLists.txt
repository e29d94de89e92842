# CAN protocol: codec (mirrors bins.dbc), HAL-free CAN adapters, candump log
# reader. Flight path: no heap, no exceptions.
add_library(bins_protocol STATIC codec.cpp can_gyro_input.cpp can_estimate_output.cpp)
target_link_libraries(bins_protocol PUBLIC bins_fw_options PRIVATE bins_fw_flight_path)
# Per-tick code (frame decode, five encodes, the hand-off): -O3 as the
# estimation library (measured: tests/perf/tick_cost.py, -69 instructions a tick).
target_compile_options(bins_protocol PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)

# [can] section loader (init only). bins_config calls load_can_section.
add_library(bins_protocol_config STATIC can_config.cpp)
target_link_libraries(bins_protocol_config PUBLIC bins_fw_options bins_config PRIVATE bins_fw_flight_path)

# Tools (bins-replay, tests) read candump -l logs through the same codec.
add_library(bins_candump STATIC candump_log.cpp)
target_link_libraries(bins_candump PUBLIC bins_protocol)

set(BINS_DBC_FILE ${CMAKE_CURRENT_SOURCE_DIR}/bins.dbc CACHE INTERNAL "bins CAN protocol DBC")
install(FILES bins.dbc DESTINATION share/bins)
