# Instances of the generic engine: the cone placement variants and the non-cone
# source-placement problem that shows the engine is generic.
add_library(problems
  cones/cone_problem.cpp
  cones/closed_surface.cpp
  cones/dirichlet.cpp
)
target_include_directories(problems PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(problems PUBLIC control fem)
