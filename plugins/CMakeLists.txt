# bis_bundled_plugin(<target> SOURCES ...): a first-party plugin, built into
# build/lib/bis/plugins where the host finds it, and installed beside it.
function(bis_bundled_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  bis_add_plugin(${target} SOURCES ${ARG_SOURCES}
                 OUTPUT_DIRECTORY ${BIS_PLUGIN_OUTPUT_DIR})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
  install(TARGETS ${target} LIBRARY DESTINATION ${BIS_PLUGIN_INSTALL_DIR})
  set_property(GLOBAL APPEND PROPERTY BIS_BUNDLED_PLUGINS ${target})
endfunction()

add_subdirectory(robots)
add_subdirectory(controllers)
add_subdirectory(agents)

# One target that builds every bundled plugin (tests depend on it).
get_property(bis_bundled GLOBAL PROPERTY BIS_BUNDLED_PLUGINS)
add_custom_target(bis_all_plugins)
add_dependencies(bis_all_plugins ${bis_bundled})
