add_executable(test_problems_multires
  test_mesh_hierarchy.cpp
  test_multires_solve.cpp
)
target_link_libraries(test_problems_multires PRIVATE problems io test_main)
target_include_directories(test_problems_multires PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(test_problems_multires PRIVATE MADCONES_CGAL_MESHES="${MADCONES_CGAL_MESHES}")
catch_discover_tests(test_problems_multires PROPERTIES LABELS cones)

# Not a test: the measurements of doc/multires.md (schedule choices, hierarchy statistics).
add_executable(multires_schedules multires_schedules.cpp)
target_link_libraries(multires_schedules PRIVATE problems io control)
