# HIL bench tests (label hil): the emulated ARM64 flight computer built from
# this tree (toolchain/vm), booted under qemu-system-aarch64, with the aarch64
# build's staged binaries in its image. In the host build the aarch64 tree is
# the one tests/system/cross builds (fixture cross_aarch64-linux-gnu); in an aarch64
# build it is that build itself.
set(_fc_build "")
set(_fc_fixture "")
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(_fc_build ${CMAKE_BINARY_DIR})
elseif(NOT CMAKE_CROSSCOMPILING AND "aarch64-linux-gnu" IN_LIST BINS_CROSS_TARGETS)
  set(_fc_build ${CMAKE_BINARY_DIR}/cross/aarch64-linux-gnu)
  set(_fc_fixture cross_aarch64-linux-gnu)
endif()

if(_fc_build)
  set(BINS_VM_CACHE_DIR ${CMAKE_BINARY_DIR}/vm-cache CACHE PATH
    "Cache of the arm64 .debs and extracted kernel for the emulated flight computer")
  set(_vm ${PROJECT_SOURCE_DIR}/toolchain/vm)
  set(_img ${CMAKE_BINARY_DIR}/vm-image)
  # The VM sessions (the bench, systemd) boot side by side in one RUN_SERIAL
  # test, hil.boot_sessions (boot_sessions.sh), one QEMU each: two mostly
  # idle single-vCPU guests on two cores, with no other test beside them.
  # Each session's verdict is its own test (session_verdict.sh). Beside the
  # suite's builds (QEMU at nice -20) they saved about 2 minutes and passed in
  # two suite runs, but on a loaded machine hil.bench missed 8 ticks where its
  # in-guest floor allowed 6: a 280 ms firmware gap at the lift-off edge that
  # the floor probe saw only 102 ms of. Until that is explained they do not
  # share the machine with other tests.
  set(_sessions "")        # IMAGE OUT SESSION TIMEOUT_S per session booted
  set(_session_images "")
  find_program(QEMU_SYSTEM_AARCH64 qemu-system-aarch64)
  find_program(CPIO_PROGRAM cpio)
  if(NOT QEMU_SYSTEM_AARCH64 OR NOT CPIO_PROGRAM)
    # Never a silent skip: the suite fails and says what is missing.
    add_test(NAME hil.prerequisites COMMAND sh -c
      "echo 'qemu-system-aarch64/cpio missing: run toolchain/setup.sh --all'; exit 1")
    set_tests_properties(hil.prerequisites PROPERTIES LABELS hil)
  else()
    add_test(NAME hil.image COMMAND bash -c
      "'${_vm}/fetch.sh' '${BINS_VM_CACHE_DIR}' && '${_vm}/build-image.sh' '${_fc_build}' '${BINS_VM_CACHE_DIR}' '${_img}'")
    set_tests_properties(hil.image PROPERTIES LABELS hil FIXTURES_SETUP hil_image
      FIXTURES_REQUIRED "${_fc_fixture}" RESOURCE_LOCK bins_vm_cache TIMEOUT 300)
    if(TARGET bins-fw AND TARGET bins-bench)
      # One boot: the platform checks, then bins-fw on can0 against bins-bench
      # on can1 (toolchain/vm/session-hil.sh); reports land in vm-run/hil.
      list(APPEND _sessions ${_img} ${CMAKE_BINARY_DIR}/vm-run/hil hil 150)
      list(APPEND _session_images hil_image)
      add_test(NAME hil.bench COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/session_verdict.sh
        ${CMAKE_BINARY_DIR}/vm-run/hil)
      set_tests_properties(hil.bench PROPERTIES LABELS hil FIXTURES_REQUIRED hil_sessions TIMEOUT 30)
    endif()
    if(TARGET bins-fw AND TARGET bins-gyro-sim)
      # systemd as PID 1 (build-image.sh --systemd): one boot runs
      # toolchain/vm/session-systemd.sh (hung loop, crashes, clean stop,
      # real-time drop-in) and exports its evidence; one judge per claim
      # (systemd_hil_check.py) reads it. Report: vm-run/systemd/systemd-report.md.
      set(_simg ${CMAKE_BINARY_DIR}/vm-image-systemd)
      set(_srun ${CMAKE_BINARY_DIR}/vm-run/systemd)
      add_test(NAME hil.systemd.image COMMAND bash -c
        "'${_vm}/fetch.sh' '${BINS_VM_CACHE_DIR}' && '${_vm}/build-image.sh' --systemd '${_fc_build}' '${BINS_VM_CACHE_DIR}' '${_simg}'")
      set_tests_properties(hil.systemd.image PROPERTIES LABELS hil FIXTURES_SETUP hil_systemd_image
        FIXTURES_REQUIRED "${_fc_fixture}" RESOURCE_LOCK bins_vm_cache TIMEOUT 300)
      list(APPEND _sessions ${_simg} ${_srun} systemd 270)
      list(APPEND _session_images hil_systemd_image)
      add_test(NAME hil.systemd.boot COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/session_verdict.sh ${_srun})
      set_tests_properties(hil.systemd.boot PROPERTIES LABELS hil FIXTURES_SETUP hil_systemd
        FIXTURES_REQUIRED hil_sessions TIMEOUT 30)
      foreach(topic watchdog crash resume stop identity journal startup)
        add_test(NAME hil.systemd.${topic} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/systemd_hil_check.py
          ${_srun} --dbc ${PROJECT_SOURCE_DIR}/firmware/protocol/bins.dbc ${topic})
        set_tests_properties(hil.systemd.${topic} PROPERTIES LABELS hil FIXTURES_REQUIRED hil_systemd TIMEOUT 60)
      endforeach()
    endif()
    if(_sessions)
      add_test(NAME hil.boot_sessions COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/boot_sessions.sh ${_vm} ${_sessions})
      set_tests_properties(hil.boot_sessions PROPERTIES LABELS hil FIXTURES_SETUP hil_sessions
        FIXTURES_REQUIRED "${_session_images}" TIMEOUT 330 RUN_SERIAL ON)
    endif()
    if(NOT (TARGET bins-fw AND TARGET bins-bench))
      # Until the firmware and the bench exist in the tree: the platform checks only.
      add_test(NAME hil.platform COMMAND ${_vm}/run-vm.sh ${_img} ${CMAKE_BINARY_DIR}/vm-run/platform smoke)
      set_tests_properties(hil.platform PROPERTIES LABELS hil FIXTURES_REQUIRED hil_image TIMEOUT 200
        RUN_SERIAL ON)
    endif()
  endif()
endif()
