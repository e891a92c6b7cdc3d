#include "controllers/ssa/ssa.hpp"

BIS_PLUGIN_LIBRARY(bis::controller_plugin<bis::controllers::Ssa>())
