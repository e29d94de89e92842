# Linux backends of the HAL interfaces.

# --- SocketCAN + POSIX clock (issue 3) ---------------------------------------
add_library(bins_hal_linux_can STATIC socketcan_iface.cpp posix_clock.cpp)
target_include_directories(bins_hal_linux_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bins_hal_linux_can PUBLIC bins_hal_api PRIVATE bins_strict bins_fw_flight_path)
# --- end SocketCAN -------------------------------------------------------------
