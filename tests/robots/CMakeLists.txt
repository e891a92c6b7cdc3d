# Robot-model and agent-policy tests, all through the plugins' C ABI tables.
bis_add_gtest(robots_conformance_test SOURCES
  conformance_test.cc
  model_values_test.cc
  heuristic_human_test.cc
  attacker_test.cc
  create_errors_test.cc)
# scara's reproduction of BIS v1.0's SCARA velocity (bis_velocity_quirk).
bis_add_gtest(robots_bis_quirks_test SOURCES scara_bis_velocity_test.cc)
# The control metric of ABI 1.1 (arm4dof's J^T J; none for the others).
bis_add_gtest(robots_control_metric_test SOURCES control_metric_test.cc)

# The URDF robots are driven through the built library (urdf_plugin.hpp).
foreach(t robots_conformance_test robots_control_metric_test)
  add_dependencies(${t} bis_robot_urdf)
  target_compile_definitions(${t} PRIVATE
    BIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BIS_URDF_PLUGIN="$<TARGET_FILE:bis_robot_urdf>")
  target_link_libraries(${t} PRIVATE ${CMAKE_DL_LIBS})
endforeach()

# The URDF path against the built-in arm4dof and against KDL.
bis_add_gtest(robots_urdf_test SOURCES urdf_test.cc LIBS bis_urdf_model
              ${CMAKE_DL_LIBS})
add_dependencies(robots_urdf_test bis_robot_urdf)
target_compile_definitions(robots_urdf_test PRIVATE
  BIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BIS_URDF_PLUGIN="$<TARGET_FILE:bis_robot_urdf>")

# URDF files that must be refused, not read wrong or crash on (ctest -L
# reliability): bad values, loops, long names, deep nesting.
bis_add_gtest(robots_urdf_reliability_test SOURCES urdf_reliability_test.cc
              LIBS bis_urdf_model LABELS reliability)
target_compile_definitions(robots_urdf_reliability_test PRIVATE
  BIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
