# Tests: one directory per module; labels: unit (default), vcan (inside UML),
# hil (emulated flight computer), fuzz, sanitize, soak.
find_package(GTest REQUIRED)
include(GoogleTest)

# Cross trees run their tests under qemu-user (CMAKE_CROSSCOMPILING_EMULATOR),
# where starting the emulator costs more than most test cases: there each
# gtest binary is one ctest test running all its cases in one start, with the
# same name prefix and properties, instead of one test per case (and no
# discovery run under the emulator at build time).
if(CMAKE_CROSSCOMPILING)
  function(gtest_discover_tests target)
    cmake_parse_arguments(PARSE_ARGV 1 A "" "TEST_PREFIX;TEST_SUFFIX;TEST_FILTER;DISCOVERY_TIMEOUT;DISCOVERY_MODE" "PROPERTIES;EXTRA_ARGS")
    set(_name ${A_TEST_PREFIX}${target}${A_TEST_SUFFIX})
    set(_filter "")
    if(A_TEST_FILTER)
      set(_filter "--gtest_filter=${A_TEST_FILTER}")
    endif()
    add_test(NAME ${_name} COMMAND ${target} --gtest_brief=1 ${_filter} ${A_EXTRA_ARGS})
    if(A_PROPERTIES)
      set_tests_properties(${_name} PROPERTIES ${A_PROPERTIES})
    endif()
  endfunction()
endif()

# Floating-point traps (FE_INVALID|FE_DIVBYZERO|FE_OVERFLOW) on in every test
# binary that links bins_test_main.
add_library(bins_test_main STATIC support/test_main.cpp)
target_link_libraries(bins_test_main PUBLIC GTest::gtest GTest::gmock bins_warnings)

foreach(sub support config estimation executive sim protocol can visibility gpio apps bench tools cross fuzz perf)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
