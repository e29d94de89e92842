add_library(bins_sim_mc STATIC monte_carlo.cpp sim_report.cpp)
target_include_directories(bins_sim_mc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_sim_mc PUBLIC bins_sim_rig bins_warnings)

add_executable(bins-sim bins_sim.cpp $<TARGET_OBJECTS:bins_alloc_hook>)
target_link_libraries(bins-sim PRIVATE bins_sim_mc bins_config bins_cli bins_warnings)

add_executable(bins-replay bins_replay.cpp $<TARGET_OBJECTS:bins_alloc_hook>)
target_link_libraries(bins-replay PRIVATE bins_sim_mc bins_sim_replay bins_config bins_candump bins_cli bins_warnings)

# Static-log analysis: lives beside bins-replay because it reads the same
# inputs (replay_log.hpp: the CSV reader and the candump decoder) and its
# bootstrap simulates logs through the sim's own error model.
add_executable(bins-allan bins_allan.cpp)
target_link_libraries(bins-allan PRIVATE bins_allan bins_config bins_candump bins_cli bins_warnings)

# bins-gyro-sim: the simulated sensor on a real CAN interface (SocketCAN).
if(BINS_BUILD_LINUX_HAL)
  add_executable(bins-gyro-sim bins_gyro_sim.cpp)
  target_link_libraries(bins-gyro-sim PRIVATE bins_sim_hal bins_config bins_protocol bins_hal_linux_can
    bins_cli bins_warnings)
endif()

# bins-sitl: the firmware composition of bins-fw on the sim bus, real clock.
if(TARGET bins_fw_app)
  add_executable(bins-sitl bins_sitl.cpp)
  target_link_libraries(bins-sitl PRIVATE bins_fw_app bins_sim_rig bins_config bins_hal_linux_can bins_cli
    bins_warnings)
endif()
