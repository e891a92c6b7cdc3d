bis_bundled_plugin(bis_controller_none SOURCES plugin.cc)
