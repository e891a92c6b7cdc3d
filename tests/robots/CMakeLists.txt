# Robot-model and agent-policy tests, all through the plugins' C ABI tables.
bis_add_gtest(robots_conformance_test SOURCES
  conformance_test.cc
  model_values_test.cc
  heuristic_human_test.cc
  create_errors_test.cc)
# scara's reproduction of BIS v1.0's SCARA velocity (bis_velocity_quirk).
bis_add_gtest(robots_bis_quirks_test SOURCES scara_bis_velocity_test.cc)
