# Thin command-line front ends over the library modules.
add_executable(madcones
  madcones/main.cpp
  madcones/run.cpp
  madcones/result_files.cpp
)
target_include_directories(madcones PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(madcones PRIVATE problems io control fem CLI11::CLI11)
