# bins-fw as a program: a bad config stops it with a message and a non-zero exit.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fw_bad.toml "[can]\ngyro_id = 4096\n")
add_test(NAME app.bins_fw_bad_config COMMAND bins-fw --config ${CMAKE_CURRENT_BINARY_DIR}/fw_bad.toml)
set_tests_properties(app.bins_fw_bad_config PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME app.bins_fw_bad_config_message COMMAND bins-fw --config ${CMAKE_CURRENT_BINARY_DIR}/fw_bad.toml)
set_tests_properties(app.bins_fw_bad_config_message PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "can.gyro_id.*out of range")

# The flight binary contains no simulation code (no bins::sim symbol at all).
add_test(NAME app.bins_fw_has_no_sim_code COMMAND sh -c
  "n=$(nm -C '$<TARGET_FILE:bins-fw>' | grep -c 'bins::sim::'); echo \"bins::sim symbols in bins-fw: $n\"; test \"$n\" -eq 0")
set_tests_properties(app.bins_fw_has_no_sim_code PROPERTIES LABELS unit)

# The programs' command-line facade over CLI11 (firmware/app/cli).
add_executable(bins_cli_test cli/cli_test.cpp)
target_link_libraries(bins_cli_test PRIVATE bins_cli bins_test_main)
gtest_discover_tests(bins_cli_test PROPERTIES LABELS unit)
