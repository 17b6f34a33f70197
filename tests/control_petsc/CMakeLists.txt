# The PETSc linear-solver backend against the CHOLMOD and Eigen backends, serially and on two
# MPI ranks. Main: petsc_test_main (PETSc initialised before and finalised after the tests).
# Tests are registered by hand (not catch_discover_tests) because one of them runs under
# mpirun.
add_executable(test_control_petsc test_petsc_backend.cpp test_petsc_state_factor.cpp)
target_link_libraries(test_control_petsc PRIVATE control petsc_test_main)

if(NOT MPIEXEC_EXECUTABLE)
  find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun REQUIRED)
endif()
if(NOT MPIEXEC_NUMPROC_FLAG)
  set(MPIEXEC_NUMPROC_FLAG -n)
endif()

add_test(NAME control_petsc_serial COMMAND test_control_petsc)
set_tests_properties(control_petsc_serial PROPERTIES
  LABELS "control;petsc"
  ENVIRONMENT "MADCONES_TEST_EXPECTED_RANKS=1"
  TIMEOUT 300)

add_test(NAME control_petsc_mpi2
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:test_control_petsc>
          --use-colour no)
set_tests_properties(control_petsc_mpi2 PROPERTIES
  LABELS "control;petsc"
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;MADCONES_TEST_EXPECTED_RANKS=2"
  TIMEOUT 300
  PROCESSORS 2)
