find_package(GTest REQUIRED)
add_executable(froth_tests
  geometry/test_arc.cpp geometry/test_bookkeeping.cpp geometry/test_box.cpp geometry/test_shear.cpp geometry/test_edit.cpp geometry/test_froth.cpp geometry/test_generate.cpp geometry/test_validate.cpp
  geometry/test_snapshot.cpp geometry/test_export.cpp app/test_cli.cpp
  dynamics/test_rates.cpp dynamics/test_film_pass.cpp dynamics/test_physics.cpp dynamics/test_topology.cpp
  dynamics/test_contact.cpp dynamics/test_determinism.cpp dynamics/test_golden.cpp dynamics/test_quasistatic.cpp dynamics/test_shear_flow.cpp dynamics/test_schedule.cpp
  dynamics/test_integrator.cpp dynamics/test_euler.cpp dynamics/test_heun.cpp dynamics/test_adaptive.cpp
  dynamics/test_multirate.cpp analysis/test_structure.cpp analysis/test_estimators.cpp
  app/test_run_cli.cpp app/test_run_dir.cpp app/test_shear_cli.cpp app/test_cli_shared.cpp app/test_scene.cpp app/test_every_method.cpp)
find_package(hwy REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(froth_tests PRIVATE froth_app froth_geometry froth_dynamics froth_analysis froth_warnings
  hwy::hwy GTest::gtest_main CGAL::CGAL nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
target_include_directories(froth_tests PRIVATE ${HDF5_C_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(froth_tests PRIVATE
  FROTH_EXE="$<TARGET_FILE:froth>" FROTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(froth_tests froth)
include(GoogleTest)
gtest_discover_tests(froth_tests DISCOVERY_TIMEOUT 60)

if(FROTH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(froth_bench bench/bench_generate.cpp)
  target_link_libraries(froth_bench PRIVATE froth_geometry benchmark::benchmark)
endif()

if(FROTH_BUILD_BENCH)
  add_executable(froth_bench_step bench/bench_step.cpp)
  target_link_libraries(froth_bench_step PRIVATE froth_dynamics benchmark::benchmark)
  add_executable(froth_bench_process bench/bench_process.cpp)
  target_link_libraries(froth_bench_process PRIVATE froth_dynamics benchmark::benchmark)
endif()

# The Python module's suite (tests/python, pytest from Debian's python3-pytest), as a user runs
# it: Debian's python3 with PYTHONPATH at the built package.
if(FROTH_PYTHON)
  add_test(NAME Python.pytest
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(Python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FROTH_EXE=$<TARGET_FILE:froth>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 900)
endif()

# A run's snapshots as a ParaView time series, loaded in Debian's ParaView offscreen
# (tests/paraview; python3-paraview and xvfb, which scripts/setup/setup.sh installs).
if(FROTH_PARAVIEW_TESTS)
  find_program(PVPYTHON pvpython)
  find_program(XVFB Xvfb)
  if(NOT PVPYTHON OR NOT XVFB)
    message(FATAL_ERROR "pvpython or Xvfb not found: install python3-paraview and xvfb "
      "(scripts/setup/setup.sh does), or configure with -DFROTH_PARAVIEW_TESTS=OFF")
  endif()
  add_test(NAME ParaView.series
    COMMAND ${PROJECT_SOURCE_DIR}/tests/paraview/test_series.sh $<TARGET_FILE:froth> ${CMAKE_CURRENT_BINARY_DIR}/paraview_series)
  set_tests_properties(ParaView.series PROPERTIES TIMEOUT 300)
endif()

# froth installed (cmake --install) away from the source tree finds the scripts installed with
# it (share/froth/scripts) and draws the figures of froth analyze.
add_test(NAME Install.AnInstalledFrothDrawsItsFigures
  COMMAND ${PROJECT_SOURCE_DIR}/tests/install/test_install.sh ${CMAKE_BINARY_DIR})
set_tests_properties(Install.AnInstalledFrothDrawsItsFigures PROPERTIES TIMEOUT 300)
