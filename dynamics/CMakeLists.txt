# The vertex model (model parameters, rates), its integrators (integrate/), topological
# processes and contacts (processes/) and the run driver (run/). No CGAL and no file I/O here.
add_library(froth_dynamics
  model_params.cpp rates.cpp film_pass.cpp flow_pass.cpp
  integrate/integrator.cpp integrate/euler.cpp integrate/heun.cpp integrate/adaptive.cpp
  integrate/multirate.cpp integrate/laplace.cpp
  processes/contact.cpp processes/events.cpp processes/topology.cpp processes/resolve_contact.cpp
  run/run.cpp run/context.cpp run/stages.cpp run/schedule.cpp run/quasistatic.cpp)
target_include_directories(froth_dynamics PUBLIC ${PROJECT_SOURCE_DIR})
find_package(hwy REQUIRED)
target_link_libraries(froth_dynamics PUBLIC froth_geometry PRIVATE froth_warnings hwy::hwy)
# Vector lanes must round like the scalar reference: no fused multiply-adds (film_pass.hpp).
set_source_files_properties(film_pass.cpp flow_pass.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
if(OpenMP_CXX_FOUND)
  target_link_libraries(froth_dynamics PUBLIC OpenMP::OpenMP_CXX)
endif()
