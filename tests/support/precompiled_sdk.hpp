// The SDK-level tests' precompiled header (cmake/BisPrecompiled.cmake):
// gtest, Eigen and the SDK headers the controller and robot tests share.
// Only external and SDK headers: editing a plugin rebuilds only its tests.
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

#include "bis/energy.hpp"
#include "bis/plugin.hpp"
#include "bis/qp.hpp"

#endif  // BIS_TESTS_SUPPORT_PRECOMPILED_SDK_HPP_
