# SPDX-License-Identifier: GPL-3.0-or-later
# Compiler flags shared by every target of the project (PRIVATE, per target).
function(fuzzynav_target_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  # g++ 12 reports false -Wrestrict, -Warray-bounds and -Wstringop-overflow errors inside
  # std::string's inlined operator+ at -O2 (GCC bugs 105651, 105329; fixed in g++ 13). Whether
  # they fire depends on the length of string literals such as FUZZYNAV_SOURCE_DIR, i.e. on
  # where the repository is checked out: a clone at /check/work/main failed CI on
  # tests/tune/common.cpp. On g++ 12 they stay warnings, not errors; errors everywhere else.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict -Wno-error=array-bounds
                                             -Wno-error=stringop-overflow)
  endif()
  if(FUZZYNAV_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    # With ASan's instrumentation g++ 12 reports false -Wmaybe-uninitialized errors inside
    # libstdc++ (std::regex, std::function); the normal builds keep the warning.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

set(FUZZYNAV_HEADER_ONLY_DEPS nlohmann_json::nlohmann_json Boost::headers)

# fuzzynav_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Builds the static library fuzzynav_<NAME>, aliased fuzzynav::<NAME> and exported under that
# name. Headers live next to the sources; the include root is the repository root, so code
# writes #include "fuzzy_engine/engine.hpp". Installed headers go to include/fuzzynav/<NAME>/,
# except those under a detail/ folder (grammar definitions and other internals).
function(fuzzynav_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target fuzzynav_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(fuzzynav::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME fuzzynav_${name}
                                             POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fuzzynav>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # A header-only library used privately (nlohmann-json, Boost's headers) is needed to compile
  # the module, never to link it: $<BUILD_INTERFACE:> keeps it out of the installed targets'
  # link interface, so that find_package(fuzzynav) does not ask for it (cmake/fuzzynavConfig).
  set(private_deps "")
  foreach(dep IN LISTS ARG_PRIVATE_DEPS)
    if(dep IN_LIST FUZZYNAV_HEADER_ONLY_DEPS)
      list(APPEND private_deps "$<BUILD_INTERFACE:${dep}>")
    else()
      list(APPEND private_deps "${dep}")
    endif()
  endforeach()
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${private_deps})
  fuzzynav_target_flags(${target})
  if(FUZZYNAV_SANITIZE)
    # Sanitized objects need the sanitizer runtimes wherever they are linked, also in a
    # consumer project of an installed sanitized build.
    target_link_options(${target} INTERFACE -fsanitize=address,undefined)
  endif()
  if(FUZZYNAV_FUZZ)
    # The libraries carry libFuzzer's coverage instrumentation (the fuzz targets link
    # -fsanitize=fuzzer); tests and the program do not need it, so they do not pay for it.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  install(TARGETS ${target} EXPORT fuzzynavTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fuzzynav/${name}
          FILES_MATCHING PATTERN "*.hpp"
          PATTERN "detail" EXCLUDE)
endfunction()

# fuzzynav_add_test(MODULE SOURCES ... [LIBS ...]): one Catch2 executable per module,
# every TEST_CASE registered with ctest through catch_discover_tests.
# Test code (Catch2 drivers and the checks) is compiled at a lower optimisation level than the
# modules it tests: the code under test keeps the build's flags (-O3 in release, -O1 under the
# sanitizers), so what is tested is what ships, while the drivers, whose expanded CHECK macros
# make large functions, compile 2-3 times faster. Measured on tests/cli/test_bad_input.cpp:
# release 14.4 s at -O2 (-O3 is the default) -> 8.2 s at -O1; asan 43.6 s at -O1 -> 19.3 s at -O0.
function(fuzzynav_test_flags target)
  fuzzynav_target_flags(${target})
  if(FUZZYNAV_SANITIZE)
    target_compile_options(${target} PRIVATE -O0)
  elseif(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo|MinSizeRel)$")
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

# Catch2's main() (the heaviest translation unit of the tests), compiled once for every test
# executable.
function(fuzzynav_catch_main)
  if(NOT TARGET fuzzynav_catch_main)
    add_library(fuzzynav_catch_main OBJECT ${PROJECT_SOURCE_DIR}/tests/catch_main.cpp)
    target_link_libraries(fuzzynav_catch_main PRIVATE Catch2::Catch2)
    fuzzynav_test_flags(fuzzynav_catch_main)
  endif()
endfunction()

function(fuzzynav_add_test module)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target test_${module})
  fuzzynav_catch_main()
  add_executable(${target} $<TARGET_OBJECTS:fuzzynav_catch_main> ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE Catch2::Catch2 ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE
    FUZZYNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FUZZYNAV_BINARY_DIR="${PROJECT_BINARY_DIR}")
  fuzzynav_test_flags(${target})
  # Catch2's single header is parsed once per test executable, not once per test file (about
  # 1.9 s of each test file's compile time with g++ and with clang).
  target_precompile_headers(${target} PRIVATE <catch2/catch.hpp>)
  # --warn NoTests: a ctest entry whose name no longer selects its test case (e.g. a name
  # with a ";", which catch_discover_tests splits) fails instead of passing silently.
  catch_discover_tests(${target} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} EXTRA_ARGS --warn NoTests
                       TEST_PREFIX "${module}: ")
endfunction()
