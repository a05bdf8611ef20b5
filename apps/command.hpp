// SPDX-License-Identifier: GPL-3.0-or-later
// Subcommand registry of the `fuzzynav` program.
//
// Each subcommand lives in its own apps/cmd_<name>.cpp and registers itself with a static
// `CommandRegistration`, so adding a command touches no shared file. `setup` declares the
// subcommand's options on its CLI11 App and returns the function that runs it; that function
// returns the exit status (0 success, 1 invalid input or failed check; usage errors are 2 and
// handled by main).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace fuzzynav::app {

enum ExitCode : int { kSuccess = 0, kFailure = 1, kUsage = 2 };

using Runner = std::function<int()>;

struct Command {
  std::string name;
  std::string summary;  // one line for `fuzzynav --help`
  int order = 100;      // position in the help listing (lower first), then by name
  std::function<Runner(CLI::App&)> setup;
};

// All registered commands, sorted by (order, name).
std::vector<Command> registered_commands();

struct CommandRegistration {
  explicit CommandRegistration(Command command);
};

// The files a command writes are one set (common/output.hpp): main commits them when the command
// succeeds and removes them when it fails, so a failed command leaves none of its outputs. A
// command whose outputs are complete although it exits 1 (a failed check, such as `run
// --require-goal`, or `drive` keeping the trace up to a divergence) calls this first.
void keep_outputs_on_failure();
bool outputs_kept_on_failure();

// Thrown by a runner for an invalid argument value that CLI11 cannot check (exit status 2).
struct UsageError {
  std::string message;
};

}  // namespace fuzzynav::app
