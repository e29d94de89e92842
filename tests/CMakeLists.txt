# Tests: one directory per module; labels: unit (default), vcan (inside UML),
# hil (emulated flight computer), fuzz, sanitize, soak.
find_package(GTest REQUIRED)
include(GoogleTest)

# Floating-point traps (FE_INVALID|FE_DIVBYZERO|FE_OVERFLOW) on in every test
# binary that links bins_test_main.
add_library(bins_test_main STATIC support/test_main.cpp)
target_link_libraries(bins_test_main PUBLIC GTest::gtest GTest::gmock bins_warnings)

foreach(sub support config estimation executive sim protocol can visibility gpio apps bench tools cross fuzz perf)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
