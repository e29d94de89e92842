add_executable(bins_executive_test executive_test.cpp)
target_include_directories(bins_executive_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bins_executive_test PRIVATE bins_executive bins_sim_hal bins_test_main)
gtest_discover_tests(bins_executive_test DISCOVERY_MODE PRE_TEST)

# The allocation test rebuilds the flight code without NDEBUG so that Eigen's
# EIGEN_RUNTIME_NO_MALLOC assertion is live, and links the malloc interposer.
if(NOT BINS_SANITIZE)
  set(_alloc_src)
  foreach(lib bins_executive bins_estimation bins_filter_bank bins_sim_hal bins_visibility)
    get_target_property(_s ${lib} SOURCES)
    get_target_property(_d ${lib} SOURCE_DIR)
    foreach(f ${_s})
      list(APPEND _alloc_src ${_d}/${f})
    endforeach()
  endforeach()
  add_executable(bins_alloc_test alloc_test.cpp ${_alloc_src} $<TARGET_OBJECTS:bins_alloc_hook>)
  target_include_directories(bins_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/sim_hal/include)
  target_compile_options(bins_alloc_test PRIVATE -UNDEBUG -O1)
  target_link_libraries(bins_alloc_test PRIVATE bins_fw_options bins_test_main)
  if(CMAKE_CROSSCOMPILING)
    # The Eigen negative control is a death test (fork); qemu-user 7.2 here
    # crashes in forked/threaded children, so it runs on the host build only.
    gtest_discover_tests(bins_alloc_test DISCOVERY_MODE PRE_TEST
      TEST_FILTER "-NoHeapAfterInitControl.EigenRuntimeNoMallocAsserts")
  else()
    gtest_discover_tests(bins_alloc_test DISCOVERY_MODE PRE_TEST)
  endif()
endif()
