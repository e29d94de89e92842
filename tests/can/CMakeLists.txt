# SocketCAN backend tests. Unit (host): POSIX clock. vcan (real kernel CAN
# inside user-mode Linux through toolchain/uml/uml-run.sh; never skipped: a
# missing UML or CAN stack fails the test).
set(BINS_UML_RUN ${PROJECT_SOURCE_DIR}/toolchain/uml/uml-run.sh CACHE INTERNAL "UML runner")

add_executable(posix_clock_tests posix_clock_test.cpp)
target_link_libraries(posix_clock_tests PRIVATE bins_test_main bins_hal_linux_can)
gtest_discover_tests(posix_clock_tests PROPERTIES LABELS "unit;can")

add_executable(socketcan_tests socketcan_test.cpp)
target_link_libraries(socketcan_tests PRIVATE bins_test_main bins_hal_linux_can)
# One UML boot for the whole group.
add_test(NAME vcan.socketcan_backend
  COMMAND env UML_TIMEOUT=120 bash ${BINS_UML_RUN} $<TARGET_FILE:socketcan_tests> --gtest_brief=1)
set_tests_properties(vcan.socketcan_backend PROPERTIES LABELS "vcan" TIMEOUT 200)
