// The SDK-level tests' precompiled header (cmake/BisPrecompiled.cmake):
// gtest, Eigen and the SDK's plugin header, which every controller and
// robot test includes. Not the SDK's math (bis/qp.hpp, bis/energy.hpp):
// their inline functions instantiate Eigen's dense solvers in every file
// that sees them, which made the robot tests (which use neither) 45%
// slower to compile with them here.
#ifndef BIS_TESTS_SUPPORT_PRECOMPILED_SDK_HPP_
#define BIS_TESTS_SUPPORT_PRECOMPILED_SDK_HPP_

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bis/plugin.hpp"

#endif  // BIS_TESTS_SUPPORT_PRECOMPILED_SDK_HPP_
