# The `bis` Python module (pybind11, NumPy): build/python/bis is importable
# with PYTHONPATH=build/python; installed into lib/python3/dist-packages.
#
# Debian's interpreter by default: python3-numpy and python3-pybind11 are
# built for it (another one: -DPython3_EXECUTABLE=...).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 REQUIRED
             COMPONENTS Interpreter Development.Module Development.Embed)
find_package(pybind11 2.6 CONFIG REQUIRED)
# For the tests (tests/CMakeLists.txt) and the package's dependencies
# (cmake/Packaging.cmake), outside this folder's scope.
set(BIS_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL
    "the interpreter the module is built for")
set(Python3_VERSION_MAJOR ${Python3_VERSION_MAJOR} PARENT_SCOPE)
set(Python3_VERSION_MINOR ${Python3_VERSION_MINOR} PARENT_SCOPE)
math(EXPR next_minor "${Python3_VERSION_MINOR} + 1")
set(BIS_PYTHON_NEXT_MINOR ${next_minor} PARENT_SCOPE)

set(BIS_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/bis)
pybind11_add_module(bis_python MODULE src/module.cc src/result_module.cc
                    src/episode_module.cc)
target_link_libraries(bis_python PRIVATE bis_host)
set_target_properties(bis_python PROPERTIES
  OUTPUT_NAME _bis
  LIBRARY_OUTPUT_DIRECTORY ${BIS_PYTHON_DIR})
# The pure-Python part beside the extension, so that the build tree is a
# package folder.
set(bis_python_files bis/__init__.py bis/__init__.pyi bis/py.typed)
foreach(f ${bis_python_files})
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/${f} COPYONLY)
endforeach()
# The interpreter it is built for: checked at import (bis/__init__.py) and
# stated by `bis --version`.
configure_file(bis/_built_for.py.in ${BIS_PYTHON_DIR}/_built_for.py @ONLY)
set(built_for "${Python3_EXECUTABLE} (Python ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})")
target_compile_definitions(bis PRIVATE "BIS_PYTHON_BUILT_FOR=\"${built_for}\"")

# The bridge that runs Python classes as controllers (`--python`), beside
# the bundled plugins' folder rather than in it, so that no other command
# starts an interpreter.
add_library(bis_python_bridge MODULE bridge/bridge.cc)
target_link_libraries(bis_python_bridge PRIVATE bis::sdk pybind11::embed
                      Python3::Python)
set_target_properties(bis_python_bridge PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/bis/python)
install(TARGETS bis_python_bridge LIBRARY DESTINATION lib/bis/python)

# Debian's folder for modules of its python3, whatever the multiarch LIBDIR.
set(BIS_PYTHON_INSTALL_DIR lib/python3/dist-packages/bis)
install(TARGETS bis_python LIBRARY DESTINATION ${BIS_PYTHON_INSTALL_DIR})
install(FILES ${bis_python_files} ${BIS_PYTHON_DIR}/_built_for.py
        DESTINATION ${BIS_PYTHON_INSTALL_DIR})
