bis_bundled_plugin(bis_robot_ball3d SOURCES plugin.cc)
