# The vertex model (model parameters, rates), its integrators (integrate/), topological
# processes and contacts (processes/) and the run driver (run/). No CGAL and no file I/O here.
add_library(froth_dynamics
  model_params.cpp rates.cpp integrate/integrator.cpp processes/contact.cpp processes/events.cpp
  processes/topology.cpp run/run.cpp)
target_include_directories(froth_dynamics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(froth_dynamics PUBLIC froth_geometry PRIVATE froth_warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(froth_dynamics PUBLIC OpenMP::OpenMP_CXX)
endif()
