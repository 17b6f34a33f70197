# The study library (levels, cone matching, rates, study file) and the madcones-study app.
add_executable(test_study
  test_levels.cpp
  test_matching_rates.cpp
  test_level_study.cpp
  test_regularizer_comparison.cpp
)
target_link_libraries(test_study PRIVATE study io test_main)
catch_discover_tests(test_study PROPERTIES LABELS study)

add_executable(test_study_app test_study_cli.cpp)
target_link_libraries(test_study_app PRIVATE test_main)
add_dependencies(test_study_app madcones-study)
target_compile_definitions(test_study_app PRIVATE
  MADCONES_STUDY_APP="$<TARGET_FILE:madcones-study>"
  MADCONES_CGAL_MESHES="${MADCONES_CGAL_MESHES}")
catch_discover_tests(test_study_app PROPERTIES LABELS "study;app")
