# Simulated backend (virtual clock, simulated gyro, recording outputs) and the
# simulation programs.
foreach(sub src app bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
