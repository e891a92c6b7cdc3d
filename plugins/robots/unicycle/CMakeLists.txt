bis_bundled_plugin(bis_robot_unicycle SOURCES plugin.cc)
