# Research workflows over the cone solver: mesh-independence studies and λ sweeps (doc/study.md).
add_library(study
  study_geometry.cpp
  level_hierarchy.cpp
  cone_matching.cpp
  convergence_rate.cpp
  solve_record.cpp
  solve_mesh.cpp
  level_study.cpp
  lambda_sweep.cpp
  regularizer_comparison.cpp
  study_file.cpp
  study_table.cpp
)
target_include_directories(study PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(study PUBLIC problems control fem io)
