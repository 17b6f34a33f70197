add_library(fem
  topology.cpp
  geometry.cpp
  partition.cpp
  refinement.cpp
  components.cpp
  cut_graph.cpp
)
target_include_directories(fem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fem PUBLIC Eigen3::Eigen)
