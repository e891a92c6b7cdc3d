# Robot-model and agent-policy tests, all through the plugins' C ABI tables.
bis_add_gtest(robots_conformance_test SOURCES
  conformance_test.cc
  model_values_test.cc
  heuristic_human_test.cc
  create_errors_test.cc)
