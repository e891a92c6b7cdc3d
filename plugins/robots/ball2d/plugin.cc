#include "robots/ball2d/ball2d.hpp"

BIS_PLUGIN_LIBRARY(bis::robot_plugin<bis::robots::Ball2d>())
