# Simulated backend (virtual clock, simulated gyro, recording outputs) and the
# simulation programs.
foreach(sub src app bench)
  if(sub STREQUAL "app" AND NOT EXISTS ${PROJECT_SOURCE_DIR}/firmware/estimation/CMakeLists.txt)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
