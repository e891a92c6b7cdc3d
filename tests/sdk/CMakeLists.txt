# The SDK's face: what plugins can and cannot reach (not repeated in a
# sanitizer build: they compile or scan sources, nothing runs instrumented).
if(NOT BIS_SANITIZE)
  find_package(Eigen3 REQUIRED NO_MODULE)
  get_target_property(BIS_EIGEN_INCLUDE Eigen3::Eigen
                      INTERFACE_INCLUDE_DIRECTORIES)
  list(GET BIS_EIGEN_INCLUDE 0 BIS_EIGEN_INCLUDE)
  add_test(NAME sdk.raw_output_unreachable
    COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
            -DSDK=${PROJECT_SOURCE_DIR}/platform/include
            -DEIGEN=${BIS_EIGEN_INCLUDE}
            -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/raw_output_probe.cc
            -DPROBES=5 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_compile_fail.cmake)
  add_test(NAME sdk.no_detail_outside_sdk
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCHECK=detail
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_sources.cmake)
  add_test(NAME sdk.libraries_read_no_environment
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DCHECK=environment
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_sources.cmake)
  add_test(NAME sdk.guide_controller_within_20_lines
    COMMAND ${CMAKE_COMMAND}
            -DFILE=${CMAKE_BINARY_DIR}/tests/sdk_guide/my_ssa.cc -DLIMIT=20
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_line_count.cmake)
  set_tests_properties(sdk.raw_output_unreachable sdk.no_detail_outside_sdk
                       sdk.libraries_read_no_environment
                       sdk.guide_controller_within_20_lines
                       PROPERTIES LABELS sdk)
endif()
