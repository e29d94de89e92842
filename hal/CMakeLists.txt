# HAL interfaces (header-only) and the Linux backends.
add_library(bins_hal_api INTERFACE)
target_include_directories(bins_hal_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

if(BINS_BUILD_LINUX_HAL)
  include(linux/sd_notify.cmake)  # bins_sd_notify: systemd READY/WATCHDOG (issue 5)
  foreach(sub linux app)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
      add_subdirectory(${sub})
    endif()
  endforeach()
endif()
