bis_bundled_plugin(bis_controller_ssa SOURCES plugin.cc)
