// Eigen's runtime allocation check for the tests that prove code does not
// touch the heap: include this first (before any Eigen header) in a test
// program of its own, arm the check with
// Eigen::internal::set_is_malloc_allowed(false) around the calls under test
// and read eigen_failures. Failed Eigen assertions (including "heap
// allocation is forbidden") are counted instead of aborting, also in
// Release builds.
#ifndef BIS_TESTS_CONTROLLERS_EIGEN_NO_MALLOC_HPP_
#define BIS_TESTS_CONTROLLERS_EIGEN_NO_MALLOC_HPP_

#ifdef EIGEN_CORE_H
#error "eigen_no_malloc.hpp must be included before any Eigen header"
#endif

#define EIGEN_RUNTIME_NO_MALLOC
#include <atomic>

namespace {
std::atomic<int> eigen_failures{0};
}

#define eigen_assert(x)         \
  do {                          \
    if (!(x)) ++eigen_failures; \
  } while (false)

#endif  // BIS_TESTS_CONTROLLERS_EIGEN_NO_MALLOC_HPP_
