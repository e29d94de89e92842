# bins-bench: the HIL bench runner (issue 5). Runs on a bench PC against a
# real flight computer, or inside the emulated ARM64 flight computer.
# Bench-side code: allocates, uses exceptions (CLI11); never on the flight path.
add_library(bins_bench_core STATIC platform_jitter.cpp bench_scenario.cpp bench_judge.cpp bench_report.cpp)
target_include_directories(bins_bench_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_bench_core PUBLIC bins_fw_options PRIVATE bins_tomlpp)

add_executable(bins-bench bins_bench_main.cpp)
target_link_libraries(bins-bench PRIVATE bins_bench_core bins_cli11)
