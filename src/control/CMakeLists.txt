# The generic measure-space optimal control engine. Knows nothing of meshes or cones; depends
# on no other project module (only Eigen, CHOLMOD and PETSc).
add_library(control
  regularizer.cpp elastic_net.cpp
  control_problem.cpp
  active_set.cpp
  certificate.cpp
  kernel_mode.cpp
  reduced_system.cpp
  cholmod_backend.cpp
  lowrank_backend.cpp
  eigen_backend.cpp
  petsc_session.cpp
  petsc_backend.cpp
  petsc_ksp_defaults.cpp
  petsc_state_factor.cpp
  graph_partition.cpp
  distributed_layout.cpp natural_order.cpp
  distributed_responses.cpp
  distributed_active_point.cpp
  semismooth_newton.cpp
  state_solve.cpp
  state_operator.cpp
  updatable_cholesky.cpp
  support_problem.cpp
  atom_responses.cpp
  support_model.cpp
  active_point_session.cpp
  active_point.cpp
  backend_factory.cpp
)
target_include_directories(control PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(control PUBLIC Eigen3::Eigen suitesparse::cholmod PkgConfig::PETSC MPI::MPI_C)
