add_library(froth_geometry
  arc.cpp froth.cpp generate.cpp voronoi.cpp validate.cpp exact_checks.cpp stats.cpp
  atomic_file.cpp snapshot.cpp export_svg.cpp export_vtp.cpp export_fe.cpp export_arr.cpp)
target_include_directories(froth_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(froth_geometry PRIVATE froth_warnings CGAL::CGAL ${HDF5_C_LIBRARIES})
target_include_directories(froth_geometry PRIVATE ${HDF5_C_INCLUDE_DIRS})
if(OpenMP_CXX_FOUND)
  target_link_libraries(froth_geometry PRIVATE OpenMP::OpenMP_CXX)
endif()
