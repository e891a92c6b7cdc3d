cmake_minimum_required(VERSION 3.25)
project(bis VERSION 1.0.0 DESCRIPTION "Benchmark platform for safe control"
        LANGUAGES C CXX)

option(BIS_BUILD_TESTS "Build the test suite" ON)
option(BIS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(BIS_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
# The libFuzzer target (fuzz/); clang only, in its own build folder.
option(BIS_FUZZ "Build the fuzz target with libFuzzer, ASan and UBSan" OFF)
# `mpirun -np N bis sweep` distributes a sweep over N ranks (Debian's
# OpenMPI); without it bis refuses to run under an MPI launcher.
option(BIS_WITH_MPI "Distribute bis sweep over MPI ranks" OFF)
# OFF builds only the SDK, the plugins and their SDK-level tests.
option(BIS_BUILD_HOST "Build the host, the bis command and their tests" ON)
# The `bis` Python module (python/): pybind11 and NumPy, Debian's python3.
option(BIS_WITH_PYTHON "Build the bis Python module" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Plugins export only their entry symbol; the host exports nothing.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# build/bin holds the host; build/lib/bis/plugins the bundled plugins, the
# same relative layout as an installed prefix, so the host finds them.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(BIS_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/bis/plugins)
set(BIS_PLUGIN_INSTALL_DIR lib/bis/plugins)

add_compile_options(-Wall -Wextra)
if(BIS_SANITIZE)
  # Every UBSan check but the alignment of pointers. That one check was 40%
  # of the sanitizer build's compile time (it instruments each access of
  # each inlined Eigen expression) and guards against little here: x86-64
  # reads misaligned scalars correctly, a misaligned Eigen packet load
  # faults (SIGSEGV, a failed test) without it, and bis reinterprets no raw
  # byte buffer as typed data (files go through protobuf and nlohmann-json).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops assuming that malloc returns 16-byte aligned
  # blocks and allocates with its own offset scheme, while Debian's pagmo,
  # built without ASan, frees the Eigen members of a cmaes object that our
  # inlined copy constructor allocated with plain free: a bad free in every
  # CMA-ES search. ASan's allocator does return 16-byte aligned blocks on
  # x86-64 (its chunks and redzones are multiples of 16), so Eigen's plain
  # malloc path is correct here, and every translation unit must agree.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(BIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BIS_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # The alignment check is off as in BIS_SANITIZE (the reason is there).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize=alignment -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
if(BIS_BUILD_HOST)
  find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
  find_package(fcl REQUIRED)
  find_package(Protobuf REQUIRED)
  find_package(gflags REQUIRED)
  find_package(nlohmann_json 3.9 REQUIRED)  # ordered_json
  # bis falsify's CMA-ES (pagmo 2.18, Debian's libpagmo-dev).
  find_package(pagmo 2.18 REQUIRED)
  if(BIS_WITH_MPI)
    find_package(MPI REQUIRED COMPONENTS C)
  endif()
endif()

include(GNUInstallDirs)
include(cmake/BisPlugin.cmake)
include(cmake/BisPrecompiled.cmake)

# The public SDK: the C ABI and the header-only C++ helpers.
add_library(bis_sdk INTERFACE)
add_library(bis::sdk ALIAS bis_sdk)
target_include_directories(bis_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/platform/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bis_sdk INTERFACE Eigen3::Eigen)
target_compile_features(bis_sdk INTERFACE cxx_std_20)
# Installed as bis::sdk, the same name the build tree uses.
set_target_properties(bis_sdk PROPERTIES EXPORT_NAME sdk)

if(BIS_BUILD_HOST)
  add_subdirectory(proto)
  add_subdirectory(platform)
  # Not in a sanitizer build: the module would run inside an uninstrumented
  # python3, which the sanitizer runtimes cannot join.
  if(BIS_WITH_PYTHON AND NOT BIS_SANITIZE)
    add_subdirectory(python)
  endif()
endif()
add_subdirectory(plugins)
if(BIS_FUZZ)
  add_subdirectory(fuzz)
endif()

if(BIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BIS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Installed package: find_package(bis CONFIG REQUIRED) gives bis::sdk and
# bis_add_plugin().
include(CMakePackageConfigHelpers)
install(DIRECTORY platform/include/bis DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS bis_sdk EXPORT bisTargets)
install(EXPORT bisTargets NAMESPACE bis:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bis)
configure_package_config_file(cmake/bisConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bisConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bis)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bisConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bisConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/bisConfigVersion.cmake
              cmake/BisPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bis)

include(cmake/Packaging.cmake)
