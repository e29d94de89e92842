# Tests mirror the source tree (tests/README.md): tests/firmware/<module>,
# tests/hal/linux, tests/sim_hal/<part>; cross-cutting suites live in
# tests/system (vcan in User-Mode Linux, hil on the emulated flight computer,
# cross builds), tests/perf and tests/fuzz.
# Labels: unit (default), vcan, uml-qemu, hil, cross-build, sanitize, fuzz,
# perf, acceptance, soak, lint.
include(GoogleTest)

# Shell-wrapped test commands run a target binary through this prefix: empty
# on the host, qemu-user in a cross tree (binfmt_misc is not assumed).
string(JOIN " " BINS_TEST_EMULATOR ${CMAKE_CROSSCOMPILING_EMULATOR})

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
    # A binary with long cases sets BINS_CROSS_SHARDS_<target>: gtest's own
    # sharding splits its cases over that many tests (run in parallel).
    set(_shards 1)
    if(DEFINED BINS_CROSS_SHARDS_${target})
      set(_shards ${BINS_CROSS_SHARDS_${target}})
    endif()
    math(EXPR _last "${_shards} - 1")
    foreach(_i RANGE ${_last})
      set(_t ${_name})
      if(_shards GREATER 1)
        set(_t ${_name}.shard${_i})
      endif()
      add_test(NAME ${_t} COMMAND ${target} --gtest_brief=1 ${_filter} ${A_EXTRA_ARGS})
      if(A_PROPERTIES)
        set_tests_properties(${_t} PROPERTIES ${A_PROPERTIES})
      endif()
      if(_shards GREATER 1)
        set_property(TEST ${_t} APPEND PROPERTY ENVIRONMENT GTEST_TOTAL_SHARDS=${_shards} GTEST_SHARD_INDEX=${_i})
      endif()
    endforeach()
  endfunction()
endif()

# Floating-point traps (FE_INVALID|FE_DIVBYZERO|FE_OVERFLOW) on in every test
# binary that links bins_test_main.
add_library(bins_test_main STATIC support/test_main.cpp)
target_link_libraries(bins_test_main PUBLIC GTest::gtest GTest::gmock Eigen3::Eigen bins_warnings)
# support/*.hpp: shared fakes and the floating-point trap guard.
target_include_directories(bins_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The cross builds the host suite makes (tests/system/cross). Defined before
# every directory that reads them (perf's footprint report, fuzz, system/cross,
# system/hil): a cache variable set later is absent on a fresh configure.
set(BINS_CROSS_TARGETS "aarch64-linux-gnu;arm-linux-gnueabihf" CACHE STRING
  "Cross builds the host suite configures, builds and tests (toolchain/<triple>.cmake)")
set(BINS_CROSS_JOBS 2 CACHE STRING
  "Parallel jobs of each build the host suite makes (cross, sanitized): the machine is shared")

add_subdirectory(firmware)
if(BINS_BUILD_LINUX_HAL)
  add_subdirectory(hal/linux)
endif()
if(BINS_BUILD_SIM)
  add_subdirectory(sim_hal)
  add_subdirectory(perf)
  add_subdirectory(fuzz)
endif()
add_subdirectory(system)
# One precompiled header for the test binaries: the system headers nearly
# every test source parses (GoogleTest, Eigen, the standard library), built
# once per tree by bins_test_main and reused by each gtest binary (1-2 s less
# per test source at -O2; the suite builds four trees). Only test sources get
# it: a target that compiles flight sources itself or has its own compile
# options (the allocation test's -UNDEBUG, sanitizer exceptions) is left
# without, and no firmware/, hal/ or sim_hal/ target is touched.
# -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON builds without it.
# In a cross tree the same test sources also compile at BINS_TEST_CXX_FLAGS
# (-O1 instead of Release's -O3: about a quarter less compile time): the
# flight libraries they link keep the tree's build type, as shipped, and the
# flight binary itself runs on the emulated flight computer (tests/system).
if(CMAKE_CROSSCOMPILING)
  set(_test_opt -O1)
else()
  set(_test_opt "")
endif()
set(BINS_TEST_CXX_FLAGS "${_test_opt}" CACHE STRING
  "Extra compile options of the test-only gtest binaries (empty: the build type's)")
separate_arguments(_bins_test_flags UNIX_COMMAND "${BINS_TEST_CXX_FLAGS}")
# With the precompiled header GCC 12 reports libstdc++'s own string copies as
# out of bounds (std::string(literal) + "/" + ..., depending on the literal's
# length, i.e. on where the tree is checked out): its known -Warray-bounds /
# -Wrestrict / -Wstringop-overflow false positives. They stay warnings in
# these test-only sources; the flight code keeps every warning an error.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND _bins_test_flags -Wno-error=array-bounds -Wno-error=restrict -Wno-error=stringop-overflow)
endif()
target_compile_options(bins_test_main PRIVATE ${_bins_test_flags})
target_precompile_headers(bins_test_main PRIVATE
  <gtest/gtest.h> <Eigen/Dense>
  <algorithm> <array> <cmath> <cstdint> <cstdio> <cstdlib> <cstring>
  <fstream> <random> <sstream> <string> <vector>)
function(bins_test_targets dir out)
  get_property(_t DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(_subs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(_s IN LISTS _subs)
    bins_test_targets(${_s} _more)
    list(APPEND _t ${_more})
  endforeach()
  set(${out} ${_t} PARENT_SCOPE)
endfunction()
bins_test_targets(${CMAKE_CURRENT_SOURCE_DIR} _bins_tests)
foreach(_t IN LISTS _bins_tests)
  get_target_property(_type ${_t} TYPE)
  get_target_property(_libs ${_t} LINK_LIBRARIES)
  get_target_property(_opts ${_t} COMPILE_OPTIONS)
  get_target_property(_srcs ${_t} SOURCES)
  get_target_property(_sdir ${_t} SOURCE_DIR)
  if(NOT _type STREQUAL "EXECUTABLE" OR NOT "bins_test_main" IN_LIST _libs OR _opts)
    continue()
  endif()
  set(_own TRUE)
  foreach(_src IN LISTS _srcs)
    get_filename_component(_abs ${_src} ABSOLUTE BASE_DIR ${_sdir})
    if(NOT _src MATCHES "^\\$<" AND NOT _abs MATCHES "^${CMAKE_CURRENT_SOURCE_DIR}/")
      set(_own FALSE)
    endif()
  endforeach()
  if(_own)
    target_precompile_headers(${_t} REUSE_FROM bins_test_main)
    target_compile_options(${_t} PRIVATE ${_bins_test_flags})
  endif()
endforeach()

# Lint (tests/lint): the host tree's sources and compile_commands.json; not
# repeated in cross trees.
if(NOT CMAKE_CROSSCOMPILING AND BINS_BUILD_LINUX_HAL)
  add_subdirectory(lint)
endif()
