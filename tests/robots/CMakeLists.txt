# Robot-model and agent-policy tests, all through the plugins' C ABI tables.
bis_add_gtest(robots_conformance_test SOURCES
  conformance_test.cc
  model_values_test.cc
  heuristic_human_test.cc
  create_errors_test.cc)
# scara's reproduction of BIS v1.0's SCARA velocity (bis_velocity_quirk).
bis_add_gtest(robots_bis_quirks_test SOURCES scara_bis_velocity_test.cc)
# The control metric of ABI 1.1 (arm4dof's J^T J; none for the others).
bis_add_gtest(robots_control_metric_test SOURCES control_metric_test.cc)
