# The Debian package (scripts/package.sh, or `cpack -G DEB` in the build
# folder): one package, bis_<version>_amd64.deb, with the `bis` command, the
# bundled plugins, scenarios and experiments, the SDK headers and the CMake
# package files, installed under /usr.
#
# Runtime dependencies are not listed by hand: dpkg-shlibdeps reads every
# ELF file of the package (the command and the plugins) and names the
# Debian packages of the libraries they link. The one dependency it cannot
# see are the SDK's, find_dependency(Eigen3) in bisConfig.cmake (a
# header-only library), and the Python module's: it is an extension of
# Debian's python3 (not linked with libpython) that imports NumPy.
# tests/package/check_package.sh checks them against ldd, the installed
# CMake files and the module's file name.
install(FILES README.md CHANGELOG.md docs/versioning.md docs/sdk-guide.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The licence as Debian wants it: /usr/share/doc/bis/copyright in the
# machine-readable format, with a stanza for the project (LICENSE), the
# original benchmark's scenario data and the embedded three.js
# (docs/licensing.md has the check behind it). It is the package's only
# licence file; LICENSE itself is not installed again.
install(FILES cmake/debian/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME bis)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "benchmark platform for energy-function-based safe control")
set(CPACK_PACKAGE_DESCRIPTION
    "bis runs safe controllers (PFM, SMA, SSA, BFM, SSS and your own plugins) \
on robot models that share space with humans, scores them for safety and \
efficiency, sweeps their parameters and ranks them on the hybrid-score \
leaderboard with its uncertainty. The package holds the bis command, the \
bundled plugins, scenarios and experiments, and the SDK (headers and CMake \
package) to build controller and robot-model plugins.")
set(CPACK_PACKAGE_VENDOR "bis developers")
set(CPACK_PACKAGE_CONTACT "bis developers <bis@localhost>")
# The control file's Maintainer (Debian wants a name and an address).
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "bis developers <bis@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# bis_<version>_<arch>.deb, Debian's own naming.
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.3)")
if(TARGET bis_python)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", python3 (>= "
         "${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< "
         "${Python3_VERSION_MAJOR}.${BIS_PYTHON_NEXT_MINOR}), python3-numpy")
endif()
# cmake and a compiler are what a plugin author builds with
# (find_package(bis CONFIG)); `mpirun -np N bis sweep` needs Open MPI's
# launcher (the library is a dependency: the command is built with MPI);
# Result.to_pandas needs pandas.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS
    "cmake (>= 3.25), g++, openmpi-bin, python3-pandas")
# Only what `cmake --install` installs goes in: no test or benchmark.
include(CPack)
