// SPDX-License-Identifier: GPL-3.0-or-later
// C compilers for the tests that build exported code: finding gcc and clang, running a child
// process, compiling and running a program.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fuzzynav::test {

struct ProcessResult {
  int exit_code = -1;  // -1 when killed by a signal
  std::string out, err;
};

// Runs argv[0] (looked up on PATH when it has no '/') with stdout and stderr captured.
ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& cwd = {});

struct CCompiler {
  std::string family;  // "gcc" or "clang"
  std::string path;
};

// The compiler of `family` ("gcc" or "clang"): $FUZZYNAV_TEST_GCC / $FUZZYNAV_TEST_CLANG if
// set, else the one CMake found at configure time, else the first of gcc, gcc-14 ... (clang,
// clang-19 ...) on PATH that runs. nullopt when none exists.
std::optional<CCompiler> find_c_compiler(const std::string& family);

// The strict flags of issue 17: -std=c99 -pedantic -Wall -Wextra -Werror.
std::vector<std::string> strict_c99_flags();

// Compiles `sources` into `executable` with `compiler`, the strict flags, `extra` flags and -lm.
// Returns the compiler's result (exit_code 0: built).
ProcessResult compile_c(const CCompiler& compiler, const std::vector<std::filesystem::path>& sources,
                        const std::filesystem::path& executable, const std::vector<std::string>& extra = {});

}  // namespace fuzzynav::test
