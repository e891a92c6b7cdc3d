// The host tests' precompiled header (cmake/BisPrecompiled.cmake): gtest
// and the host's heavy headers.
#ifndef BIS_TESTS_SUPPORT_PRECOMPILED_HOST_HPP_
#define BIS_TESTS_SUPPORT_PRECOMPILED_HOST_HPP_

#include <gtest/gtest.h>

#include "precompiled.h"

#endif  // BIS_TESTS_SUPPORT_PRECOMPILED_HOST_HPP_
