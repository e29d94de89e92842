# Discrete lines: debounce logic, the sim lines, and the libgpiod backend's
# start-up checks (this host has no GPIO chip; the backend runs against a
# real PL061 on the emulated ARM64 flight computer, issue 6).
add_executable(test_gpio test_gpio.cpp)
target_link_libraries(test_gpio PRIVATE bins_sim_discrete bins_test_main bins_warnings)
if(TARGET bins_hal_gpio_logic)
  target_link_libraries(test_gpio PRIVATE bins_hal_gpio_logic)
else()
  target_include_directories(test_gpio PRIVATE ${PROJECT_SOURCE_DIR}/hal/linux)
endif()
target_include_directories(test_gpio PRIVATE ${PROJECT_SOURCE_DIR}/sim_hal/include)
if(TARGET bins_hal_linux_gpio)
  target_link_libraries(test_gpio PRIVATE bins_hal_linux_gpio bins_hal_gpio_config bins_tomlpp)
  target_compile_definitions(test_gpio PRIVATE BINS_HAVE_GPIOD=1)
endif()
gtest_discover_tests(test_gpio PROPERTIES LABELS unit)
# The HAL backends are built without RTTI; UBSan's vptr check would need typeinfo.
if(BINS_SANITIZE)
  target_compile_options(test_gpio PRIVATE -fno-sanitize=vptr)
endif()
