# import froth: the pybind11 module _froth and the package around it, in
# <build>/python/froth (PYTHONPATH=<build>/python). Debian's pybind11-dev and python3-dev, for
# Debian's /usr/bin/python3 (numpy, pytest and matplotlib are its packages).
find_package(nlohmann_json 3 REQUIRED)
pybind11_add_module(froth_python froth_module.cpp)
set_target_properties(froth_python PROPERTIES OUTPUT_NAME _froth
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/froth)
target_link_libraries(froth_python PRIVATE froth_app nlohmann_json::nlohmann_json)
# The program an ensemble runs in (command(["ensemble", ...])).
target_compile_definitions(froth_python PRIVATE FROTH_PROGRAM="$<TARGET_FILE:froth>")
add_dependencies(froth_python froth)
configure_file(froth/__init__.py.in ${CMAKE_BINARY_DIR}/python/froth/__init__.py @ONLY)
