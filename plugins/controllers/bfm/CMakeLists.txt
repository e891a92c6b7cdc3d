bis_bundled_plugin(bis_controller_bfm SOURCES plugin.cc)
