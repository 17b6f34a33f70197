add_library(fem
  topology.cpp
  geometry.cpp
  partition.cpp
  refinement.cpp
  components.cpp
  cut_graph.cpp
  mesh_distribution.cpp
)
target_include_directories(fem PUBLIC ${PROJECT_SOURCE_DIR}/src)
# MPI only for mesh_distribution (rank 0 sends each rank its part of a mesh).
# MPI's C interface only: Open MPI's mpi.h would otherwise declare its deprecated C++ bindings,
# which need libmpi_cxx (PETSc's headers define the same two macros).
target_link_libraries(fem PUBLIC Eigen3::Eigen MPI::MPI_C)
target_compile_definitions(fem PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
