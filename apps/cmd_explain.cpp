// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav explain RUN_DIR --at T [--json]: the navigation step of a run at or before time T,
// and why the navigator commanded what it did (experiment/explain.hpp does the work).
#include <CLI/App.hpp>

#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>

#include "apps/command.hpp"
#include "experiment/explain.hpp"

namespace fuzzynav::app {
namespace {

struct ExplainOptions {
  std::string run_directory;
  std::string at;
  bool json = false;
};

// A time in seconds, the whole text a finite number.
double parse_time(const std::string& text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
    throw UsageError{"--at must be a time in seconds (a number such as 12.5); got '" + text + "'"};
  return value;
}

int explain_command(const ExplainOptions& o) {
  const double time = parse_time(o.at);
  const auto explanation = experiment::explain_run(o.run_directory, time, std::cerr);
  if (!explanation) return kFailure;
  std::cout << (o.json ? experiment::explanation_json(*explanation)
                       : experiment::explanation_text(*explanation));
  return kSuccess;
}

const CommandRegistration registration{Command{
    "explain",
    "Why did the robot do that? The navigation step of a run at or before time T: pose, features, "
    "rulebase inputs, rule trace, outputs, navigator state, sub-goal",
    55, [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<ExplainOptions>();
      sub.add_option("run_dir", o->run_directory, "Run directory written by `fuzzynav run --out DIR`")
          ->required();
      sub.add_option("--at", o->at, "Time in seconds: the navigation step at or before it is explained")
          ->required();
      sub.add_flag(
          "--json", o->json,
          "Print JSON: {\"time\", \"inputs\", \"outputs\", \"rules\", \"nav_state\", \"goal\", ...}");
      return [o] { return explain_command(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
