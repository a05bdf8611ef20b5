# SPDX-License-Identifier: GPL-3.0-or-later
# The examples of docs/library.md, as a project of their own against an installed fuzzynav:
#
#   cmake --install build --prefix /opt/fuzzynav
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/fuzzynav
#   cmake --build build-examples
#
# (the test "library: examples build against the installed package" does exactly this.)
cmake_minimum_required(VERSION 3.20)
project(fuzzynav_examples CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The rulebase reader and the engine: asks for no other package.
find_package(fuzzynav 0.1 REQUIRED COMPONENTS dsl fuzzy_engine)
add_executable(evaluate_rulebase evaluate_rulebase.cpp)
target_link_libraries(evaluate_rulebase PRIVATE fuzzynav::dsl fuzzynav::fuzzy_engine)

# The simulation and the experiment loaders (these need Eigen, through vehicle/).
find_package(fuzzynav 0.1 REQUIRED COMPONENTS experiment)
add_executable(run_scenario run_scenario.cpp)
target_link_libraries(run_scenario PRIVATE fuzzynav::experiment)
