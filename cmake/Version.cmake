# Provenance compiled into the binaries: project version and the git commit the build was
# configured from (re-run cmake to refresh it; "unknown" outside a git checkout).
find_package(Git QUIET)
set(MADCONES_GIT_HASH "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE _hash OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
  if(_rc EQUAL 0)
    set(MADCONES_GIT_HASH "${_hash}")
  endif()
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/madcones/version.hpp @ONLY)
