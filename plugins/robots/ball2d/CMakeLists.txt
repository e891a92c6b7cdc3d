bis_bundled_plugin(bis_robot_ball2d SOURCES plugin.cc)
