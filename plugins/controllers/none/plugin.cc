#include "controllers/none/none.hpp"

BIS_PLUGIN_LIBRARY(bis::controller_plugin<bis::controllers::None>())
