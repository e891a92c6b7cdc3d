#include "controllers/unified/unified.hpp"

BIS_PLUGIN_LIBRARY(bis::controller_plugin<bis::controllers::Unified>())
