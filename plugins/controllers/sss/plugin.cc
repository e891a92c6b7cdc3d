#include "controllers/sss/sss.hpp"

BIS_PLUGIN_LIBRARY(bis::controller_plugin<bis::controllers::Sss>())
