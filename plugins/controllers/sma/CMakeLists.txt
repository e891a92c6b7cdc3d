bis_bundled_plugin(bis_controller_sma SOURCES plugin.cc)
