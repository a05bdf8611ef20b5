# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.22)
project(fuzzynav_consumer LANGUAGES CXX)
find_package(fuzzynav REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fuzzynav::fuzzynav)
