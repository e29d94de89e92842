set(BINS_SGP4_DATA_DIR "/usr/lib/python3/dist-packages/sgp4" CACHE PATH
    "Directory holding Vallado's SGP4-VER.TLE and tcppver.out (Debian python3-sgp4)")

add_executable(test_visibility
  test_tle.cpp test_sgp4_vallado.cpp)
target_link_libraries(test_visibility PRIVATE bins_visibility bins_test_main bins_warnings)
target_compile_definitions(test_visibility PRIVATE
  BINS_SGP4_DATA_DIR="${BINS_SGP4_DATA_DIR}")
gtest_discover_tests(test_visibility PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
