add_library(bins_sim_hal STATIC gyro_model.cpp sim_gyro_input.cpp)
target_include_directories(bins_sim_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(bins_sim_hal PUBLIC bins_fw_options bins_hal_api)

# In-memory CAN bus (issue 3): lets the sim and tests run the CAN protocol code.
add_library(bins_sim_can STATIC sim_can.cpp)
target_include_directories(bins_sim_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(bins_sim_can PUBLIC bins_hal_api PRIVATE bins_strict bins_fw_flight_path)
