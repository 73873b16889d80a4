add_executable(froth main.cpp cmd_generate.cpp cmd_validate.cpp cmd_export.cpp cmd_run.cpp scene.cpp cli.cpp)
target_link_libraries(froth PRIVATE froth_dynamics froth_geometry froth_warnings
  Boost::program_options)
