if(BINS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bins_bench_loop bench_loop.cpp $<TARGET_OBJECTS:bins_alloc_hook>)
  target_link_libraries(bins_bench_loop PRIVATE bins_sim_mc benchmark::benchmark)
  # Smoke run in the suite (figures for the README come from a full run).
  add_test(NAME perf.bench_loop_smoke COMMAND bins_bench_loop --benchmark_filter=BM_Tick
           --benchmark_min_time=0.01)
  set_tests_properties(perf.bench_loop_smoke PROPERTIES LABELS "perf")
endif()
