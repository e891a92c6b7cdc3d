bis_bundled_plugin(bis_controller_pfm SOURCES plugin.cc)
