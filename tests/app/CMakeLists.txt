# End-to-end tests of the command-line apps (run as subprocesses).
add_executable(test_app test_cli.cpp test_cli_indices.cpp test_budget_cli.cpp test_components_cli.cpp test_flatten_cli.cpp)
# OpenMesh: the flattening's OBJ is read back by a library that is not ours.
# io: a test reads results files back with io::Hdf5File.
target_link_libraries(test_app PRIVATE test_main OpenMeshCore io)
# madcones-study too: the doc tests below run it (and madcones-render / madcones-study-plot,
# scripts that configure puts beside the executables).
add_dependencies(test_app madcones madcones-inspect madcones-study madcones-flatten)
target_compile_definitions(test_app PRIVATE
  MADCONES_APP="$<TARGET_FILE:madcones>"
  MADCONES_INSPECT="$<TARGET_FILE:madcones-inspect>"
  MADCONES_FLATTEN="$<TARGET_FILE:madcones-flatten>"
  MADCONES_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  MADCONES_CGAL_MESHES="${MADCONES_CGAL_MESHES}")
catch_discover_tests(test_app PROPERTIES LABELS app)

# Ctrl-C / SIGTERM while results are written: no files left, the signal's exit status.
add_test(NAME "interrupt while writing results leaves no files"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_during_output.sh $<TARGET_FILE:madcones> ${MADCONES_CGAL_MESHES}/cow.off)
set_tests_properties("interrupt while writing results leaves no files" PROPERTIES LABELS app TIMEOUT 120)

# Docs that drift: every shell command of README.md, doc/*.md, doc/tutorials/*.md and of the
# --help "Examples:" footers that names a libcgal-demo mesh (or a study geometry, or the output
# of such a command) runs as shown; every long option of the apps' --help is in doc/cli.md or
# doc/study.md. Both run the built apps from $<TARGET_FILE_DIR:madcones>.
add_test(NAME "documented commands run as shown"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_commands.py
                 $<TARGET_FILE_DIR:madcones> ${MADCONES_CGAL_MESHES} ${PROJECT_SOURCE_DIR})
set_tests_properties("documented commands run as shown" PROPERTIES LABELS app TIMEOUT 300)
add_test(NAME "every command-line option is documented"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli_options_documented.py
                 $<TARGET_FILE_DIR:madcones> ${MADCONES_CGAL_MESHES} ${PROJECT_SOURCE_DIR})
set_tests_properties("every command-line option is documented" PROPERTIES LABELS app TIMEOUT 60)
# One record per option: every option of `madcones --help` is in /parameters with the default --help shows.
add_test(NAME "every madcones option is recorded in /parameters with its default"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/parameters_cover_options.py $<TARGET_FILE_DIR:madcones> ${MADCONES_CGAL_MESHES})
set_tests_properties("every madcones option is recorded in /parameters with its default" PROPERTIES LABELS app TIMEOUT 60)
# ParaView (Debian's python3-paraview, imported by /usr/bin/python3) opens the results .xdmf by
# ./, absolute and relative names, and the bare name through its Xdmf2 reader; the bare name
# through OpenDataFile is ParaView 5.11's known failure (doc/results-file.md). Skipped (77)
# with a message when paraview.simple is not importable.
add_test(NAME "ParaView opens the results .xdmf by every documented name"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/paraview_xdmf.py
                 $<TARGET_FILE:madcones> ${MADCONES_CGAL_MESHES} ${PROJECT_SOURCE_DIR})
set_tests_properties("ParaView opens the results .xdmf by every documented name" PROPERTIES
                     LABELS app TIMEOUT 300 SKIP_RETURN_CODE 77)

# madcones under mpirun -n 2 with --solver pdap --backend petsc (doc/distributed.md): the
# serial optimum and cones, rank 0 alone writes and prints, bad input exits cleanly.
if(NOT MPIEXEC_EXECUTABLE)
  find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun REQUIRED)
endif()
add_test(NAME "madcones on two MPI ranks: the serial pdap optimum, one report, clean errors"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi_two_ranks.py
                 ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:madcones> ${MADCONES_CGAL_MESHES})
set_tests_properties("madcones on two MPI ranks: the serial pdap optimum, one report, clean errors" PROPERTIES
  LABELS "app;petsc" TIMEOUT 600 PROCESSORS 2)
