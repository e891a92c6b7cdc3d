#include "controllers/nullspace/nullspace.hpp"

BIS_PLUGIN_LIBRARY(bis::controller_plugin<bis::controllers::Nullspace>())
