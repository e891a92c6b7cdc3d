#include "controllers/bfm/bfm.hpp"

BIS_PLUGIN_LIBRARY(bis::controller_plugin<bis::controllers::Bfm>())
