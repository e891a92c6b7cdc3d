# three.js for the 3-D view of `bis replay`: the npm package `three`, pinned
# at an exact version in web/package.json (and web/package-lock.json), is
# fetched into web/node_modules by scripts/install-deps.sh (`npm ci`). The
# build embeds two of its files in the host library (bis_embed_web(target)),
# so the page bis writes stays one offline file and nothing is fetched when
# it is opened. 0.160.0: its build/three.module.min.js is self-contained
# (later versions import a three.core.js beside it) and its
# OrbitControls imports the bare specifier 'three', which the page's import
# map resolves.
set(BIS_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
set(BIS_THREE_DIR ${BIS_WEB_DIR}/node_modules/three)
set(BIS_THREE_MODULE ${BIS_THREE_DIR}/build/three.module.min.js)
set(BIS_ORBIT_CONTROLS ${BIS_THREE_DIR}/examples/jsm/controls/OrbitControls.js)
foreach(f ${BIS_THREE_MODULE} ${BIS_ORBIT_CONTROLS} ${BIS_THREE_DIR}/package.json)
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} is missing: run scripts/install-deps.sh (it fetches the pinned three.js into web/node_modules)")
  endif()
endforeach()
file(READ ${BIS_WEB_DIR}/package.json bis_web_package)
string(JSON BIS_THREE_PINNED GET "${bis_web_package}" dependencies three)
file(READ ${BIS_THREE_DIR}/package.json bis_three_package)
string(JSON BIS_THREE_VERSION GET "${bis_three_package}" version)
if(NOT BIS_THREE_VERSION STREQUAL BIS_THREE_PINNED)
  message(FATAL_ERROR "web/node_modules holds three ${BIS_THREE_VERSION} but web/package.json pins ${BIS_THREE_PINNED}: run scripts/install-deps.sh (it fetches the pinned three.js into web/node_modules)")
endif()
# A new pin or another installed version configures again (and is checked).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${BIS_WEB_DIR}/package.json ${BIS_THREE_DIR}/package.json)

# The project's own scripts, web/src/NAME.js, are embedded the same way,
# each behind NAME_js() (report/web_assets.h); a new file needs its
# declaration there and its name here.
set(BIS_WEB_SCRIPTS ${BIS_WEB_DIR}/src/replay_player.js
                    ${BIS_WEB_DIR}/src/replay_viewer.js)

# bis_add_web_assets(<name>): a static library of report/web_assets.cc and
# the generated source of its byte arrays (in the build folder).
function(bis_add_web_assets name)
  set(src ${PROJECT_SOURCE_DIR}/platform/src)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/report/web_assets_data.cc)
  set(script ${PROJECT_SOURCE_DIR}/cmake/EmbedWebAssets.cmake)
  # A list in one -D argument: its semicolons are the list's.
  string(REPLACE ";" "|" scripts "${BIS_WEB_SCRIPTS}")
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DTHREE_MODULE=${BIS_THREE_MODULE}
            -DORBIT_CONTROLS=${BIS_ORBIT_CONTROLS} -DSCRIPTS=${scripts}
            -DVERSION=${BIS_THREE_VERSION} -DOUT=${out} -P ${script}
    DEPENDS ${BIS_THREE_MODULE} ${BIS_ORBIT_CONTROLS} ${BIS_WEB_SCRIPTS}
            ${BIS_THREE_DIR}/package.json ${script}
    COMMENT "Embedding three.js ${BIS_THREE_VERSION} and web/src"
    VERBATIM)
  add_library(${name} STATIC ${src}/report/web_assets.cc ${out})
  target_include_directories(${name} PUBLIC ${src})
endfunction()
