# Measurements of froths and runs (MODEL.md §5): observables by side number. Plain types;
# depends on the froth model only.
add_library(froth_analysis structure.cpp estimators.cpp scaling.cpp)
target_include_directories(froth_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(froth_analysis PUBLIC froth_geometry PRIVATE froth_warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(froth_analysis PRIVATE OpenMP::OpenMP_CXX)
endif()
