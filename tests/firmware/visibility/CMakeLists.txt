set(BINS_SGP4_DATA_DIR "/usr/lib/python3/dist-packages/sgp4" CACHE PATH
    "Directory holding Vallado's SGP4-VER.TLE and tcppver.out (Debian python3-sgp4)")

add_executable(bins_visibility_test
  tle_test.cpp sgp4_vallado_test.cpp schedule_test.cpp)
target_link_libraries(bins_visibility_test PRIVATE bins_visibility bins_test_main bins_warnings)
target_compile_definitions(bins_visibility_test PRIVATE
  BINS_SGP4_DATA_DIR="${BINS_SGP4_DATA_DIR}")
# Under qemu-user the multi-day fast-vs-scan comparisons take minutes per
# case, and the sanitized tree runs them for memory errors and UB, not for
# accuracy: a tenth of each span (> 6 h) there, full spans in the host tree.
set(BINS_CROSS_SPAN_SCALE 0.1 CACHE STRING
  "Fraction of the visibility test spans run under qemu-user and in the sanitized tree")
if(CMAKE_CROSSCOMPILING OR BINS_SANITIZE)
  target_compile_definitions(bins_visibility_test PRIVATE BINS_TEST_SPAN_SCALE=${BINS_CROSS_SPAN_SCALE})
endif()
# Its schedule cases are the slowest under qemu-user: four shards in cross trees.
set(BINS_CROSS_SHARDS_bins_visibility_test 4)
gtest_discover_tests(bins_visibility_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Flag source and its config section (own binary: it replaces operator new
# to prove the loop path allocation-free).
add_executable(bins_visibility_flags_test flag_source_test.cpp)
target_link_libraries(bins_visibility_flags_test PRIVATE bins_visibility_config bins_test_main bins_tomlpp bins_warnings)
# The replaced global operator new/delete pair (malloc/free) trips GCC 12.
target_compile_options(bins_visibility_flags_test PRIVATE -Wno-mismatched-new-delete)
if(CMAKE_CROSSCOMPILING OR BINS_SANITIZE)
  target_compile_definitions(bins_visibility_flags_test PRIVATE BINS_TEST_SPAN_SCALE=${BINS_CROSS_SPAN_SCALE})
endif()
gtest_discover_tests(bins_visibility_flags_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# CLI-level checks run the host build's bins-visibility (the cross unit
# suites cover the same library code through the gtests above under qemu-user).
if(NOT CMAKE_CROSSCOMPILING)
# Independent implementation: Skyfield (Debian python3-skyfield), via the CLI.
add_test(NAME visibility_vs_skyfield
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/skyfield_check.py
          --cli $<TARGET_FILE:bins-visibility> --workdir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(visibility_vs_skyfield PROPERTIES LABELS unit TIMEOUT 300)

# CLI: bad input gives a clear message and a non-zero exit.
add_test(NAME visibility_cli_bad_input
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:bins-visibility> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(visibility_cli_bad_input PROPERTIES LABELS unit)

# CLI on the shipped config (firmware/config/default.toml): mapped-pairs table and the gnuplot timeline.
add_test(NAME visibility_cli_config_png
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_config_png.sh $<TARGET_FILE:bins-visibility> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(visibility_cli_config_png PROPERTIES LABELS unit)

# The firmware starts on the shipped config as it is (the [visibility]
# example, its TLE file found beside the config) and reports the flags it
# publishes: bins-sitl, bins-fw's composition on the sim bus (this host has no
# CAN; bins-fw itself publishes them on vcan: vcan.visibility_tle_update).
if(TARGET bins-sitl)
  add_test(NAME visibility_shipped_config_publishes_flags COMMAND sh -c
    "${BINS_TEST_EMULATOR} '$<TARGET_FILE:bins-sitl>' --config '${PROJECT_SOURCE_DIR}/firmware/config/default.toml' --once 25 2>&1 && echo EXIT_OK")
  set_tests_properties(visibility_shipped_config_publishes_flags PROPERTIES LABELS unit
    PASS_REGULAR_EXPRESSION "final ticks=25 .* visibility=0x[0-9a-f]+.*EXIT_OK"
    FAIL_REGULAR_EXPRESSION "entry rejected|not loaded")
endif()
endif()

if(BINS_BUILD_BENCHMARKS_ENABLED)
  add_executable(bench_visibility bench_visibility.cpp)
  target_link_libraries(bench_visibility PRIVATE bins_visibility benchmark::benchmark bins_warnings)
endif()

# The firmware is built without RTTI; UBSan's vptr check would need typeinfo.
if(BINS_SANITIZE)
  target_compile_options(bins_visibility_flags_test PRIVATE -fno-sanitize=vptr)
endif()
