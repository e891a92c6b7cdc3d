bis_bundled_plugin(bis_robot_scara SOURCES plugin.cc)
