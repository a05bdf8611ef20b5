// SPDX-License-Identifier: GPL-3.0-or-later
// An experiment's output directory: its lock (one writer at a time) and its manifest (bench.json:
// what the runs were made from, so that --resume, bench-merge and bench-diff can check that runs
// belong together and make them again for the reports' traces).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiment/inputs.hpp"

namespace fuzzynav::experiment {

// ---------------------------------------------------------------------------------------------
// The lock

// The name of the lock file in an output directory.
inline constexpr std::string_view kLockFileName = ".fuzzynav-lock";

// An exclusive lock on an output directory: flock(2) on DIR/.fuzzynav-lock, which holds a line
// naming the holder (process id, host, start time, command). The kernel releases it when the
// process ends, however it ends (kill -9 too); a lock file left behind is taken over. Removed
// when the lock is released.
class DirectoryLock {
 public:
  // Creates `directory` (and its parents) if needed and locks it. nullopt and the reason in
  // `error` when another process holds the lock ("... is being written by pid 123 on host
  // (fuzzynav bench ..., since ...)") or the directory cannot be made. `command` describes
  // this process for another one that finds the lock taken.
  static std::optional<DirectoryLock> acquire(const std::filesystem::path& directory,
                                              std::string_view command, std::string& error);
  DirectoryLock(DirectoryLock&& other) noexcept;
  DirectoryLock& operator=(DirectoryLock&&) = delete;
  DirectoryLock(const DirectoryLock&) = delete;
  ~DirectoryLock();

  // Keep the directory when the lock is released (it has outputs); without, a directory this
  // lock created is removed again if it is empty (a command that failed leaves nothing).
  void keep() { keep_ = true; }

 private:
  DirectoryLock(std::filesystem::path directory, int fd, bool created)
      : directory_(std::move(directory)), fd_(fd), created_(created) {}
  std::filesystem::path directory_;
  int fd_ = -1;
  bool created_ = false;
  bool keep_ = false;
};

// Who writes into `directory` now: the holder's line of its lock file, or nullopt when nobody
// holds it (a reader, e.g. bench-merge or bench-diff, refuses a directory still being written).
std::optional<std::string> directory_writer(const std::filesystem::path& directory);

// This process's command line (from /proc/self/cmdline, at most 300 characters), for the lock
// file: "fuzzynav bench SUITE --out D".
std::string command_description();

// ---------------------------------------------------------------------------------------------
// The manifest (bench.json)

struct BenchManifest {
  std::string suite_path;
  std::string suite_name;
  std::string suite_fingerprint;   // of the suite file's text
  std::string inputs_fingerprint;  // of the rulebase, vehicle, engine, navigator and nominal speed
  std::string rulebase_path;
  std::string vehicle_path;    // the vehicle file used; empty: Table A1
  bool vehicle_given = false;  // --vehicle (else the suite's own)
  std::string navigator_path;  // the navigator file used; empty: the paper's, built in
  std::string navigator_name;
  bool navigator_given = false;  // --navigator (else the suite's own)
  std::string engine;
  std::vector<std::string> controllers;
  std::vector<double> mu;
  std::string shard;       // "K/N", empty for a whole suite
  std::string integrator;  // bench --integrator, empty when each world kept its own
  std::vector<std::string> merged_from;

  // The inputs to load again to remake these runs (bench-merge's and bench-diff's traces).
  RunInputs run_inputs() const;
};
BenchManifest make_manifest(const BenchInputs& inputs, const std::vector<std::string>& controllers,
                            const std::vector<double>& mu, const std::string& shard);
std::string manifest_json(const BenchManifest& manifest);
// nullopt and the reason in `error` (one message, FILE: error: ...) when DIR/bench.json is missing
// or malformed.
std::optional<BenchManifest> read_manifest(const std::filesystem::path& directory, std::string& error);

}  // namespace fuzzynav::experiment
