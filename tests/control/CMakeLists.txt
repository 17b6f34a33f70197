# Tests of the generic control engine (src/control): regularizers, active sets, certificate,
# Newton solves on small SPD and singular (ring) problems. No meshes involved.
add_executable(test_control
  test_regularizer.cpp
  test_active_set.cpp
  test_certificate.cpp
  test_lowrank_backend.cpp
  test_kernel.cpp
  test_continuation.cpp
  test_bounds.cpp
  test_new_regularizer.cpp
  test_elastic_net.cpp
  test_updatable_cholesky.cpp
  test_support_model.cpp
)
target_link_libraries(test_control PRIVATE control test_main)
catch_discover_tests(test_control PROPERTIES LABELS control)
