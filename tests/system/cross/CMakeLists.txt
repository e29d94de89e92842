# Cross-build and deployment checks. Run on every preset; on the
# cross presets the gtest binaries run under qemu-user via
# CMAKE_CROSSCOMPILING_EMULATOR.

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(_machine aarch64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(_machine armv7l)
else()
  set(_machine ${CMAKE_HOST_SYSTEM_PROCESSOR})
endif()

add_executable(bins_cross_test target_test.cpp)
target_compile_definitions(bins_cross_test PRIVATE BINS_EXPECT_MACHINE="${_machine}")
target_link_libraries(bins_cross_test PRIVATE bins_test_main bins_fw_options)
gtest_discover_tests(bins_cross_test TEST_PREFIX "cross." DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS unit)

# The staging tree: cmake --install into a scratch DESTDIR, then check that
# every expected file is there and every program is an ELF for the target.
set(_expect_progs "")
foreach(prog IN LISTS BINS_INSTALL_PROGRAMS)
  if(TARGET ${prog})
    list(APPEND _expect_progs ${prog})
  endif()
endforeach()
set(_expect_data "")
foreach(f firmware/protocol/bins.dbc firmware/config/default.toml)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${f})
    list(APPEND _expect_data ${f})
  endif()
endforeach()
add_test(NAME cross.install_stage
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_stage.sh ${PROJECT_BINARY_DIR}
          "${CMAKE_INSTALL_PREFIX}" "${_machine}" "${_expect_progs}" "${_expect_data}")
set_tests_properties(cross.install_stage PROPERTIES LABELS "unit;cross" TIMEOUT 60)

find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
  add_test(NAME cross.systemd_unit_verify
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.sh ${PROJECT_BINARY_DIR} "${CMAKE_INSTALL_PREFIX}")
else()  # never a silent skip
  add_test(NAME cross.systemd_unit_verify COMMAND sh -c
    "echo 'systemd-analyze missing: run toolchain/setup.sh --all (package systemd)'; exit 1")
endif()
set_tests_properties(cross.systemd_unit_verify PROPERTIES LABELS "unit;cross" TIMEOUT 60)

# From the host build, the builds an integrator makes, so the README's one
# test command covers them, each built and its unit suite run under qemu-user:
#  - the flight computer (aarch64): Ninja, Release, everything (its bins-fw
#    also runs in the emulated flight computer, tests/system/hil, and under
#    qemu-user on vcan, tests/system/vcan);
#  - ARMv7 (armhf) as a Yocto/Buildroot recipe builds it: its toolchain file,
#    the default generator (Makefiles), Release, the simulation off
#    (-DBINS_BUILD_SIM=OFF: bins-fw and the firmware's own tests build and pass
#    without any simulation code) and optional build-only dependencies (Google
#    Benchmark for the target) absent; the visibility cases over 10 % of their
#    spans under qemu-user (BINS_CROSS_SPAN_SCALE; the host runs 100 %).
if(NOT CMAKE_CROSSCOMPILING)
  # The plain host build an integrator types first: `cmake -S . -B b
  # -DCMAKE_BUILD_TYPE=Release` (the default generator, every option at its
  # default, no -Werror) configures the whole project and builds the flight
  # binary, which then runs. The whole tree would cost about 8 CPU-minutes
  # (492 CPU-s measured, -j2); the flight binary and its libraries cost 66, and
  # every other target already builds in the host tree with warnings as errors.
  set(_plain ${CMAKE_BINARY_DIR}/plain-release)
  add_test(NAME build.plain_release COMMAND sh -c
    "rm -rf '${_plain}' && cmake -S '${PROJECT_SOURCE_DIR}' -B '${_plain}' -DCMAKE_BUILD_TYPE=Release >'${_plain}.configure.log' 2>&1 || { cat '${_plain}.configure.log'; exit 1; }; cmake --build '${_plain}' --target bins-fw && '${_plain}/bin/bins-fw' --help >/dev/null")
  set_tests_properties(build.plain_release PROPERTIES LABELS "cross-build" TIMEOUT 600)
  foreach(triple IN LISTS BINS_CROSS_TARGETS)
    set(_dir ${CMAKE_BINARY_DIR}/cross/${triple})
    if(triple STREQUAL "aarch64-linux-gnu")
      set(_cfg "-G Ninja")
      set(_check "true")
    else()
      set(_cfg "-DBINS_BUILD_SIM=OFF")
      set(_check "test -x '${_dir}/bin/bins-fw' && ! test -e '${_dir}/bin/bins-sim' && ! test -e '${_dir}/bin/bins-gyro-sim'")
    endif()
    add_test(NAME cross.${triple}.build COMMAND sh -c
      "mkdir -p '${CMAKE_BINARY_DIR}/cross' && cmake -S '${PROJECT_SOURCE_DIR}' -B '${_dir}' ${_cfg} -DCMAKE_TOOLCHAIN_FILE='${PROJECT_SOURCE_DIR}/toolchain/${triple}.cmake' -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr >'${_dir}.configure.log' 2>&1 || { cat '${_dir}.configure.log'; exit 1; }; cmake --build '${_dir}' -j ${BINS_CROSS_JOBS} && ${_check}")
    # PROCESSORS: the build's own jobs, so ctest runs one build at a time and
    # one light test (a vcan session, a unit binary) beside it. COST: the
    # flight computer's tree first (HIL, uml-qemu and its unit suite wait on it).
    if(triple STREQUAL "aarch64-linux-gnu")
      set(_cost 90000)
    else()
      set(_cost 70000)
    endif()
    set_tests_properties(cross.${triple}.build PROPERTIES LABELS "cross-build"
      FIXTURES_SETUP cross_${triple} TIMEOUT 1200 PROCESSORS ${BINS_CROSS_JOBS} COST ${_cost})
    add_test(NAME cross.${triple}.unit COMMAND ctest --test-dir ${_dir} -LE "hil|vcan|soak|cross-build"
      --output-on-failure --no-tests=error -j 2)
    set_tests_properties(cross.${triple}.unit PROPERTIES LABELS "cross-build"
      FIXTURES_REQUIRED cross_${triple} TIMEOUT 900 PROCESSORS 2)
  endforeach()
endif()
