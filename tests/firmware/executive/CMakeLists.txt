add_executable(bins_executive_test executive_test.cpp)
target_link_libraries(bins_executive_test PRIVATE bins_executive bins_sim_hal bins_test_main)
gtest_discover_tests(bins_executive_test DISCOVERY_MODE PRE_TEST)

# No heap after init (alloc_test.cpp): bins_alloc_test links the flight
# libraries as shipped (this build type, NDEBUG) under the malloc interposer,
# in every gcc tree; bins_alloc_eigen_test (host tree only) rebuilds their
# sources at the same optimisation without NDEBUG so Eigen's
# EIGEN_RUNTIME_NO_MALLOC assertion is live too. Not in the cross trees: every
# allocation Eigen makes goes through malloc, which bins_alloc_test's
# interposer counts there too; under qemu-user the rebuild (about a CPU-minute)
# ran without its Eigen negative control, a death test left out because
# qemu-user 7.2 crashed in forked children.
if(NOT BINS_SANITIZE)
  set(_alloc_libs bins_executive bins_estimation bins_filter_bank bins_protocol bins_sim_hal bins_sim_can
    bins_sim_rig bins_visibility)
  add_executable(bins_alloc_test alloc_test.cpp $<TARGET_OBJECTS:bins_alloc_hook>)
  target_link_libraries(bins_alloc_test PRIVATE ${_alloc_libs} bins_test_main)
  gtest_discover_tests(bins_alloc_test DISCOVERY_MODE PRE_TEST)

  if(NOT CMAKE_CROSSCOMPILING)
    set(_alloc_src)
    foreach(lib ${_alloc_libs})
      get_target_property(_s ${lib} SOURCES)
      get_target_property(_d ${lib} SOURCE_DIR)
      foreach(f ${_s})
        list(APPEND _alloc_src ${_d}/${f})
      endforeach()
    endforeach()
    add_executable(bins_alloc_eigen_test alloc_test.cpp ${_alloc_src} $<TARGET_OBJECTS:bins_alloc_hook>)
    target_include_directories(bins_alloc_eigen_test PRIVATE ${PROJECT_SOURCE_DIR}/sim_hal/include)
    target_compile_definitions(bins_alloc_eigen_test PRIVATE BINS_ALLOC_EIGEN_LIVE=1)
    target_compile_options(bins_alloc_eigen_test PRIVATE -UNDEBUG)
    target_link_libraries(bins_alloc_eigen_test PRIVATE bins_fw_options bins_test_main)
    gtest_discover_tests(bins_alloc_eigen_test DISCOVERY_MODE PRE_TEST)
  endif()
endif()

add_executable(bins_phase_lock_test phase_lock_test.cpp)
target_link_libraries(bins_phase_lock_test PRIVATE bins_fw_options bins_test_main)
gtest_discover_tests(bins_phase_lock_test PROPERTIES LABELS unit)

add_executable(bins_tick_driver_test tick_driver_test.cpp)
target_link_libraries(bins_tick_driver_test PRIVATE bins_executive bins_filter_bank bins_protocol bins_sim_rig
  bins_test_main)
gtest_discover_tests(bins_tick_driver_test PROPERTIES LABELS unit)

add_executable(bins_restart_record_test restart_record_test.cpp)
target_link_libraries(bins_restart_record_test PRIVATE bins_executive bins_test_main)
gtest_discover_tests(bins_restart_record_test PROPERTIES LABELS unit)

add_executable(bins_restart_test restart_test.cpp)
target_link_libraries(bins_restart_test PRIVATE bins_executive bins_filter_bank bins_sim_rig bins_test_main)
gtest_discover_tests(bins_restart_test PROPERTIES LABELS unit)
