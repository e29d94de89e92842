# Linux backends of the HAL interfaces.

# SocketCAN + POSIX clock.
add_library(bins_hal_linux_can STATIC socketcan_iface.cpp posix_clock.cpp)
target_include_directories(bins_hal_linux_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_hal_linux_can PUBLIC bins_hal_api PRIVATE bins_strict bins_fw_flight_path)

# Restart record file (/run): temp file + rename.
add_library(bins_hal_linux_restart STATIC file_restart_store.cpp)
target_include_directories(bins_hal_linux_restart PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_hal_linux_restart PUBLIC bins_hal_api PRIVATE bins_strict bins_fw_flight_path)

# libgpiod discrete lines.
# Debounce logic is header-only (gpio_debounce.hpp, also used by the sim lines);
# the backend needs libgpiod >= 1.6 (v1 API).
add_library(bins_hal_gpio_logic INTERFACE)
target_include_directories(bins_hal_gpio_logic INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
pkg_check_modules(GPIOD IMPORTED_TARGET libgpiod>=1.6)
if(GPIOD_FOUND)
  add_library(bins_hal_linux_gpio STATIC gpio_discrete.cpp)
  target_include_directories(bins_hal_linux_gpio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bins_hal_linux_gpio PUBLIC bins_hal_api PkgConfig::GPIOD bins_config
    PRIVATE bins_strict bins_fw_flight_path)
  # [gpio] config section loader: part of bins_config (firmware/config/load_gpio.cpp).
  add_library(bins_hal_gpio_config INTERFACE)
  target_link_libraries(bins_hal_gpio_config INTERFACE bins_hal_linux_gpio bins_config)
else()
  message(WARNING "libgpiod >= 1.6 not found: the GPIO backend is not built")
endif()

# systemd notification (READY / WATCHDOG / STOPPING): no libsystemd needed.
add_library(bins_sd_notify STATIC sd_notify.cpp)
target_include_directories(bins_sd_notify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_sd_notify PUBLIC bins_hal_api PRIVATE bins_strict bins_fw_flight_path)
