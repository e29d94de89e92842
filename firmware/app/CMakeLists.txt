# The firmware programs' composition (fw_app: shared with bins-sitl in
# sim_hal/app) and bins-fw, the flight program: Linux backends only.
add_library(bins_fw_app STATIC fw_app.cpp)
target_include_directories(bins_fw_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_fw_app PUBLIC bins_fw_options PRIVATE bins_executive bins_filter_bank bins_protocol
  bins_visibility bins_strict)

add_executable(bins-fw bins_fw_main.cpp)
target_link_libraries(bins-fw PRIVATE bins_fw_app bins_config bins_hal_linux_can bins_hal_linux_restart bins_sd_notify bins_cli
  bins_warnings)
if(TARGET bins_hal_linux_gpio)
  target_link_libraries(bins-fw PRIVATE bins_hal_linux_gpio)
  target_compile_definitions(bins-fw PRIVATE BINS_HAVE_GPIOD=1)
endif()
