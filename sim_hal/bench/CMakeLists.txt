# bins-bench: the HIL bench runner. Runs on a bench PC against a
# real flight computer, or inside the emulated ARM64 flight computer.
# Bench-side code: allocates, uses exceptions (CLI11); never on the flight path.
pkg_check_modules(BINS_BENCH_GPIOD REQUIRED IMPORTED_TARGET libgpiod)

add_library(bins_bench_core STATIC platform_jitter.cpp bench_scenario.cpp bench_judge.cpp bench_report.cpp
  bench_debugfs.cpp bench_schedule.cpp)
target_include_directories(bins_bench_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/sim_hal/include)
target_link_libraries(bins_bench_core PUBLIC bins_fw_options bins_visibility PRIVATE bins_tomlpp)

# The player needs the SocketCAN backend, the codec and the sim sensor model.
if(TARGET bins_hal_linux_can AND TARGET bins_protocol AND TARGET bins_sim_hal)
  add_library(bins_bench_player STATIC bench_io.cpp bench_runner.cpp)
  target_link_libraries(bins_bench_player PUBLIC bins_bench_core
    PRIVATE bins_hal_linux_can bins_protocol bins_sim_hal PkgConfig::BINS_BENCH_GPIOD)
  add_executable(bins-bench bins_bench_main.cpp)
  find_package(Threads REQUIRED)
  target_link_libraries(bins-bench PRIVATE bins_bench_player bins_protocol bins_config bins_cli Threads::Threads)
endif()
