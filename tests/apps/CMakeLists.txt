find_program(BASH bash REQUIRED)
add_test(NAME apps.sim_cli
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh
          $<TARGET_FILE_DIR:bins-sim> ${CMAKE_CURRENT_BINARY_DIR}/sim_cli
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(apps.sim_cli PROPERTIES LABELS "apps" TIMEOUT 300)

# Issue-2 acceptance: 200 Monte-Carlo runs per filter against the paper's
# bands and the flight-filter targets (about a minute on 2 cores; host only,
# under qemu-user it would take many minutes).
if(NOT CMAKE_CROSSCOMPILING)
add_test(NAME apps.acceptance_200_runs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/acceptance.py
          $<TARGET_FILE:bins-sim> ${CMAKE_CURRENT_BINARY_DIR}/acceptance 200)
set_tests_properties(apps.acceptance_200_runs PROPERTIES LABELS "apps;acceptance" TIMEOUT 900)
endif()
