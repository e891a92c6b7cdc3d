bis_bundled_plugin(bis_agent_attacker SOURCES plugin.cc)
