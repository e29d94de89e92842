cmake_minimum_required(VERSION 3.25)
project(bins VERSION 0.1.0 LANGUAGES C CXX)

# BINS angular-rate firmware: HAL-free core (firmware/), HAL interfaces and
# Linux backends (hal/), simulated backend and simulators (sim_hal/), tests.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every program and test binary in one place: <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

# Tests and benchmarks need GoogleTest / Google Benchmark: AUTO builds them
# when the library is found and says so when not; ON requires it (the
# presets, CI); OFF skips them. bins-fw never needs either.
set(BINS_BUILD_TESTS AUTO CACHE STRING "Build the unit and integration tests: AUTO, ON or OFF")
set(BINS_BUILD_BENCHMARKS AUTO CACHE STRING "Build the Google Benchmark programs: AUTO, ON or OFF")
set_property(CACHE BINS_BUILD_TESTS PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE BINS_BUILD_BENCHMARKS PROPERTY STRINGS AUTO ON OFF)
option(BINS_WERROR "Treat warnings as errors (the presets and CI; off for integrators' builds)" OFF)
option(BINS_BUILD_SIM "Build the simulated backend and its programs" ON)
option(BINS_BUILD_LINUX_HAL "Build the Linux backends (SocketCAN, libgpiod)" ON)
option(BINS_SANITIZE "Build with ASan+UBSan" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# toml++ compiled once (firmware/config/tomlpp.cpp); its users see declarations.
add_library(bins_tomlpp STATIC firmware/config/tomlpp.cpp)
target_include_directories(bins_tomlpp SYSTEM PUBLIC ${TOMLPP_INCLUDE_DIR})
target_compile_definitions(bins_tomlpp PUBLIC TOML_EXCEPTIONS=0 TOML_HEADER_ONLY=0)
target_compile_options(bins_tomlpp PRIVATE -fno-exceptions -fno-rtti)
add_library(bins_cli11 INTERFACE)
target_include_directories(bins_cli11 SYSTEM INTERFACE ${CLI11_INCLUDE_DIR})

# Project-wide warnings; firmware/ adds -Wconversion -Wdouble-promotion.
add_library(bins_warnings INTERFACE)
target_compile_options(bins_warnings INTERFACE -Wall -Wextra $<$<BOOL:${BINS_WERROR}>:-Werror>
  $<$<STREQUAL:${CMAKE_SYSTEM_PROCESSOR},arm>:-Wno-psabi>)
add_library(bins_strict INTERFACE)
target_link_libraries(bins_strict INTERFACE bins_warnings)
target_compile_options(bins_strict INTERFACE -Wconversion -Wdouble-promotion -Wshadow)

# Eigen must never allocate on the flight path; EIGEN_RUNTIME_NO_MALLOC lets the
# allocation test turn any Eigen heap use into an assertion. Defined for every
# translation unit so the ODR holds.
add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC EIGEN_MPL2_ONLY)

if(BINS_SANITIZE)
  # vptr off: flight-path libraries are -fno-rtti, and UBSan's vptr check needs
  # their typeinfo (undefined references when tests with RTTI link them).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Resolves an AUTO/ON/OFF switch against a package: sets <var>_ENABLED.
function(bins_optional_package var package what)
  set(_on FALSE)
  if(NOT ${var} STREQUAL "OFF")
    find_package(${package} QUIET)
    if(${package}_FOUND)
      set(_on TRUE)
    elseif(${var} STREQUAL "ON")
      message(FATAL_ERROR "${var}=ON but ${package} was not found (Debian: toolchain/setup.sh installs it)")
    else()
      message(STATUS "${package} not found: ${what} not built (${var}=AUTO)")
    endif()
  endif()
  set(${var}_ENABLED ${_on} PARENT_SCOPE)
endfunction()
bins_optional_package(BINS_BUILD_TESTS GTest "tests")
if(BINS_BUILD_TESTS_ENABLED)
  bins_optional_package(BINS_BUILD_BENCHMARKS benchmark "benchmarks")
else()
  set(BINS_BUILD_BENCHMARKS_ENABLED FALSE)
endif()
if(BINS_BUILD_TESTS_ENABLED)
  enable_testing()
endif()

add_subdirectory(firmware)
add_subdirectory(firmware/app/cli)
add_subdirectory(hal)
# The programs' composition root: after the HAL backends it wires.
if(BINS_BUILD_LINUX_HAL)
  add_subdirectory(firmware/app)
endif()
if(BINS_BUILD_SIM)
  add_subdirectory(sim_hal)
endif()
if(BINS_BUILD_TESTS_ENABLED)
  add_subdirectory(tests)
endif()

# Staging tree for flight-computer images (cmake --install).
option(BINS_INSTALL_DEPLOY "Install rules: programs, config, DBC, systemd unit" ON)
if(BINS_INSTALL_DEPLOY)
  include(toolchain/install.cmake)
endif()
