add_executable(test_io_results
  test_hdf5_file.cpp
  test_xdmf.cpp
  test_msh_views.cpp
  test_h5py.cpp
)
target_link_libraries(test_io_results PRIVATE io test_main Catch2::Catch2 gmsh::gmsh)
catch_discover_tests(test_io_results PROPERTIES LABELS io)
