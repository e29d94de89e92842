# bins-bench: the HIL bench runner (issue 5). Runs on a bench PC against a
# real flight computer, or inside the emulated ARM64 flight computer.
add_library(bins_bench_lib STATIC platform_jitter.cpp)
target_include_directories(bins_bench_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_bench_lib PUBLIC bins_warnings)

add_executable(bins-bench bins_bench_main.cpp)
target_link_libraries(bins-bench PRIVATE bins_bench_lib bins_cli11)
