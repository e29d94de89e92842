find_program(BASH bash REQUIRED)
add_test(NAME apps.sim_cli
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh
          $<TARGET_FILE_DIR:bins-sim> ${CMAKE_CURRENT_BINARY_DIR}/sim_cli)
set_tests_properties(apps.sim_cli PROPERTIES LABELS "apps" TIMEOUT 300)
