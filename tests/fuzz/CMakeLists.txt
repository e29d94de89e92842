# Fuzzers (libFuzzer, clang) and the unit suite under ASan+UBSan.
#
# One sanitized clang tree (<build>/sanitize, configured from the host suite by
# the fixture test sanitize.build, like the cross builds in tests/system/cross):
# -DBINS_SANITIZE=ON (ASan+UBSan, -fno-sanitize-recover=all) plus
# -fsanitize=fuzzer-no-link everywhere and -DBINS_FUZZ=ON, which defines the
# fuzz_* targets below (linked with -fsanitize=fuzzer). The host suite then
#  - runs that tree's unit suite (sanitize.unit_suite), and
#  - runs each fuzzer for BINS_FUZZ_SECONDS on a scratch copy of its seed
#    corpus (tests/fuzz/corpus/<name>); a crash, leak, UB report or timeout
#    fails the test and leaves the reproducer in <build>/tests/fuzz/<name>/.
# Warnings policy is enforced by the gcc builds; clang flags more conversions
# (e.g. NAN is a float constant), so here those stay warnings, not errors.
option(BINS_FUZZ "Define the libFuzzer targets (needs clang; set by sanitize.build)" OFF)
set(BINS_FUZZERS can_frames candump csv config tle)

# What the fuzzers found, as unit cases in every build.
add_executable(bins_fuzz_regressions fuzz_regressions_test.cpp)
target_link_libraries(bins_fuzz_regressions PRIVATE bins_test_main bins_config bins_candump)
gtest_discover_tests(bins_fuzz_regressions TEST_PREFIX "fuzz." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

if(BINS_FUZZ)
  # toml++ as in the product builds (RelWithDebInfo: NDEBUG), so its internal
  # debug assertions -- several reachable from malformed TOML in 3.3, e.g.
  # "[+a]" (upstream #301) and "S = [}" -- do not stop the fuzzer at known
  # upstream asserts; its UB (TOML_UNREACHABLE) is still caught by UBSan.
  target_compile_definitions(bins_tomlpp PUBLIC NDEBUG)
  set(_libs_can_frames bins_protocol)
  set(_libs_candump bins_candump)
  set(_libs_csv bins_sim_hal)
  set(_libs_config bins_config bins_visibility_config)
  set(_libs_tle bins_visibility)
  set(_all "")
  foreach(f IN LISTS BINS_FUZZERS)
    add_executable(fuzz_${f} fuzz_${f}.cpp)
    target_link_libraries(fuzz_${f} PRIVATE ${_libs_${f}} bins_warnings)
    target_link_options(fuzz_${f} PRIVATE -fsanitize=fuzzer)
    list(APPEND _all fuzz_${f})
  endforeach()
  add_custom_target(bins_fuzzers DEPENDS ${_all})
elseif(NOT CMAKE_CROSSCOMPILING AND NOT BINS_SANITIZE)
  find_program(BINS_CLANG clang REQUIRED)
  find_program(BINS_CLANGXX clang++ REQUIRED)
  set(BINS_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzzer runs in the suite")
  set(BINS_SANITIZED_TESTS bins_core_test bins_config_test bins_estimation_test
    bins_executive_test bins_phase_lock_test bins_tick_driver_test bins_restart_test bins_restart_record_test
    bins_file_restart_store_test bins_protocol_test bins_visibility_test bins_visibility_flags_test
    bins_posix_clock_test bins_rx_time_anchor_test bins_sd_notify_test bins_gpio_test
    bins_sim_test bins_sim_config_test bins_replay_test bins_bench_test bins_allan_test
    bins_fuzz_regressions)
  string(JOIN " " _sanitized_targets ${BINS_SANITIZED_TESTS})
  set(_dir ${CMAKE_BINARY_DIR}/sanitize)
  add_test(NAME sanitize.build COMMAND sh -c
    "cmake -S '${PROJECT_SOURCE_DIR}' -B '${_dir}' -G Ninja -DCMAKE_C_COMPILER='${BINS_CLANG}' -DCMAKE_CXX_COMPILER='${BINS_CLANGXX}' -DCMAKE_BUILD_TYPE=Sanitize '-DCMAKE_CXX_FLAGS_SANITIZE=-O1' '-DCMAKE_C_FLAGS_SANITIZE=-O1' '-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link -Wno-error=conversion -Wno-error=double-promotion' -DBINS_SANITIZE=ON -DBINS_FUZZ=ON -DBINS_BUILD_BENCHMARKS=OFF -DBINS_INSTALL_DEPLOY=OFF >'${_dir}.configure.log' 2>&1 || { cat '${_dir}.configure.log'; exit 1; }; cmake --build '${_dir}' -j ${BINS_CROSS_JOBS} --target bins_fuzzers ${_sanitized_targets}")
  set_tests_properties(sanitize.build PROPERTIES LABELS "cross-build;sanitize"
    FIXTURES_SETUP bins_sanitize TIMEOUT 1800 PROCESSORS ${BINS_CROSS_JOBS} COST 80000)
  # The unit suite of the sanitized tree: every gtest binary but the vcan one
  # (SocketCAN needs UML: tests/system/vcan), the host's machine check and the
  # allocation-hook ones (ASan owns malloc; they run in the gcc trees). The
  # programs (bins-sim, bins-replay, ...) are not built there: their logic is
  # in the libraries these binaries test; the apps' own CLI tests run in the
  # host tree. Callgrind, UML, VM and cross legs run in the host suite only.
  add_test(NAME sanitize.unit_suite COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_sanitized_units.sh
    ${_dir}/bin ${BINS_SANITIZED_TESTS})
  set_tests_properties(sanitize.unit_suite PROPERTIES LABELS "cross-build;sanitize"
    FIXTURES_REQUIRED bins_sanitize TIMEOUT 1200)
  foreach(f IN LISTS BINS_FUZZERS)
    add_test(NAME fuzz.${f} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh
      ${_dir}/bin/fuzz_${f} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${f}
      ${CMAKE_CURRENT_BINARY_DIR}/${f} ${BINS_FUZZ_SECONDS})
    set_tests_properties(fuzz.${f} PROPERTIES LABELS "fuzz;cross-build"
      FIXTURES_REQUIRED bins_sanitize TIMEOUT 300)
  endforeach()
endif()
