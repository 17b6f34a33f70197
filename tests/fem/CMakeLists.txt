add_executable(test_fem
  test_topology.cpp
  test_geometry.cpp
  test_refinement.cpp
  test_cgal_meshes.cpp
  test_poisson_convergence.cpp
  test_components.cpp
  test_cut_graph.cpp
)
target_link_libraries(test_fem PRIVATE fem io test_main)
target_compile_definitions(test_fem PRIVATE MADCONES_CGAL_MESHES="${MADCONES_CGAL_MESHES}")
# Gmsh (sphere/disc generation) leaks inside its mesher; the suppressions only matter in
# sanitizer builds.
catch_discover_tests(test_fem PROPERTIES LABELS fem
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
