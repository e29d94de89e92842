# Simulated discrete lines (issue 4); included from sim_hal/src/CMakeLists.txt.
add_library(bins_sim_discrete STATIC ${CMAKE_CURRENT_LIST_DIR}/sim_discrete.cpp)
target_include_directories(bins_sim_discrete PUBLIC ${CMAKE_CURRENT_LIST_DIR}/../include
  PRIVATE ${PROJECT_SOURCE_DIR}/hal/linux)
target_link_libraries(bins_sim_discrete PUBLIC bins_hal_api PRIVATE bins_strict bins_fw_flight_path)
