# Estimation: unit tests (gtest, FP traps), the Monte-Carlo harness used to
# measure the filters' interpretations (bins-est-mc), and the per-step benchmark.
add_library(bins_est_mc STATIC mc_harness.cpp)
target_include_directories(bins_est_mc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_est_mc PUBLIC bins_estimation bins_sim_hal bins_warnings)

add_executable(bins-est-mc est_mc_main.cpp)
target_link_libraries(bins-est-mc PRIVATE bins_est_mc bins_cli11)
