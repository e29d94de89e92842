# Cross toolchain for the flight computer: aarch64-linux-gnu (arm64), Debian 12 multiarch.
# Needs g++-aarch64-linux-gnu and the :arm64 -dev packages (toolchain/setup.sh --cross).
# No CMAKE_SYSROOT: Debian's cross gcc already searches /usr/aarch64-linux-gnu (its libc)
# and /usr/{include,lib}/aarch64-linux-gnu (multiarch -dev packages).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER   aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_STRIP        aarch64-linux-gnu-strip CACHE FILEPATH "")
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# Both roots are needed: /usr/aarch64-linux-gnu alone misses Eigen3 (/usr/share/eigen3/cmake)
# and GTest (/usr/lib/aarch64-linux-gnu/cmake/GTest), and pkg_check_modules would fall back
# to a bare "gpiod". CMAKE_LIBRARY_ARCHITECTURE keeps library lookups in the
# target's multiarch directories, never the host's.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# pkg-config must see only the target's .pc files (plus arch-independent ones).
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")
# ctest runs the cross-built tests through qemu-user (binfmt is not assumed).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
