# Thin command-line front ends over the library modules.
add_executable(madcones
  madcones/main.cpp
  madcones/run.cpp
  madcones/result_files.cpp
)
target_include_directories(madcones PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(madcones PRIVATE problems io control fem CLI11::CLI11)
target_include_directories(madcones PRIVATE ${PROJECT_BINARY_DIR}/generated)

# The picture renderer (Python, Debian's h5py + matplotlib), beside the executables so the
# madcones app finds it.
configure_file(${PROJECT_SOURCE_DIR}/scripts/madcones_render.py ${CMAKE_CURRENT_BINARY_DIR}/madcones-render COPYONLY)

add_executable(madcones-inspect inspect/main.cpp)
target_link_libraries(madcones-inspect PRIVATE io CLI11::CLI11)

# Research workflows (doc/study.md): mesh-independence studies; plots by a Python helper beside it.
add_executable(madcones-study study/main.cpp)
target_include_directories(madcones-study PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(madcones-study PRIVATE study problems io control fem CLI11::CLI11)
configure_file(${PROJECT_SOURCE_DIR}/scripts/madcones_study_plot.py ${CMAKE_CURRENT_BINARY_DIR}/madcones-study-plot COPYONLY)
