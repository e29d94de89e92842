add_executable(bins_config_test config_test.cpp)
target_compile_definitions(bins_config_test PRIVATE
  BINS_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/firmware/config/default.toml"
  BINS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bins_config_test PRIVATE bins_config bins_tomlpp bins_test_main)
gtest_discover_tests(bins_config_test DISCOVERY_MODE PRE_TEST)
