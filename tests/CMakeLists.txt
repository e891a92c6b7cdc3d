find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' precompiled headers: gtest with the SDK's headers, or with the
# host's (cmake/BisPrecompiled.cmake).
bis_define_pch(sdk_tests
  HEADER ${PROJECT_SOURCE_DIR}/tests/support/precompiled_sdk.hpp
  LIBS bis::sdk GTest::gtest)
bis_define_pch(host_tests
  HEADER ${PROJECT_SOURCE_DIR}/tests/support/precompiled_host.hpp
  LIBS bis_host GTest::gtest)

# Reference linear algebra the tests share (tests/support/dense_reference.hpp),
# compiled once rather than in every test that needs a decomposition.
add_library(bis_test_support STATIC support/dense_reference.cc)
target_link_libraries(bis_test_support PUBLIC Eigen3::Eigen)
target_include_directories(bis_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)

# bis_add_gtest(<name> SOURCES ... [LIBS ...]): one GoogleTest program whose
# cases ctest runs one by one. Tests may include plugin class headers
# (plugins/<kind>/<name>/<name>.hpp) and the shared helpers in tests/support.
function(bis_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE bis::sdk GTest::gtest GTest::gtest_main
                        GTest::gmock bis_test_support ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/plugins
                             ${PROJECT_SOURCE_DIR}/tests)
  set_target_properties(${name} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if("bis_host" IN_LIST ARG_LIBS)
    bis_use_pch(${name} host_tests)
  else()
    bis_use_pch(${name} sdk_tests)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

add_subdirectory(robots)
add_subdirectory(controllers)
add_subdirectory(sdk)
if(BIS_BUILD_HOST)
  add_subdirectory(host)
endif()

# Formatting is enforced, not advisory: a violation fails the suite.
find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME format.clang_format
  COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${CLANG_FORMAT}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)

# The project cites only itself: no file outside tests/fixtures names a file
# the repository does not hold (cmake/CheckCitations.cmake has the patterns).
# The second test runs the same check on a fixture that plants two such
# citations and expects both reported, so the check cannot pass vacuously.
add_test(NAME docs.citations
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckCitations.cmake)
add_test(NAME docs.citations_fixture
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/fixtures/citations
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckCitations.cmake)
set_tests_properties(docs.citations docs.citations_fixture
                     PROPERTIES LABELS docs)
set_tests_properties(docs.citations_fixture PROPERTIES
  PASS_REGULAR_EXPRESSION
  "notes.md: The metrics follow [^\n]*\nstart.txt: The start state[^\n]*\n.*2 citations of files outside")

# The include graph fits the layer table of docs/ARCHITECTURE.md: no folder
# includes one its row does not list, no cycle of components in a folder.
find_program(BIS_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(BIS_PYTHON3 NAMES python3 REQUIRED)
add_test(NAME layers.include_graph
  COMMAND ${BIS_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/check_include_layers.py
          ${PROJECT_SOURCE_DIR})
add_test(NAME layers.checker
  COMMAND ${BIS_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/check_include_layers_test.py)
set_tests_properties(layers.include_graph layers.checker PROPERTIES
  LABELS layers TIMEOUT 60)

# The SDK's API reference builds without a single Doxygen warning (every
# public entity documented, no broken reference). Once per configuration:
# not repeated in a sanitizer build.
if(NOT BIS_SANITIZE)
  find_program(BIS_DOXYGEN doxygen REQUIRED)
  add_test(NAME docs.doxygen
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs.sh ${CMAKE_BINARY_DIR}/docs)
  set_tests_properties(docs.doxygen PROPERTIES LABELS docs TIMEOUT 300)
endif()

# The Python module's tests (tests/python, pytest), against the build tree's
# module and bis command; labelled reliability too, for the Python classes
# in a result's identity (an edited class refused on resume, a cached track
# swept again).
if(TARGET bis_python)
  add_test(NAME python.pytest
    COMMAND ${BIS_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python.pytest PROPERTIES
    LABELS "python;reliability" TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;BIS_BINARY=$<TARGET_FILE:bis>;BIS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# Fuzzing: fuzz/run_fuzz.sh builds a libFuzzer target in its own clang
# configuration and runs a bounded number of inputs (ctest -L fuzz); the two
# share that configuration, so they never build at once. Not in
# a BIS_SANITIZE build: the fuzzer is sanitized already, and clang's static
# ASan runtime cannot load plugins built against GCC's.
find_program(BIS_CLANGXX clang++)
if(BIS_BUILD_HOST AND BIS_CLANGXX AND NOT BIS_FUZZ AND NOT BIS_SANITIZE)
  add_test(NAME fuzz.inputs
    COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run_fuzz.sh ${CMAKE_BINARY_DIR}/fuzz
            20000 ${BIS_PLUGIN_OUTPUT_DIR})
  set_tests_properties(fuzz.inputs PROPERTIES TIMEOUT 2400 LABELS fuzz
                       RESOURCE_LOCK bis_fuzz_build)
  # URDF text, for 20 seconds (the build it shares with fuzz.inputs adds
  # the URDF reading's two sources).
  add_test(NAME fuzz.urdf
    COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run_fuzz.sh ${CMAKE_BINARY_DIR}/fuzz
            1000000 ${BIS_PLUGIN_OUTPUT_DIR} urdf)
  set_tests_properties(fuzz.urdf PROPERTIES TIMEOUT 2400 LABELS fuzz
                       RESOURCE_LOCK bis_fuzz_build ENVIRONMENT BIS_FUZZ_SECONDS=20)
endif()

# The Debian package, unpacked, and the CI template for plugin authors run
# from it (tests/package/); the package test also builds the out-of-tree
# example (examples/custom_controller) against the packaged CMake files. Not in a sanitizer build: they test what is
# packaged, which is a release build.
if(BIS_BUILD_HOST AND NOT BIS_SANITIZE)
  add_test(NAME package.deb
    COMMAND ${PROJECT_SOURCE_DIR}/tests/package/check_package.sh
            ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package.deb PROPERTIES TIMEOUT 900 LABELS package
                       FIXTURES_SETUP bis_package)
  add_test(NAME package.ci_template
    COMMAND ${PROJECT_SOURCE_DIR}/tests/package/check_ci_template.sh
            ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package.ci_template PROPERTIES TIMEOUT 600
                       LABELS package FIXTURES_REQUIRED bis_package)
endif()
