# SPDX-License-Identifier: GPL-3.0-or-later
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/apps/version.hpp @ONLY)
# Every apps/cmd_*.cpp is a subcommand that registers itself (see command.hpp).
file(GLOB FUZZYNAV_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(fuzzynav_cli main.cpp command.cpp cli_options.cpp coverage_output.cpp ${FUZZYNAV_COMMAND_SOURCES})
set_target_properties(fuzzynav_cli PROPERTIES OUTPUT_NAME fuzzynav EXPORT_NAME fuzzynav-cli)
target_include_directories(fuzzynav_cli PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fuzzynav_cli PRIVATE fuzzynav::fuzzynav CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::FUZZYLITE Threads::Threads)
fuzzynav_target_flags(fuzzynav_cli)
install(TARGETS fuzzynav_cli EXPORT fuzzynavTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
