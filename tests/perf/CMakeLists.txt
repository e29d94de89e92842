if(BINS_BUILD_BENCHMARKS_ENABLED)
  add_executable(bins_bench_loop bench_loop.cpp $<TARGET_OBJECTS:bins_alloc_hook>)
  target_link_libraries(bins_bench_loop PRIVATE bins_sim_mc benchmark::benchmark)
  # Smoke run in the suite (figures for the README come from a full run).
  add_test(NAME perf.bench_loop_smoke COMMAND bins_bench_loop --benchmark_filter=BM_Tick
           --benchmark_min_time=0.01)
  set_tests_properties(perf.bench_loop_smoke PROPERTIES LABELS "perf")
endif()

# --- Cost of a tick --------------------------------------------------
# The same in-memory CAN tick (tick_rig.hpp) counted by callgrind
# (deterministic) and timed by Google Benchmark. The design goal is 3000
# instructions for the flight filter's tick, and it is the regression
# ceiling: the tick meets it (measured 2969: 1491 filter step, 1478 the rest;
# GCC 12, host preset), so CI fails on any tick over the goal (1 % of room for
# a compiler update's reshuffling; Clang 14 counted about 3 % more when last
# measured, before these figures: a Clang host tree would likely fail it).
add_executable(bins_tick_cost_driver tick_cost_driver.cpp)
target_link_libraries(bins_tick_cost_driver PRIVATE bins_executive bins_filter_bank bins_protocol
  bins_sim_can bins_sim_hal bins_sim_rig bins_visibility bins_fw_options)
# The host's valgrind counts host instructions: host build only (a cross
# tree's driver is an ARM binary the host valgrind cannot run).
if(NOT CMAKE_CROSSCOMPILING)
  find_program(BINS_VALGRIND valgrind REQUIRED)
  # The table also goes to tick_cost/report.md (toolchain/make-results.py reads it).
  add_test(NAME perf.tick_cost_callgrind
    COMMAND bash -c "set -o pipefail; mkdir -p \"$1\" && /usr/bin/python3 \"$0\" --driver \"$2\" --valgrind \"$3\" --out \"$1\" --budget-flight 3000 --ceiling-flight 3000 | tee \"$1/report.md\""
            ${CMAKE_CURRENT_SOURCE_DIR}/tick_cost.py ${CMAKE_CURRENT_BINARY_DIR}/tick_cost
            $<TARGET_FILE:bins_tick_cost_driver> ${BINS_VALGRIND})
  set_tests_properties(perf.tick_cost_callgrind PROPERTIES LABELS "perf" TIMEOUT 300)
endif()
if(BINS_BUILD_BENCHMARKS_ENABLED)
  add_executable(bins_bench_tick bench_tick.cpp)
  target_link_libraries(bins_bench_tick PRIVATE bins_executive bins_filter_bank bins_protocol
    bins_sim_can bins_sim_hal bins_sim_rig bins_visibility bins_fw_options benchmark::benchmark)
  add_test(NAME perf.bench_tick_smoke COMMAND bins_bench_tick --benchmark_min_time=0.01)
  set_tests_properties(perf.bench_tick_smoke PROPERTIES LABELS "perf")
endif()

# --- Stack and footprint -------------------------------------------------
add_executable(bins_stack_hwm stack_hwm.cpp)
target_link_libraries(bins_stack_hwm PRIVATE bins_executive bins_filter_bank bins_protocol
  bins_sim_can bins_sim_hal bins_sim_rig bins_visibility bins_fw_options pthread)
# Needs the aarch64 tree the host suite builds (tests/system/cross fixture).
if(NOT CMAKE_CROSSCOMPILING AND TARGET bins-fw AND TARGET bins-gyro-sim
   AND "aarch64-linux-gnu" IN_LIST BINS_CROSS_TARGETS)
  # The report also goes to footprint.md (toolchain/make-results.py reads it).
  add_test(NAME perf.footprint_report
    COMMAND bash -c "set -o pipefail; /usr/bin/python3 \"$0\" --host \"$1\" --cross \"aarch64-linux-gnu=$1/cross/aarch64-linux-gnu\" --stack-limit 32768 | tee \"$2\""
            ${CMAKE_CURRENT_SOURCE_DIR}/footprint_report.py ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/footprint.md)
  set_tests_properties(perf.footprint_report PROPERTIES LABELS "perf;cross-build"
    FIXTURES_REQUIRED cross_aarch64-linux-gnu TIMEOUT 120)
endif()
