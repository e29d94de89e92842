# bins-fw (the firmware executable) and, when the sim is built,
# bins-gyro-sim (the simulated sensor on a real CAN interface; its source
# lives in sim_hal/app, it is defined here because it needs the Linux HAL).
add_executable(bins-fw bins_fw.cpp)
target_include_directories(bins-fw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins-fw PRIVATE bins_executive bins_filter_bank bins_config bins_protocol bins_visibility
  bins_hal_linux_can bins_sim_can bins_sim_hal bins_cli11 bins_warnings bins_sd_notify)
if(TARGET bins_hal_linux_gpio)
  target_link_libraries(bins-fw PRIVATE bins_hal_linux_gpio)
  target_compile_definitions(bins-fw PRIVATE BINS_HAVE_GPIOD=1)
endif()
install(TARGETS bins-fw RUNTIME DESTINATION bin)

if(BINS_BUILD_SIM)
  add_executable(bins-gyro-sim ${PROJECT_SOURCE_DIR}/sim_hal/app/bins_gyro_sim.cpp)
  target_link_libraries(bins-gyro-sim PRIVATE bins_sim_hal bins_config bins_protocol bins_hal_linux_can
    bins_cli11 bins_warnings)
  install(TARGETS bins-gyro-sim RUNTIME DESTINATION bin)
endif()
