#include "robots/arm4dof/arm4dof.hpp"

BIS_PLUGIN_LIBRARY(bis::robot_plugin<bis::robots::Arm4dof>())
