# Mesh input/output. Depends on fem for the SurfaceMesh container and Topology queries.
add_library(io
  read_mesh.cpp
  read_off.cpp
  read_obj.cpp
  read_openmesh.cpp
  read_msh.cpp
  openmesh_raw_importer.cpp
  openmesh_log_capture.cpp
  text_lines.cpp
  mesh_format.cpp
  validate_mesh.cpp
  write_mesh.cpp write_uv_obj.cpp
  atomic_output.cpp
  gmsh_session.cpp
  gmsh_triangles.cpp
  gmsh_shapes.cpp
  hdf5_file.cpp xdmf_writer.cpp msh_views.cpp
  output_set.cpp
  vertex_data.cpp
  vertex_numbering.cpp
  ply_check.cpp
  msh_check.cpp
)
target_include_directories(io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(io PUBLIC fem PRIVATE OpenMeshCore gmsh::gmsh PkgConfig::HDF5)
