# The froth model (box, arc, froth and its edits with their undo log, generate, stats,
# validate, the named tolerances and assertions), its exact checks behind CGAL (exact/: the
# only sources that include CGAL), and file I/O and exports (io/).
add_library(froth_geometry
  arc.cpp assert.cpp bookkeeping.cpp edit.cpp froth.cpp generate.cpp shear.cpp stats.cpp validate.cpp
  exact/exact_checks.cpp exact/voronoi.cpp exact/arrangement.cpp
  io/atomic_file.cpp io/snapshot.cpp io/export_svg.cpp io/export_vtp.cpp io/export_fe.cpp
  io/export_arr.cpp)
# version.hpp's definitions, written at every build (cmake/version.cmake: the commit changes
# without a new configure).
set(FROTH_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(froth_version_file
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${FROTH_VERSION_CPP}
    -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${FROTH_VERSION_CPP})
target_sources(froth_geometry PRIVATE ${FROTH_VERSION_CPP})
add_dependencies(froth_geometry froth_version_file)
target_include_directories(froth_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(froth_geometry PRIVATE froth_warnings CGAL::CGAL ${HDF5_C_LIBRARIES})
target_include_directories(froth_geometry PRIVATE ${HDF5_C_INCLUDE_DIRS})
if(OpenMP_CXX_FOUND)
  target_link_libraries(froth_geometry PRIVATE OpenMP::OpenMP_CXX)
endif()
