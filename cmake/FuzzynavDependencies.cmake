# SPDX-License-Identifier: GPL-3.0-or-later
# Every dependency is a Debian package (scripts/install-deps); nothing is downloaded.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(PkgConfig REQUIRED)
# fuzzylite 6 ships no CMake config and an empty Version: in its .pc; don't version-check it.
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
# Optimisers of `fuzzynav tune` (docs/architecture.md, "Why pagmo2 and NLopt"): pagmo2 for the
# population methods (CMA-ES, xNES, PSO, SADE, NSGA-II), NLopt's C++ API for BOBYQA and
# Nelder-Mead. Debian ships two NLoptConfig.cmake files (C and C++); pkg-config names the C++ one.
find_package(pagmo 2.18 REQUIRED)
pkg_check_modules(NLOPT_CXX REQUIRED IMPORTED_TARGET nlopt_cxx)
if(FUZZYNAV_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
  include(Catch)
endif()
if(FUZZYNAV_BUILD_BENCH)
  find_package(benchmark QUIET)
endif()
