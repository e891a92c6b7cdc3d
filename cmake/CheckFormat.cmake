# Fails when any C/C++ source of the project differs from .clang-format.
file(GLOB_RECURSE sources
  ${SOURCE_DIR}/platform/*.h ${SOURCE_DIR}/platform/*.hpp ${SOURCE_DIR}/platform/*.cc
  ${SOURCE_DIR}/plugins/*.hpp ${SOURCE_DIR}/plugins/*.cc
  ${SOURCE_DIR}/tests/*.hpp ${SOURCE_DIR}/tests/*.cc
  ${SOURCE_DIR}/tests/*.h ${SOURCE_DIR}/tests/*.c
  ${SOURCE_DIR}/bench/*.cc ${SOURCE_DIR}/examples/*.hpp ${SOURCE_DIR}/examples/*.cc
  ${SOURCE_DIR}/python/*.cc ${SOURCE_DIR}/fuzz/*.cc)
list(FILTER sources EXCLUDE REGEX "/build[^/]*/")
execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${sources}
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "clang-format violations (run clang-format -i):\n${err}")
endif()
list(LENGTH sources n)
message(STATUS "${n} files formatted")
