bis_bundled_plugin(bis_robot_arm4dof SOURCES plugin.cc)
