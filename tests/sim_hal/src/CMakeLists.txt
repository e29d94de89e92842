add_executable(bins_sim_test replay_csv_test.cpp gyro_model_test.cpp paper_bit_identity_test.cpp
  vehicle_dynamics_test.cpp bias_model_test.cpp)
target_link_libraries(bins_sim_test PRIVATE bins_sim_hal bins_test_main)
gtest_discover_tests(bins_sim_test DISCOVERY_MODE PRE_TEST)

# Config keys of the sim models (the loader is firmware/config).
add_executable(bins_sim_config_test sim_config_test.cpp)
target_compile_definitions(bins_sim_config_test PRIVATE
  BINS_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/firmware/config/default.toml")
target_link_libraries(bins_sim_config_test PRIVATE bins_config bins_test_main)
gtest_discover_tests(bins_sim_config_test DISCOVERY_MODE PRE_TEST)


# Exact replay of a recorded flight with faults, a slip and an overrun (sim time, ~1 s).
add_executable(bins_replay_test replay_candump_test.cpp)
target_link_libraries(bins_replay_test PRIVATE bins_sim_replay bins_test_main)
gtest_discover_tests(bins_replay_test PROPERTIES LABELS unit)

# bins-allan's analysis (host only: a few seconds natively, minutes under qemu;
# the sim model's platform independence is checked by bins_sim_test).
if(NOT CMAKE_CROSSCOMPILING AND TARGET bins-allan)
  add_executable(bins_allan_test allan_test.cpp)
  target_include_directories(bins_allan_test PRIVATE ${PROJECT_SOURCE_DIR}/sim_hal/app)
  target_link_libraries(bins_allan_test PRIVATE bins_allan bins_candump bins_test_main)
  gtest_discover_tests(bins_allan_test DISCOVERY_MODE PRE_TEST)
  find_program(BASH bash REQUIRED)
  add_test(NAME apps.allan_cli
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/allan_cli_test.sh $<TARGET_FILE_DIR:bins-allan>
            ${CMAKE_CURRENT_BINARY_DIR}/allan_cli)
  set_tests_properties(apps.allan_cli PROPERTIES LABELS "unit;apps" TIMEOUT 120)
endif()

# Developer tool (no test runs it): the figures of sim_hal/README.md.
if(NOT CMAKE_CROSSCOMPILING AND NOT BINS_SANITIZE)
  add_executable(bins-truth-stats truth_stats_main.cpp)
  target_link_libraries(bins-truth-stats PRIVATE bins_sim_hal bins_cli)
endif()
