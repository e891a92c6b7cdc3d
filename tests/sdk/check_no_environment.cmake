# cmake -DSOURCE_DIR=<repo> -P check_no_environment.cmake
# No plugin library reads its configuration from the environment (ABI 1.2
# gives it the host's configuration): no getenv/secure_getenv/environ in
# plugins/ or the Python bridge.
file(GLOB_RECURSE files ${SOURCE_DIR}/plugins/*.cc ${SOURCE_DIR}/plugins/*.hpp
     ${SOURCE_DIR}/plugins/*.h ${SOURCE_DIR}/python/bridge/*.cc)
set(found "")
foreach(f ${files})
  file(STRINGS ${f} lines REGEX "getenv|environ")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "//.*$" "" code "${line}")
    if(code MATCHES "(getenv|environ)")
      file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
      string(APPEND found "\n  ${rel}: ${line}")
    endif()
  endforeach()
endforeach()
list(LENGTH files count)
if(count LESS 20)
  message(FATAL_ERROR "only ${count} files under ${SOURCE_DIR}: wrong folder?")
endif()
if(found)
  message(FATAL_ERROR "a plugin library reads the environment:${found}")
endif()
message(STATUS "${count} plugin and bridge files read no environment")
