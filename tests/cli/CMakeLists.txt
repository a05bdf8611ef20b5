# SPDX-License-Identifier: GPL-3.0-or-later
# Tests that run the fuzzynav program itself, as a user or a script would: one test_<command>.cpp
# per subcommand (globbed, so adding a command's tests touches no shared file).
file(GLOB FUZZYNAV_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
fuzzynav_add_test(cli
  SOURCES run.cpp ${FUZZYNAV_CLI_TESTS}
  LIBS nlohmann_json::nlohmann_json fuzzynav::sim)
target_compile_definitions(test_cli PRIVATE FUZZYNAV_PROGRAM="$<TARGET_FILE:fuzzynav_cli>")
add_dependencies(test_cli fuzzynav_cli)
