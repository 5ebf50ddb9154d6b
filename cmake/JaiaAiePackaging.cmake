# CPack settings for the Debian package jaia-aie_<version>_<arch>.deb (cpack -G DEB).
# docs/packaging.md explains the choices: one package, what it holds, how Depends is made.
# Included last from the root CMakeLists.txt, after every install rule.

set(JAIA_AIE_PACKAGE_MAINTAINER "jaia-aie maintainers" CACHE STRING
    "Maintainer field of the Debian package, \"Name <email>\" (the project names no address)")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME jaia-aie)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
# The extended description: short lines (Debian Policy asks for at most 80 columns), an empty
# line between paragraphs (CPack writes it as " .").
string(JOIN "\n" CPACK_PACKAGE_DESCRIPTION
  "A Kalman filter fed by retrospective-cost adaptive input estimation (AIE)"
  "for the surge and heading of small marine vehicles such as Jaiabots."
  ""
  "This package holds the jaia-aie command (replay, evaluate, model, simulate,"
  "identify and tune, on vehicle logs), the header-only C++17 library for"
  "firmware (include/jaia_aie, Eigen only) with its CMake package"
  "(find_package(jaia_aie CONFIG)), and the documentation.")
# Debian builds strip their binaries; a RelWithDebInfo build would otherwise ship its -g.
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_PACKAGE_NAME jaia-aie)
# DEB-DEFAULT: <name>_<version>[-<release>]_<arch>.deb, dpkg's own convention.
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${JAIA_AIE_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# The command's shared libraries (GeographicLib, HDF5, NLopt, glog, the SuiteSparse and
# BLAS/LAPACK behind Debian's static libceres.a, the C++ runtime) come from dpkg-shlibdeps, which needs dpkg-dev
# and file; the headers' compile-time dependency is explicit, since no binary shows it.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4)")
if(NOT JAIA_AIE_BUILD_TOOLS)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE all) # headers, CMake files and docs only
endif()

include(CPack)
