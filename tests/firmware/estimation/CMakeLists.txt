# Estimation: unit tests (gtest, FP traps) and the per-step benchmark and
# instruction counter. The paper's interpretations table is regenerated through
# bins-sim by interpretations.py (the one Monte-Carlo harness, sim_hal/app).
add_executable(bins_estimation_test paper_filter_test.cpp flight_filter_test.cpp)
target_link_libraries(bins_estimation_test PRIVATE bins_estimation bins_test_main)
gtest_discover_tests(bins_estimation_test DISCOVERY_TIMEOUT 30)

if(BINS_BUILD_BENCHMARKS_ENABLED)
  add_executable(bins_bench_filters bench_filters.cpp)
  target_link_libraries(bins_bench_filters PRIVATE bins_estimation benchmark::benchmark bins_warnings)
endif()

# Instruction counts per step under callgrind (count_instructions.sh).
if(NOT CMAKE_CROSSCOMPILING AND NOT BINS_SANITIZE)
  add_executable(bins-est-step-count step_count_main.cpp)
  target_link_libraries(bins-est-step-count PRIVATE bins_estimation)
endif()

# The acceptance matrix's hindsight oracle (oracle.hpp): bins-oracle, run by
# tests/sim_hal/app/acceptance.py beside bins-sim on the same seeds (host
# only, like the matrix: a cross tree does not build what it never runs).
if(BINS_BUILD_SIM AND NOT CMAKE_CROSSCOMPILING)
  add_library(bins_oracle STATIC oracle.cpp)
  target_include_directories(bins_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bins_oracle PUBLIC bins_sim_mc bins_warnings)
  add_executable(bins-oracle oracle_main.cpp $<TARGET_OBJECTS:bins_alloc_hook>)
  target_link_libraries(bins-oracle PRIVATE bins_oracle bins_config bins_cli bins_warnings)
endif()
