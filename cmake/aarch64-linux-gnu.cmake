# CMake toolchain for a cross build to 64-bit ARM Linux (a Raspberry Pi 4 running a 64-bit Debian)
# with Debian's cross compiler (apt-get install g++-aarch64-linux-gnu). The C library and libstdc++
# come with the compiler (/usr/aarch64-linux-gnu); the project's dependencies (Eigen, yaml-cpp,
# GeographicLib, nlohmann-json, GoogleTest) from MVP_AARCH64_SYSROOT, a folder of unpacked arm64
# .debs (scripts/cross_aarch64.sh makes it: arm64 dev packages cannot be installed beside the
# host's). Executables run under qemu-aarch64 (CMAKE_CROSSCOMPILING_EMULATOR), so ctest works.
#   cmake -S . -B build/aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake -DMVP_AARCH64_SYSROOT=DIR
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

if(NOT MVP_AARCH64_SYSROOT AND DEFINED ENV{MVP_AARCH64_SYSROOT})
  set(MVP_AARCH64_SYSROOT "$ENV{MVP_AARCH64_SYSROOT}")
endif()
if(NOT MVP_AARCH64_SYSROOT)
  message(FATAL_ERROR "MVP_AARCH64_SYSROOT: expected the folder of unpacked arm64 packages (scripts/cross_aarch64.sh)")
endif()
# try_compile projects see the same variables.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES MVP_AARCH64_SYSROOT)

set(CMAKE_FIND_ROOT_PATH "${MVP_AARCH64_SYSROOT}" /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)   # cmake, python, pkg-config: the host's
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# pkg-config (GeographicLib 2.1 on Debian 12 ships only a .pc file) looks in the sysroot only.
set(ENV{PKG_CONFIG_LIBDIR} "${MVP_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${MVP_AARCH64_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${MVP_AARCH64_SYSROOT}")

# The shared libraries' own dependencies are found in the sysroot at link time.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,-rpath-link,${MVP_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-Wl,-rpath-link,${MVP_AARCH64_SYSROOT}/usr/lib/aarch64-linux-gnu")

set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L "${MVP_AARCH64_SYSROOT}")
