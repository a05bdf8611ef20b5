// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/command.hpp"

#include <algorithm>
#include <utility>

namespace fuzzynav::app {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
bool keep_outputs = false;
}  // namespace

void keep_outputs_on_failure() { keep_outputs = true; }
bool outputs_kept_on_failure() { return keep_outputs; }

CommandRegistration::CommandRegistration(Command command) { registry().push_back(std::move(command)); }

std::vector<Command> registered_commands() {
  std::vector<Command> commands = registry();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  return commands;
}

}  // namespace fuzzynav::app
