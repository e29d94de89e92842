# vcan suites: real kernel SocketCAN inside User-Mode Linux (toolchain/uml);
# never skipped: a missing UML or CAN stack fails the test. bins-fw runs
# SCHED_FIFO as in flight, and its slips and overruns are judged against a
# stall probe one priority above it over its whole run (platform_probe.sh,
# platform_stalls.py): the platform's stalls pass, a delay of its own fails.
set(BINS_UML_RUN ${PROJECT_SOURCE_DIR}/toolchain/uml/uml-run.sh CACHE INTERNAL "UML runner")

# End-to-end on vcan0: bins-fw + bins-gyro-sim inside UML, recorded with
# candump -l, analysed independently through the DBC (analyze_run.py).
# (updown, ip link down/up and del/add, is folded into vcan.fault_campaign:
# its rows "updown" and "delete" carry the same checks; the scenario stays in
# e2e_guest.sh / analyze_run.py for a run by hand.)
foreach(scenario nominal faults flood)
  add_test(NAME vcan.e2e_${scenario}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e_vcan.sh ${scenario} $<TARGET_FILE_DIR:bins-fw>
            ${CMAKE_CURRENT_BINARY_DIR}/e2e ${PROJECT_SOURCE_DIR} $<TARGET_FILE:bins-replay>)
  set_tests_properties(vcan.e2e_${scenario} PROPERTIES LABELS "vcan" TIMEOUT 240 RESOURCE_LOCK bins_uml)
endforeach()

# The aarch64 build (tests/system/cross builds it into cross/aarch64-linux-gnu) under
# qemu-user inside UML: exercises the fallbacks (user-space filter, SO_TIMESTAMP)
# with a real kernel CAN stack. Label uml-qemu (not vcan): it needs the cross
# build (fixture), so `ctest -L vcan` stays a few minutes.
find_program(BINS_QEMU_AARCH64 qemu-aarch64)
if(NOT CMAKE_CROSSCOMPILING AND BINS_QEMU_AARCH64 AND EXISTS ${PROJECT_SOURCE_DIR}/toolchain/aarch64-linux-gnu.cmake)
  add_test(NAME vcan.e2e_qemu_aarch64
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e_vcan.sh qemu $<TARGET_FILE_DIR:bins-fw>
            ${CMAKE_CURRENT_BINARY_DIR}/e2e ${PROJECT_SOURCE_DIR} $<TARGET_FILE:bins-replay>
            ${CMAKE_BINARY_DIR}/cross/aarch64-linux-gnu/bin/bins-fw)
  set_tests_properties(vcan.e2e_qemu_aarch64 PROPERTIES LABELS "uml-qemu" TIMEOUT 240 RESOURCE_LOCK bins_uml
    FIXTURES_REQUIRED cross_aarch64-linux-gnu)
endif()

# The loop's timing against the platform's in one UML session: bins-fw
# --once 1500 on vcan0 (SCHED_FIFO) with cyclictest at the same period one
# priority above it, side by side; p99 and p50 checked (latency_report.py).
# Then the control: 300 ticks with bins-fw made slower by fw_delay_shim.c
# (LD_PRELOAD, busy-waits after the deadline sleep), which the same checks and
# the slip judge must fail. (~90 s: 60 s + 12 s of runs, UML boot.)
add_library(bins_fw_delay_shim MODULE fw_delay_shim.c)
target_link_libraries(bins_fw_delay_shim PRIVATE ${CMAKE_DL_LIBS})
add_test(NAME vcan.latency_vs_cyclictest COMMAND sh -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/latency' && UML_TIMEOUT=200 bash '${BINS_UML_RUN}' bash '${CMAKE_CURRENT_SOURCE_DIR}/latency_guest.sh' '$<TARGET_FILE_DIR:bins-fw>' '${CMAKE_CURRENT_BINARY_DIR}/latency' 1500 '$<TARGET_FILE:bins_fw_delay_shim>' 300 </dev/null && /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/latency_report.py' '${CMAKE_CURRENT_BINARY_DIR}/latency' --md '${CMAKE_CURRENT_BINARY_DIR}/latency/report.md' --control '${CMAKE_CURRENT_BINARY_DIR}/latency/control' --control-ticks 300 --dbc '${PROJECT_SOURCE_DIR}/firmware/protocol/bins.dbc'")
set_tests_properties(vcan.latency_vs_cyclictest PROPERTIES LABELS "vcan" TIMEOUT 300 RESOURCE_LOCK bins_uml)

# The slip/overrun judge (platform_stalls.py) on synthetic runs: a platform
# stall of any size explains the slip it causes, a delay of the firmware's own
# is flagged on a quiet or a busy platform (host-side, < 1 s).
add_test(NAME platform_stalls.judge COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/platform_stalls_test.py)
set_tests_properties(platform_stalls.judge PROPERTIES LABELS unit)
# The fault campaign's platform allowances on synthetic evidence: a tick
# starved by a guest stall (its sample late, in sequence) is the platform's,
# one in an injected silence or without a stall is not; an interface row's
# samples lost are those missing on the bus (host-side, < 1 s).
add_test(NAME fault_campaign.judge COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault_campaign_judge_test.py)
set_tests_properties(fault_campaign.judge PROPERTIES LABELS unit)

# Fault campaign (tests/system/vcan/fault_campaign.toml: one row per fault class, the
# README's table): every row a short bins-fw + bins-gyro-sim run in ONE UML
# boot (~90 s), checked from the firmware's own outputs; a failed row fails.
add_test(NAME vcan.fault_campaign
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_campaign.sh $<TARGET_FILE_DIR:bins-fw>
          ${CMAKE_CURRENT_BINARY_DIR}/fault_campaign ${PROJECT_SOURCE_DIR})
set_tests_properties(vcan.fault_campaign PROPERTIES LABELS "vcan" TIMEOUT 300 RESOURCE_LOCK bins_uml)

# Soak (label soak, not vcan): bins-fw + bins-gyro-sim on vcan0 for
# BINS_SOAK_S seconds (CI: 600) with faults sprinkled in, the stall probe beside it,
# VmRSS / fds sampled from /proc. soak.start (highest COST: first) launches the
# UML session in the background and returns, so it runs beside the rest of
# the suite without holding a ctest slot (a running non-serial test would hold
# back every RUN_SERIAL one); soak.vcan waits for it and checks, ordered after
# the longest tests. Its slips are judged against the platform stalls beside it.
# 1 hour: bash tests/system/vcan/soak.sh build/host/bin /tmp/soak-1h . 3600.
set(BINS_SOAK_S 600 CACHE STRING "soak length, s (ctest soak.vcan)")
add_test(NAME soak.start
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/soak.sh --start $<TARGET_FILE_DIR:bins-fw>
          ${CMAKE_CURRENT_BINARY_DIR}/soak ${PROJECT_SOURCE_DIR} ${BINS_SOAK_S})
set_tests_properties(soak.start PROPERTIES LABELS "soak" TIMEOUT 30 COST 100000 FIXTURES_SETUP soak_session)
add_test(NAME soak.vcan
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/soak.sh --check $<TARGET_FILE_DIR:bins-fw>
          ${CMAKE_CURRENT_BINARY_DIR}/soak ${PROJECT_SOURCE_DIR} ${BINS_SOAK_S})
math(EXPR _soak_timeout "${BINS_SOAK_S} + 400")
set_tests_properties(soak.vcan PROPERTIES LABELS "soak" TIMEOUT ${_soak_timeout} COST 0
  FIXTURES_REQUIRED soak_session
  DEPENDS "cross.arm-linux-gnueabihf.unit;cross.aarch64-linux-gnu.unit;sanitize.unit_suite;hil.bench")


# Visibility on vcan (one boot, ~35 s): a flag edge moved by a TLE update
# (file renamed over, SIGHUP) appears on the bus at its new time.
add_test(NAME vcan.visibility_tle_update
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tle_update_vcan.sh $<TARGET_FILE_DIR:bins-fw>
          $<TARGET_FILE:bins-visibility> ${CMAKE_CURRENT_BINARY_DIR}/tle_update ${PROJECT_SOURCE_DIR})
set_tests_properties(vcan.visibility_tle_update PROPERTIES LABELS "vcan" TIMEOUT 150 RESOURCE_LOCK bins_uml)

# Ecosystem clients: the protocol as a third party reads it (dbc_spec.py:
# bins.dbc through Debian's python3-canmatrix, signals by name).
# vcan.dbc_codec: every frame of the e2e nominal and faults candump logs, read
# with python-can, decoded by canmatrix and by the project's codec
# (bins-codec-dump): same verdict, same values. (~10 s on the logs of the
# two e2e runs, which it requires.)
add_executable(bins-codec-dump codec_dump.cpp)
target_link_libraries(bins-codec-dump PRIVATE bins_candump bins_warnings)
set_tests_properties(vcan.e2e_nominal PROPERTIES FIXTURES_SETUP e2e_nominal_log)
set_tests_properties(vcan.e2e_faults PROPERTIES FIXTURES_SETUP e2e_faults_log)
add_test(NAME vcan.dbc_codec
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dbc_codec_check.py --dbc ${PROJECT_SOURCE_DIR}/firmware/protocol/bins.dbc
          --dump $<TARGET_FILE:bins-codec-dump> --require GyroSample,BinsRate,BinsSigma,BinsStatus,BinsCounters,BinsCommand
          --require-verdicts ok,bad_crc,bad_length
          ${CMAKE_CURRENT_BINARY_DIR}/e2e/nominal/run.log ${CMAKE_CURRENT_BINARY_DIR}/e2e/faults/run.log)
set_tests_properties(vcan.dbc_codec PROPERTIES LABELS "vcan" TIMEOUT 120
  FIXTURES_REQUIRED "e2e_nominal_log;e2e_faults_log")

# vcan.dbc_client: a python-can client written against bins.dbc alone is
# bins-fw's sensor and ground station on vcan0 (inside UML): gyro frames at
# 25 Hz, the lift-off command, the estimates read back and checked against
# the client's own truth (the default flight filter), plus counters and modes.
# (~45 s: UML boot, python-can + canmatrix import in the guest, 22 s run.)
add_test(NAME vcan.dbc_client COMMAND sh -c
  "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/dbc_client' && UML_TIMEOUT=150 bash '${BINS_UML_RUN}' bash '${CMAKE_CURRENT_SOURCE_DIR}/dbc_client_guest.sh' '$<TARGET_FILE_DIR:bins-fw>' '${PROJECT_SOURCE_DIR}' '${CMAKE_CURRENT_BINARY_DIR}/dbc_client' </dev/null && /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/dbc_client.py' check '${CMAKE_CURRENT_BINARY_DIR}/dbc_client' --dbc '${PROJECT_SOURCE_DIR}/firmware/protocol/bins.dbc'")
set_tests_properties(vcan.dbc_client PROPERTIES LABELS "vcan" TIMEOUT 240 RESOURCE_LOCK bins_uml)

# One UML session at a time (RESOURCE_LOCK bins_uml, the soak apart), started
# early (COST) so the sessions run beside the builds of the suite: they spend
# most of their time waiting on the 25 Hz loop, and their judges take the
# platform's stalls from the probe beside bins-fw, not from a quiet host.
set(_uml_tests vcan.e2e_nominal vcan.e2e_faults vcan.e2e_flood vcan.latency_vs_cyclictest
  vcan.fault_campaign vcan.visibility_tle_update vcan.dbc_client)
if(TEST vcan.e2e_qemu_aarch64)
  list(APPEND _uml_tests vcan.e2e_qemu_aarch64)
endif()
set_tests_properties(${_uml_tests} PROPERTIES COST 50000)
