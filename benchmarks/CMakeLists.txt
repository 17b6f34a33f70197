# (targets are added as the module grows)
add_executable(source_placement_levels source_placement_levels.cpp)
target_link_libraries(source_placement_levels PRIVATE problems io)
# Performance benchmarks (programs, not tests; see doc/benchmarks.md).
add_executable(bench_mesh_io bench_mesh_io.cpp)
target_link_libraries(bench_mesh_io PRIVATE io fem)
add_executable(bench_backends bench_backends.cpp)
target_link_libraries(bench_backends PRIVATE problems io control fem)
target_compile_definitions(bench_backends PRIVATE MADCONES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  MADCONES_CGAL_MESHES_DIR="${MADCONES_CGAL_MESHES}")
add_executable(bench_block_solve bench_block_solve.cpp)
target_link_libraries(bench_block_solve PRIVATE control io fem)
