# Config loading runs once at init (allocates; never on the flight path).
add_library(bins_config STATIC
  table_reader.cpp config_loader.cpp load_core.cpp load_modules.cpp load_gpio.cpp)
target_link_libraries(bins_config PUBLIC bins_fw_options PRIVATE bins_tomlpp bins_fw_flight_path)
# [can] lives with the protocol module (static-library cycle, resolved by CMake).
target_link_libraries(bins_config PUBLIC bins_protocol_config bins_visibility_config)
