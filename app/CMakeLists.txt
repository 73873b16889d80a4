# The commands as a library (the program, and the fuzz targets in fuzz/, run the same code).
# JSON (summary.json, ensemble.json, analysis.json, validate --json) through Debian's
# nlohmann-json3-dev, seen by the commands only.
find_package(nlohmann_json 3 REQUIRED)
add_library(froth_app STATIC dispatch.cpp cmd_generate.cpp cmd_validate.cpp cmd_export.cpp
  cmd_run.cpp cmd_ensemble.cpp cmd_analyze.cpp cmd_bench.cpp cmd_shear.cpp cmd_movie.cpp cmd_sweep.cpp scene.cpp cli.cpp run_dir.cpp json.cpp)
target_include_directories(froth_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(froth_app PUBLIC froth_dynamics froth_analysis froth_geometry Boost::program_options
  PRIVATE froth_warnings nlohmann_json::nlohmann_json)
add_executable(froth main.cpp)
target_link_libraries(froth PRIVATE froth_app froth_warnings)
