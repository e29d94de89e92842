find_program(BASH bash REQUIRED)
add_test(NAME apps.sim_cli
  COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.sh
          $<TARGET_FILE_DIR:bins-sim> ${CMAKE_CURRENT_BINARY_DIR}/sim_cli
          ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(apps.sim_cli PROPERTIES LABELS "unit;apps" TIMEOUT 300)

# The estimation acceptance matrix (acceptance.py): every truth profile with a
# realistic gyro, 60 runs per profile and filter beside the hindsight oracle
# (bins-oracle), and the paper's own case at the 200 runs its bands were matched
# at; the targets of the default configuration checked. About 115 CPU-seconds,
# ~70 s wall on 2 idle cores (the 200-run matrix of toolchain/run-main.sh:
# ~340 CPU-seconds). Host only: under qemu-user it would take an hour.
if(NOT CMAKE_CROSSCOMPILING AND TARGET bins-oracle)
add_test(NAME apps.acceptance_matrix
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/acceptance.py
          --sim $<TARGET_FILE:bins-sim> --oracle $<TARGET_FILE:bins-oracle>
          --work ${CMAKE_CURRENT_BINARY_DIR}/acceptance --runs 60 --jobs 2)
set_tests_properties(apps.acceptance_matrix PROPERTIES LABELS "apps;acceptance" TIMEOUT 1200)
endif()

if(TARGET bins-gyro-sim)
# bins-gyro-sim --faults: malformed one-shot specs are refused before any CAN
# access (host, no kernel CAN needed), each with a message naming the problem.
foreach(case "silence@10|expected silence@N\\+L" "crc@5+2|only silence takes a length"
             "bogus@3|unknown one-shot kind" "ooo:2|probability must be in" "crc@|expected KIND@N")
  string(REPLACE "|" ";" _c "${case}")
  list(GET _c 0 _spec)
  list(GET _c 1 _re)
  string(MAKE_C_IDENTIFIER "${_spec}" _id)
  # The usage error's exit code (2) is checked beside its message.
  add_test(NAME apps.gyro_sim_bad_faults_${_id} COMMAND sh -c
    "${BINS_TEST_EMULATOR} '$<TARGET_FILE:bins-gyro-sim>' --iface none0 --faults '${_spec}' 2>&1; echo EXIT=$?")
  set_tests_properties(apps.gyro_sim_bad_faults_${_id} PROPERTIES LABELS "unit;apps"
    PASS_REGULAR_EXPRESSION "${_re}.*EXIT=2")
endforeach()
endif()

# bins-sitl: the firmware on the sim bus in real time (no kernel CAN): --once N
# runs N ticks through the pad and lift-off (NAVIGATE needs accepted samples
# after the lift-off command); sample counts depend on the real clock (a loaded
# machine makes ticks late), so only the tick and publish counts are exact.
# The exit code is checked beside the output.
if(TARGET bins-sitl)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sitl.toml "[sim]\npad_s = 0.4\n")
  add_test(NAME apps.bins_sitl_once COMMAND sh -c
    "${BINS_TEST_EMULATOR} '$<TARGET_FILE:bins-sitl>' --config '${CMAKE_CURRENT_BINARY_DIR}/sitl.toml' --once 25 2>&1 && echo EXIT_OK")
  set_tests_properties(apps.bins_sitl_once PROPERTIES LABELS "unit;apps"
    PASS_REGULAR_EXPRESSION "final ticks=25 mode=NAVIGATE samples=[1-9][0-9]* accepted=[1-9][0-9]* .* commands=1 .*published=25 .*EXIT_OK")
endif()
