// fuzzynav: one program, one subcommand per task (see `fuzzynav --help`).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "apps/command.hpp"
#include "apps/version.hpp"
#include "dsl/diagnostic.hpp"

namespace {

// "fuzzynav", "fuzzynav run" or "fuzzynav plot mf": the command the arguments name, from the
// subcommand words that lead them (options come after the subcommand names).
std::string command_path(const CLI::App& app, int argc, char** argv) {
  std::string path = "fuzzynav";
  const CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') break;
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : current->get_subcommands({}))
      if (sub->get_name() == word) next = sub;
    if (next == nullptr) break;
    path += " " + word;
    current = next;
  }
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fuzzynav::app;
  CLI::App app{"fuzzynav: data-driven fuzzy-logic robot navigation (Rodic & Mester, 2013)", "fuzzynav"};
  app.set_version_flag("--version", std::string("fuzzynav ") + kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);
  app.footer(
      "Exit status: 0 success, 1 invalid input or failed check, 2 usage error.\n"
      "Run `fuzzynav COMMAND --help` for the options of a command.");

  std::map<const CLI::App*, Runner> runners;
  for (const Command& command : registered_commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    runners[sub] = command.setup(*sub);
  }

  // Name an unknown subcommand ourselves: CLI11 would only say "a subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), word) == names.end()) {
      const std::string suggestion = fuzzynav::dsl::closest_name(word, names);
      std::cerr << "fuzzynav: error: unknown command '" << word << "'"
                << (suggestion.empty() ? std::string() : "; did you mean '" + suggestion + "'?") << "\n"
                << "Run `fuzzynav --help` for the list of commands.\n";
      return kUsage;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // prints help to stdout, exit 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Name the (sub)command whose arguments are wrong, and where its options are listed.
    const std::string command = command_path(app, argc, argv);
    std::cerr << command << ": error: " << e.what() << "\n"
              << "see " << command << " --help\n";
    return kUsage;
  }

  for (const CLI::App* sub : app.get_subcommands()) {
    try {
      return runners.at(sub)();
    } catch (const UsageError& e) {
      const std::string command = command_path(app, argc, argv);
      std::cerr << command << ": error: " << e.message << "\n"
                << "see " << command << " --help\n";
      return kUsage;
    } catch (const std::exception& e) {
      std::cerr << "fuzzynav " << sub->get_name() << ": error: " << e.what() << "\n";
      return kFailure;
    }
  }
  return kUsage;
}
