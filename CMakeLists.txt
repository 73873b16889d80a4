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
option(FROTH_ASSERTS "Check the code's invariants with FROTH_ASSERT (geometry/assert.hpp)" OFF)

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
# Assertions in every build but the release one: debug, sanitizers, fuzzing.
if(FROTH_ASSERTS OR FROTH_SANITIZE OR FROTH_FUZZ OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  add_compile_definitions(FROTH_ASSERTS)
endif()

option(FROTH_PYTHON "Build the Python module (import froth; pybind11-dev, python3-dev)" ON)
option(FROTH_PARAVIEW_TESTS "Test the ParaView export in Debian's ParaView (python3-paraview, xvfb)" ON)
if(FROTH_PYTHON)
  # The static libraries go into the module too: position-independent code, without
  # interposition of froth's own functions (calls stay direct, as in the program).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fno-semantic-interposition)
  endif()
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is for (Debian's)")
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "pybind11 not found: install pybind11-dev and python3-dev (scripts/setup/setup.sh "
      "does), or configure with -DFROTH_PYTHON=OFF")
  endif()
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
add_subdirectory(analysis)
add_subdirectory(app)
if(FROTH_PYTHON)
  add_subdirectory(python)
endif()
if(FROTH_FUZZ)
  add_subdirectory(fuzz)
endif()

# cmake --install BUILD [--prefix P]: the program in P/bin, and the scripts it draws its figures
# with in P/share/froth/scripts/plots, where the installed program finds them (app/cli.cpp:
# script_path looks in bin/../share/froth/scripts). The studies' scripts work in the source tree.
install(TARGETS froth RUNTIME DESTINATION bin)
install(DIRECTORY scripts/plots DESTINATION share/froth/scripts
  USE_SOURCE_PERMISSIONS PATTERN "__pycache__" EXCLUDE)

if(FROTH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
