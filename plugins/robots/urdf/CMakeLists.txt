# URDF arms: urdfdom parses the files, KDL (with kdl_parser) gives the chain
# and the joint-space inertia; the per-frame kinematics are the model's own
# (urdf_arm.hpp says why). Debian: liburdfdom-dev, liborocos-kdl-dev,
# libkdl-parser-dev (kdl_parser's CMake files expect ROS's ament, so its
# library is found directly).
find_library(BIS_URDFDOM_MODEL urdfdom_model REQUIRED)
find_library(BIS_CONSOLE_BRIDGE console_bridge REQUIRED)
find_library(BIS_KDL orocos-kdl REQUIRED)
find_library(BIS_KDL_PARSER kdl_parser REQUIRED)
find_path(BIS_URDFDOM_INCLUDE urdf_parser/urdf_parser.h REQUIRED)
find_path(BIS_KDL_PARSER_INCLUDE kdl_parser/kdl_parser.hpp REQUIRED)
# tinyxml2 (libtinyxml2-dev, which kdl_parser depends on): the structure is
# checked with it before urdfdom's recursive parser reads the file.
find_library(BIS_TINYXML2 tinyxml2 REQUIRED)
find_path(BIS_TINYXML2_INCLUDE tinyxml2.h REQUIRED)

# The model, shared by the plugin and the tests (which drive it in-process).
add_library(bis_urdf_model STATIC urdf_chain.cc urdf_structure.cc urdf_arm.cc)
set_target_properties(bis_urdf_model PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(bis_urdf_model PUBLIC ${PROJECT_SOURCE_DIR}/plugins)
target_include_directories(bis_urdf_model SYSTEM PUBLIC ${BIS_URDFDOM_INCLUDE}
                           ${BIS_KDL_PARSER_INCLUDE} ${BIS_TINYXML2_INCLUDE})
target_link_libraries(bis_urdf_model PUBLIC bis::sdk ${BIS_KDL_PARSER}
                      ${BIS_KDL} ${BIS_URDFDOM_MODEL} ${BIS_CONSOLE_BRIDGE}
                      ${BIS_TINYXML2})

bis_bundled_plugin(bis_robot_urdf SOURCES plugin.cc)
target_link_libraries(bis_robot_urdf PRIVATE bis_urdf_model ${CMAKE_DL_LIBS})
target_compile_definitions(bis_robot_urdf PRIVATE
  BIS_ROBOTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}/robots")

# The bundled descriptions, beside an installed library's share/bis.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bis/robots
        FILES_MATCHING PATTERN "*.urdf")
