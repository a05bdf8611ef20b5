// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav: one program, one subcommand per task (see `fuzzynav --help`).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <vector>
#include <exception>
#include <iostream>
#include <map>
#include <new>
#include <stdexcept>
#include <string>

#include "apps/command.hpp"
#include "apps/version.hpp"
#include "common/output.hpp"
#include "dsl/diagnostic.hpp"

namespace {

// The (sub)command the arguments name, from the subcommand words that lead them (options come
// after the subcommand names).
const CLI::App* command_app(const CLI::App& app, int argc, char** argv) {
  const CLI::App* current = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') break;
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : current->get_subcommands({}))
      if (sub->get_name() == word) next = sub;
    if (next == nullptr) break;
    current = next;
  }
  return current;
}

// "fuzzynav", "fuzzynav run" or "fuzzynav plot mf": the name of the command the arguments name.
std::string command_path(const CLI::App& app, int argc, char** argv) {
  std::string path;
  for (const CLI::App* a = command_app(app, argc, argv); a->get_parent() != nullptr; a = a->get_parent())
    path = " " + a->get_name() + path;
  return "fuzzynav" + path;
}

// CLI11's messages for the common slips, said the way the rest of fuzzynav says things: an
// unknown flag is named with the closest real one ("The following arguments were not expected:
// dynamic --contoller" becomes "unknown option '--contoller'; did you mean '--controller'?"), and
// a value that does not convert names the option ("Could not convert: --mu = abc").
std::string usage_message(const CLI::ParseError& error, const CLI::App& command, int argc, char** argv) {
  if (dynamic_cast<const CLI::ExtrasError*>(&error)) {
    std::vector<std::string> names;
    for (const CLI::Option* option : command.get_options()) {
      for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
      for (const std::string& name : option->get_snames()) names.push_back("-" + name);
    }
    for (int i = 1; i < argc; ++i) {
      std::string word = argv[i];
      // Option-like words only: "-x" or "--name", not a negative number given as a value.
      const char first_letter =
          word.size() > 1 && word[1] == '-' ? (word.size() > 2 ? word[2] : '\0') : word[1];
      if (word.size() < 2 || word[0] != '-' || !std::isalpha(static_cast<unsigned char>(first_letter)))
        continue;
      if (const std::size_t equals = word.find('='); equals != std::string::npos) word.resize(equals);
      if (std::find(names.begin(), names.end(), word) != names.end()) continue;
      const std::string near = fuzzynav::dsl::closest_name(word, names);
      return "unknown option '" + word + "'" +
             (near.empty() ? std::string() : "; did you mean '" + near + "'?");
    }
  }
  const std::string what = error.what();
  static const std::string kConvert = "Could not convert: ";
  if (what.rfind(kConvert, 0) == 0) {
    const std::string rest = what.substr(kConvert.size());
    if (const std::size_t equals = rest.find(" = "); equals != std::string::npos)
      return rest.substr(0, equals) + ": '" + rest.substr(equals + 3) +
             "' is not a valid value (see the option's type in --help)";
  }
  return what;
}

// Every result goes to stdout; a write that failed there (a full disk, /dev/full, a closed pipe
// that does not raise SIGPIPE) must not end with exit status 0. stdout is flushed and checked
// once, here, whatever the command: exit 1 with an error naming the command.
int checked_exit(int status, const std::string& command) {
  std::cout.flush();
  bool failed = !std::cout.good();
  errno = 0;
  if (std::fflush(stdout) != 0) failed = true;
  const int saved = errno;
  if (std::ferror(stdout)) failed = true;
  if (!failed) return status;
  std::cerr << command << ": error: cannot write to standard output"
            << (saved != 0 ? std::string(": ") + std::strerror(saved) : std::string()) << "\n";
  return status == fuzzynav::app::kUsage ? status : fuzzynav::app::kFailure;
}

}  // namespace

// The program; `command` is set to the name of the command the arguments name.
static int run_main(int argc, char** argv, std::string& command) {
  using namespace fuzzynav::app;
  CLI::App app{"fuzzynav: data-driven fuzzy-logic robot navigation (Rodic & Mester, 2013)", "fuzzynav"};
  app.set_version_flag("--version", std::string("fuzzynav ") + kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);
  app.footer(
      "Exit status: 0 success, 1 invalid input or failed check, 2 usage error.\n"
      "Run `fuzzynav COMMAND --help` for the options of a command.");

  std::map<const CLI::App*, Runner> runners;
  for (const Command& registered : registered_commands()) {
    CLI::App* sub = app.add_subcommand(registered.name, registered.summary);
    runners[sub] = registered.setup(*sub);
  }
  command = command_path(app, argc, argv);

  // Name an unknown subcommand or top-level option ourselves: CLI11 would only say "a subcommand
  // is required".
  if (argc > 1 && argv[1][0] == '-' && std::string(argv[1]) != "-h" && std::string(argv[1]) != "--help" &&
      std::string(argv[1]) != "--version") {
    static const std::vector<std::string> kTopLevel = {"--help", "--version"};
    const std::string suggestion = fuzzynav::dsl::closest_name(argv[1], kTopLevel);
    std::cerr << "fuzzynav: error: unknown option '" << argv[1] << "'"
              << (suggestion.empty() ? std::string() : "; did you mean '" + suggestion + "'?") << "\n"
              << "see fuzzynav --help\n";
    return kUsage;
  }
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
    std::cerr << command << ": error: " << usage_message(e, *command_app(app, argc, argv), argc, argv) << "\n"
              << "see " << command << " --help\n";
    return kUsage;
  }

  for (const CLI::App* sub : app.get_subcommands()) {
    try {
      return runners.at(sub)();
    } catch (const UsageError& e) {
      std::cerr << command << ": error: " << e.message << "\n"
                << "see " << command << " --help\n";
      return kUsage;
    } catch (const std::bad_alloc&) {
      // The standard library's own texts ("std::bad_alloc", "cannot create std::vector larger
      // than max_size()") say nothing to a user.
      std::cerr << command << ": error: out of memory: the inputs need more memory than this machine has\n";
      return kFailure;
    } catch (const std::length_error&) {
      std::cerr << command << ": error: out of memory: the inputs ask for a larger table than can exist\n";
      return kFailure;
    } catch (const std::exception& e) {
      std::cerr << command << ": error: " << e.what() << "\n";
      return kFailure;
    }
  }
  return kUsage;
}

int main(int argc, char** argv) {
  std::string command = "fuzzynav";
  // Every file the command writes waits in the output set until the end (common/output.hpp):
  // committed when the command succeeded, removed when it failed (or stdout did), so a failed
  // command leaves none of its outputs.
  fuzzynav::common::OutputSetScope outputs;
  const int status = checked_exit(run_main(argc, argv, command), command);
  if (status != fuzzynav::app::kSuccess && !fuzzynav::app::outputs_kept_on_failure()) {
    outputs.abandon();
    return status;
  }
  try {
    outputs.commit();
  } catch (const std::exception& e) {
    std::cerr << command << ": error: " << e.what() << "\n";
    return fuzzynav::app::kFailure;
  }
  return status;
}
