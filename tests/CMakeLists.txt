include(Catch)

# One object library for Catch2's main so each test executable does not recompile it.
add_library(test_main OBJECT test_main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2)
# The main of the executables that also run under mpirun: PETSc initialised around the tests,
# one report from rank 0 (petsc_test_main.cpp).
add_library(petsc_test_main OBJECT petsc_test_main.cpp)
target_link_libraries(petsc_test_main PUBLIC control Catch2::Catch2)

add_subdirectory(fem)
add_subdirectory(control)
add_subdirectory(control_petsc)
add_subdirectory(distributed)
add_subdirectory(problems_source)
add_subdirectory(problems_cones)
add_subdirectory(problems_multires)
add_subdirectory(problems_flattening)
add_subdirectory(app)
add_subdirectory(io_results)
add_subdirectory(study)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
