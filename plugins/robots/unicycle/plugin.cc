#include "robots/unicycle/unicycle.hpp"

BIS_PLUGIN_LIBRARY(bis::robot_plugin<bis::robots::Unicycle>())
