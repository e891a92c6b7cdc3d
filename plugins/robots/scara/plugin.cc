#include "robots/scara/scara.hpp"

BIS_PLUGIN_LIBRARY(bis::robot_plugin<bis::robots::Scara>())
