# The commands as a library (the program, and the fuzz targets in fuzz/, run the same code).
add_library(froth_app STATIC dispatch.cpp cmd_generate.cpp cmd_validate.cpp cmd_export.cpp
  cmd_run.cpp cmd_ensemble.cpp cmd_analyze.cpp cmd_bench.cpp scene.cpp cli.cpp run_dir.cpp)
target_include_directories(froth_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(froth_app PUBLIC froth_dynamics froth_analysis froth_geometry Boost::program_options
  PRIVATE froth_warnings)
add_executable(froth main.cpp)
target_link_libraries(froth PRIVATE froth_app froth_warnings)
