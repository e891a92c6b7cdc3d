#include "robots/ball3d/ball3d.hpp"

BIS_PLUGIN_LIBRARY(bis::robot_plugin<bis::robots::Ball3d>())
