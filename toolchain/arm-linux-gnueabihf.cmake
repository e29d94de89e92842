# Cross toolchain for the flight computer: arm-linux-gnueabihf (armhf), Debian 12 multiarch.
# Needs g++-arm-linux-gnueabihf and the :armhf -dev packages (toolchain/setup.sh --cross).
# No CMAKE_SYSROOT: Debian's cross gcc already searches /usr/arm-linux-gnueabihf (its libc)
# and /usr/{include,lib}/arm-linux-gnueabihf (multiarch -dev packages).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER   arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
set(CMAKE_STRIP        arm-linux-gnueabihf-strip CACHE FILEPATH "")
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
# Both roots are needed: /usr/arm-linux-gnueabihf alone misses Eigen3 (/usr/share/eigen3/cmake)
# and GTest (/usr/lib/arm-linux-gnueabihf/cmake/GTest), and pkg_check_modules would fall back
# to a bare "gpiod". CMAKE_LIBRARY_ARCHITECTURE keeps library lookups in the
# target's multiarch directories, never the host's.
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# pkg-config must see only the target's .pc files (plus arch-independent ones).
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/arm-linux-gnueabihf/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
# ctest runs the cross-built tests through qemu-user (binfmt is not assumed).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm -L /usr/arm-linux-gnueabihf)
# Note: g++ warns (-Wpsabi) about the GCC 7.1 ABI change for some aggregates;
# the top CMakeLists adds -Wno-psabi for CMAKE_SYSTEM_PROCESSOR arm.
