#include "controllers/sma/sma.hpp"

BIS_PLUGIN_LIBRARY(bis::controller_plugin<bis::controllers::Sma>())
