#include "agents/attacker/attacker.hpp"

BIS_PLUGIN_LIBRARY(bis::agent_plugin<bis::agents::Attacker>())
