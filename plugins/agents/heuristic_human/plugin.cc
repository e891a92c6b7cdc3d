#include "agents/heuristic_human/heuristic_human.hpp"

BIS_PLUGIN_LIBRARY(bis::agent_plugin<bis::agents::HeuristicHuman>())
