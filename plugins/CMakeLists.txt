# bis_bundled_plugin(<target> SOURCES ...): a first-party plugin, built into
# build/lib/bis/plugins where the host finds it, and installed beside it.
function(bis_bundled_plugin target)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  bis_add_plugin(${target} SOURCES ${ARG_SOURCES}
                 OUTPUT_DIRECTORY ${BIS_PLUGIN_OUTPUT_DIR})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
  install(TARGETS ${target} LIBRARY DESTINATION ${BIS_PLUGIN_INSTALL_DIR})
endfunction()

add_subdirectory(robots)
add_subdirectory(controllers)
add_subdirectory(agents)
