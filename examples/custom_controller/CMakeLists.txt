# An out-of-tree controller plugin built against the installed bis SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<bis install prefix>
#   cmake --build build
#   bis run --plugins=build/cautious_ssa.so --controller=cautious_ssa
cmake_minimum_required(VERSION 3.25)
project(custom_controller LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(bis CONFIG REQUIRED)

# bis_add_plugin builds a shared library that exports only its entry symbol.
bis_add_plugin(cautious_ssa SOURCES cautious_ssa.cc)
