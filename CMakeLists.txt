cmake_minimum_required(VERSION 3.20)
project(froth VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FROTH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FROTH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FROTH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(FROTH_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies the sanitizers)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_library(froth_warnings INTERFACE)
target_compile_options(froth_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion)
if(FROTH_SANITIZE OR FROTH_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FROTH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(CGAL 5.5 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(HDF5 REQUIRED COMPONENTS C)
# The fuzz build runs one thread (and clang refuses the orphaned reductions of the step's
# passes, which read captured variables; GCC, the release compiler, takes them).
if(NOT FROTH_FUZZ)
  find_package(OpenMP)
else()
  add_compile_options(-Wno-unknown-pragmas)
endif()

add_subdirectory(geometry)
add_subdirectory(dynamics)
add_subdirectory(app)
if(FROTH_FUZZ)
  add_subdirectory(fuzz)
endif()

if(FROTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
