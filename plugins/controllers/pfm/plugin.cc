#include "controllers/pfm/pfm.hpp"

BIS_PLUGIN_LIBRARY(bis::controller_plugin<bis::controllers::Pfm>())
