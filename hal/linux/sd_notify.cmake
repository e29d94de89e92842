# sd_notify helper (issue 5). Included by hal/linux/CMakeLists.txt, or by
# tests/cross when that does not exist yet; guarded so it is defined once.
if(NOT TARGET bins_sd_notify)
  add_library(bins_sd_notify STATIC ${CMAKE_CURRENT_LIST_DIR}/sd_notify.cpp)
  target_include_directories(bins_sd_notify PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(bins_sd_notify PUBLIC bins_hal_api PRIVATE bins_strict bins_fw_flight_path)
endif()
