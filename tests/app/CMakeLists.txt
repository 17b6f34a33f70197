# End-to-end tests of the command-line apps (run as subprocesses).
add_executable(test_app test_cli.cpp test_cli_indices.cpp test_budget_cli.cpp)
target_link_libraries(test_app PRIVATE test_main)
add_dependencies(test_app madcones madcones-inspect)
target_compile_definitions(test_app PRIVATE
  MADCONES_APP="$<TARGET_FILE:madcones>"
  MADCONES_INSPECT="$<TARGET_FILE:madcones-inspect>"
  MADCONES_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  MADCONES_CGAL_MESHES="${MADCONES_CGAL_MESHES}")
catch_discover_tests(test_app PROPERTIES LABELS app)

# Ctrl-C / SIGTERM while results are written: no files left, the signal's exit status.
add_test(NAME "interrupt while writing results leaves no files"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_during_output.sh $<TARGET_FILE:madcones> ${MADCONES_CGAL_MESHES}/cow.off)
set_tests_properties("interrupt while writing results leaves no files" PROPERTIES LABELS app TIMEOUT 120)
