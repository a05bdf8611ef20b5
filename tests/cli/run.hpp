// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the fuzzynav program as a user would and captures what it does.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace fuzzynav::test {

struct RunResult {
  int exit_code = -1;  // the exit status, or -1 when killed by a signal
  int signal = 0;      // the terminating signal, 0 if it exited
  std::string out;     // stdout
  std::string err;     // stderr
};

// Runs build/bin/fuzzynav with `args` (no shell), optionally feeding `input` on stdin, in the
// working directory `cwd` (default: the source tree, so relative paths to rulebases/ work).
RunResult run_fuzzynav(const std::vector<std::string>& args, const std::string& input = {},
                       const std::string& cwd = {});

// The same with stdout written to `stdout_file` (e.g. /dev/full) instead of captured.
RunResult run_fuzzynav_stdout_to(const std::vector<std::string>& args, const std::string& stdout_file);

// The same with every file the program writes limited to `bytes` (RLIMIT_FSIZE): a write past it
// fails as on a full disk.
RunResult run_fuzzynav_file_size_limit(const std::vector<std::string>& args, long long bytes);

std::string fuzzynav_path();
std::string source_dir();

// An empty directory `name` inside this process's scratch folder
// (TMPDIR/fuzzynav_<prefix>_<pid>), which is removed when the process ends. ctest runs test
// cases in parallel, in separate processes, so each gets its own.
std::filesystem::path fresh_directory(const std::string& prefix, const std::string& name);

}  // namespace fuzzynav::test
