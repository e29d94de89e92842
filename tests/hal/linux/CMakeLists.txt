# Linux backends: POSIX clock (host), SocketCAN (vcan inside User-Mode Linux:
# the kernel here has no CAN; a missing UML or CAN stack fails the test, never
# skips it), libgpiod discrete lines and the debounce logic (the host has no
# GPIO chip: the backend's start-up checks here, the real PL061 in the HIL
# suite), sd_notify (systemd READY/WATCHDOG/STOPPING).
set(BINS_UML_RUN ${PROJECT_SOURCE_DIR}/toolchain/uml/uml-run.sh CACHE INTERNAL "UML runner")

add_executable(bins_posix_clock_test posix_clock_test.cpp)
target_link_libraries(bins_posix_clock_test PRIVATE bins_test_main bins_hal_linux_can)
gtest_discover_tests(bins_posix_clock_test PROPERTIES LABELS unit)

add_executable(bins_rx_time_anchor_test rx_time_anchor_test.cpp)
target_link_libraries(bins_rx_time_anchor_test PRIVATE bins_test_main bins_hal_linux_can)
gtest_discover_tests(bins_rx_time_anchor_test PROPERTIES LABELS unit)

add_executable(bins_file_restart_store_test file_restart_store_test.cpp)
target_link_libraries(bins_file_restart_store_test PRIVATE bins_test_main bins_hal_linux_restart)
gtest_discover_tests(bins_file_restart_store_test PROPERTIES LABELS unit)

add_executable(bins_socketcan_test socketcan_test.cpp)
target_link_libraries(bins_socketcan_test PRIVATE bins_test_main bins_hal_linux_can)
# One UML boot for the whole group.
add_test(NAME vcan.socketcan_backend
  COMMAND env UML_TIMEOUT=120 bash ${BINS_UML_RUN} $<TARGET_FILE:bins_socketcan_test> --gtest_brief=1)
set_tests_properties(vcan.socketcan_backend PROPERTIES LABELS "vcan" TIMEOUT 200 RESOURCE_LOCK bins_uml)

add_executable(bins_sd_notify_test sd_notify_test.cpp)
target_link_libraries(bins_sd_notify_test PRIVATE bins_test_main bins_sd_notify bins_fw_options)
gtest_discover_tests(bins_sd_notify_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

if(BINS_BUILD_SIM)
  add_executable(bins_gpio_test gpio_test.cpp)
  target_link_libraries(bins_gpio_test PRIVATE bins_sim_discrete bins_hal_gpio_logic bins_test_main bins_warnings)
  target_include_directories(bins_gpio_test PRIVATE ${PROJECT_SOURCE_DIR}/sim_hal/include)
  if(TARGET bins_hal_linux_gpio)
    target_link_libraries(bins_gpio_test PRIVATE bins_hal_linux_gpio bins_hal_gpio_config bins_tomlpp)
    target_compile_definitions(bins_gpio_test PRIVATE BINS_HAVE_GPIOD=1)
  endif()
  gtest_discover_tests(bins_gpio_test PROPERTIES LABELS unit)
  # The HAL backends are built without RTTI; UBSan's vptr check would need typeinfo.
  if(BINS_SANITIZE)
    target_compile_options(bins_gpio_test PRIVATE -fno-sanitize=vptr)
  endif()
endif()
