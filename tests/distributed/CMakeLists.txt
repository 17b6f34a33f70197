# The mesh distributed over MPI ranks (fem/mesh_distribution, control/graph_partition):
# serially and on two ranks, against the serial assembly on libcgal-demo meshes; and the
# distributed active-point solver on those meshes' cone problems against the serial solver.
# And io::Hdf5File's parallel row writes (HDF5 through MPI-IO).
add_executable(test_distributed test_mesh_distribution.cpp test_distributed_cones.cpp test_parallel_hdf5.cpp test_natural_order.cpp)
target_link_libraries(test_distributed PRIVATE problems fem io control petsc_test_main)
target_compile_definitions(test_distributed PRIVATE MADCONES_CGAL_MESHES="${MADCONES_CGAL_MESHES}")

add_test(NAME distributed_serial COMMAND test_distributed)
set_tests_properties(distributed_serial PROPERTIES LABELS "distributed;petsc" TIMEOUT 300)
add_test(NAME distributed_mpi2
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:test_distributed> --use-colour no)
set_tests_properties(distributed_mpi2 PROPERTIES
  LABELS "distributed;petsc"
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  TIMEOUT 300
  PROCESSORS 2)
