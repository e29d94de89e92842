add_library(bins_sim_hal STATIC gyro_model.cpp sim_gyro_input.cpp)
target_include_directories(bins_sim_hal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(bins_sim_hal PUBLIC bins_fw_options bins_hal_api)
