find_package(GTest REQUIRED)
include(GoogleTest)

# bis_add_gtest(<name> SOURCES ... [LIBS ...]): one GoogleTest program whose
# cases ctest runs one by one. Tests may include plugin class headers
# (plugins/<kind>/<name>/<name>.hpp) and the shared helpers in tests/support.
function(bis_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE bis::sdk GTest::gtest GTest::gtest_main
                        GTest::gmock ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/plugins
                             ${PROJECT_SOURCE_DIR}/tests)
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

add_subdirectory(robots)
add_subdirectory(controllers)
if(BIS_BUILD_HOST)
  add_subdirectory(host)
endif()

# Formatting is enforced, not advisory: a violation fails the suite.
find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME format.clang_format
  COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)

# A third-party plugin project builds against the installed package and runs.
if(BIS_BUILD_HOST)
  add_test(NAME example.out_of_tree_plugin
    COMMAND ${PROJECT_SOURCE_DIR}/tests/example/build_example.sh
            ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(example.out_of_tree_plugin PROPERTIES TIMEOUT 300)
endif()
