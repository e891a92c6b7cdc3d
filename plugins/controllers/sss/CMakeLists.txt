bis_bundled_plugin(bis_controller_sss SOURCES plugin.cc)
