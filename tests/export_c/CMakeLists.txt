# SPDX-License-Identifier: GPL-3.0-or-later
# The C exporter: unit tests of the generated text, and the differential tests that build the
# export of the whole corpus with gcc and clang (child processes) and compare with the engine.
# The compilers are looked up here and again at run time (tests/export_c/c_toolchain.cpp).
find_program(FUZZYNAV_TEST_GCC_PATH NAMES gcc gcc-14 gcc-13 gcc-12)
find_program(FUZZYNAV_TEST_CLANG_PATH NAMES clang clang-19 clang-18 clang-17 clang-16 clang-15 clang-14)
fuzzynav_add_test(export_c
  SOURCES c_toolchain.cpp corpus.cpp ../fuzzy_engine/random_model.cpp test_differential.cpp test_benchmark.cpp
  LIBS fuzzynav::export_c fuzzynav::dsl)
target_compile_definitions(test_export_c PRIVATE FUZZYNAV_GCC="${FUZZYNAV_TEST_GCC_PATH}"
                                                 FUZZYNAV_CLANG="${FUZZYNAV_TEST_CLANG_PATH}")
if(FUZZYNAV_SANITIZE)
  target_compile_definitions(test_export_c PRIVATE FUZZYNAV_TEST_SANITIZED)
endif()
