# Cross-compiling for 64-bit Windows with Debian's mingw-w64 (packages g++-mingw-w64-x86-64-posix,
# binutils-mingw-w64-x86-64). The -posix compilers: the default and -win32 ones have no std::thread
# or std::mutex. Used by the win64 preset (the FMU binaries), SUNDIALS' cross build and the wine tests.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(FLM_MINGW_TRIPLE x86_64-w64-mingw32)

set(CMAKE_C_COMPILER ${FLM_MINGW_TRIPLE}-gcc-posix)
set(CMAKE_CXX_COMPILER ${FLM_MINGW_TRIPLE}-g++-posix)
set(CMAKE_RC_COMPILER ${FLM_MINGW_TRIPLE}-windres)
set(CMAKE_AR ${FLM_MINGW_TRIPLE}-gcc-ar-posix CACHE FILEPATH "archiver")
set(CMAKE_RANLIB ${FLM_MINGW_TRIPLE}-gcc-ranlib-posix CACHE FILEPATH "ranlib")

# Libraries and headers for the target only from the mingw sysroot and the prefixes given in
# CMAKE_PREFIX_PATH/CMAKE_FIND_ROOT_PATH (SUNDIALS built for Windows); programs from the host.
list(APPEND CMAKE_FIND_ROOT_PATH /usr/${FLM_MINGW_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Eigen is header-only and platform-neutral: the host's Debian headers serve the target too.
set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake package (header-only, from the host)")

# Test programs run under wine (ctest, try_run).
set(CMAKE_CROSSCOMPILING_EMULATOR wine)
