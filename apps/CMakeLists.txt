# Thin command-line front ends over the library modules.

# What every app shares beyond header-only helpers: the --version text (library versions).
add_library(app_common STATIC common/version_text.cpp common/flattening_report.cpp common/uv_pictures.cpp)
target_include_directories(app_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(app_common PUBLIC problems io control CLI11::CLI11 gmsh::gmsh PkgConfig::HDF5 OpenMeshCore)

add_executable(madcones
  madcones/main.cpp
  madcones/run.cpp
  madcones/result_files.cpp
  madcones/component_run.cpp
  madcones/distributed_run.cpp
  madcones/distributed_fields.cpp
  madcones/option_table.cpp
)
target_include_directories(madcones PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(madcones PRIVATE app_common problems io control fem CLI11::CLI11)
target_include_directories(madcones PRIVATE ${PROJECT_BINARY_DIR}/generated)

# The picture renderer (Python, Debian's h5py + matplotlib), beside the executables so the
# madcones app finds it.
# @PROJECT_VERSION@ and @MADCONES_GIT_HASH@ are filled in for --version.
configure_file(${PROJECT_SOURCE_DIR}/scripts/madcones_render.py ${CMAKE_CURRENT_BINARY_DIR}/madcones-render @ONLY)

add_executable(madcones-inspect inspect/main.cpp)
target_link_libraries(madcones-inspect PRIVATE app_common io CLI11::CLI11)

# Research workflows (doc/study.md): mesh-independence studies; plots by a Python helper beside it.
add_executable(madcones-study study/main.cpp)
target_include_directories(madcones-study PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(madcones-study PRIVATE app_common study problems io control fem CLI11::CLI11)
configure_file(${PROJECT_SOURCE_DIR}/scripts/madcones_study_plot.py ${CMAKE_CURRENT_BINARY_DIR}/madcones-study-plot @ONLY)

# The flattening of a mesh with a given cone list (doc/flattening.md), and the renderer of its
# two pictures (Python, from the UV OBJ), which madcones --output uses too.
add_executable(madcones-flatten flatten/main.cpp)
target_include_directories(madcones-flatten PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(madcones-flatten PRIVATE app_common problems io fem CLI11::CLI11)
configure_file(${PROJECT_SOURCE_DIR}/scripts/madcones_render_uv.py ${CMAKE_CURRENT_BINARY_DIR}/madcones-render-uv @ONLY)
