# bis_add_plugin(<target> SOURCES <files...> [OUTPUT_DIRECTORY <dir>])
#
# Builds a bis plugin: a shared library loaded at run time that exports only
# its `bis_plugin_library` entry symbol. Used by the bundled plugins and, from
# the installed package, by third-party plugins.
function(bis_add_plugin target)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(NOT TARGET bis::sdk)
    message(FATAL_ERROR "bis_add_plugin: bis::sdk not found (find_package(bis))")
  endif()
  target_link_libraries(${target} PRIVATE bis::sdk)
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  endif()
endfunction()
