# Instances of the generic engine: the cone placement variants and the non-cone
# source-placement problem that shows the engine is generic.
add_library(problems
  cones/cone_problem.cpp
  cones/closed_surface.cpp
  cones/dirichlet.cpp
  cones/free_boundary.cpp
  cones/cone_extraction.cpp
  cones/cone_merging.cpp
  cones/cone_solver.cpp
  cones/variant_factory.cpp
  cones/feature_size.cpp
  cones/cone_file.cpp
  cones/results_file.cpp
  cones/component_results_file.cpp
  cones/naive_l1_foil.cpp
  cones/mesh_hierarchy.cpp cones/multires.cpp
  cones/rms_log_scale.cpp cones/removal_model.cpp cones/cone_budget.cpp cones/cone_budget_file.cpp
  cones/reweighting.cpp
  cones/distributed_cones.cpp
  cones/distributed_cone_solver.cpp
  flattening/cone_layout.cpp flattening/flattening.cpp flattening/flattening_file.cpp flattening/scale_factor.cpp flattening/discrete_conformal.cpp flattening/untangle.cpp
  source_placement.cpp
)
target_include_directories(problems PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(problems PUBLIC control fem io)
target_link_libraries(problems PRIVATE OpenMeshCore OpenMeshTools)
add_subdirectory(study)
