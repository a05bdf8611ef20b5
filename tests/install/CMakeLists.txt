# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the project into a temporary prefix, then configures, builds and runs a tiny
# consumer project that uses find_package(fuzzynav) and links fuzzynav::fuzzynav, and the
# examples/ of docs/library.md (find_package(fuzzynav COMPONENTS ...), run on installed data).
find_program(FUZZYNAV_CCACHE ccache)
add_test(NAME "install: a consumer project builds against an installed fuzzynav"
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DEXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples
                 -DCCACHE=${FUZZYNAV_CCACHE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
