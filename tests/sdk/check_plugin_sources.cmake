# cmake -DSOURCE_DIR=<repo> -DCHECK=detail|environment -P check_plugin_sources.cmake
# Scans the plugins, the examples and the Python bridge, comments stripped:
#  - detail: no use of the SDK's detail namespace, qualified (bis::detail::,
#    detail::) or not (using namespace, or code reopening namespace
#    bis::detail). Other libraries' detail namespaces (pybind11's
#    py::detail, Boost's uuids::detail) are theirs to keep.
#  - environment: no library reads its configuration from the environment
#    (ABI 1.2 gives it the host's): no getenv, secure_getenv or environ.
if(CHECK STREQUAL "detail")
  set(pattern "(^|[^A-Za-z0-9_])detail([^A-Za-z0-9_]|$)")
  set(what "the SDK's detail namespace is used outside the SDK")
elseif(CHECK STREQUAL "environment")
  set(pattern "(getenv|environ)")
  set(what "a plugin library reads the environment")
else()
  message(FATAL_ERROR "CHECK: expected detail or environment, got '${CHECK}'")
endif()
file(GLOB_RECURSE files
  ${SOURCE_DIR}/plugins/*.cc ${SOURCE_DIR}/plugins/*.hpp
  ${SOURCE_DIR}/plugins/*.h ${SOURCE_DIR}/examples/*.cc
  ${SOURCE_DIR}/examples/*.hpp ${SOURCE_DIR}/python/bridge/*.cc
  ${SOURCE_DIR}/python/bridge/*.hpp)
set(found "")
foreach(f ${files})
  file(STRINGS ${f} lines)
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "//.*$" "" code "${line}")
    string(REPLACE "py::detail::" "" code "${code}")
    string(REPLACE "uuids::detail::" "" code "${code}")
    string(REPLACE "boost/uuid/detail/" "" code "${code}")
    if(code MATCHES "${pattern}")
      file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
      string(APPEND found "\n  ${rel}: ${line}")
    endif()
  endforeach()
endforeach()
list(LENGTH files count)
if(count LESS 20)
  message(FATAL_ERROR "only ${count} files found under ${SOURCE_DIR}: wrong folder?")
endif()
if(found)
  message(FATAL_ERROR "${what}:${found}")
endif()
message(STATUS "${count} plugin, example and bridge files: no ${CHECK} use")
