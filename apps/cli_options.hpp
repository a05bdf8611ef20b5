// SPDX-License-Identifier: GPL-3.0-or-later
// Options and value checks that several subcommands share, so that one flag means the same
// thing, accepts the same values and fails the same way in every command (README, "The
// `fuzzynav` program"). A value that parses but is out of range is a usage error (exit 2):
// the checks throw app::UsageError.
#pragma once

// <CLI/App.hpp>, not <CLI/CLI.hpp>: the whole of CLI11 2.1 costs 15 s of compile time in every
// translation unit that includes it (its Formatter and Config define virtual functions inline,
// so each unit compiles them); App.hpp declares everything a command uses (App, Option,
// Validator, errors) in a third of that. Only apps/main.cpp includes CLI.hpp (help output).
// `make format-check` refuses <CLI/CLI.hpp> anywhere else in apps/.
#include <CLI/App.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fuzzynav::app {

// Floor friction given on the command line (--mu of drive, run, compare, bench): (0, kMaxMu].
// The scenario format's limit for any mu (sim/scenario.hpp, `Limits::positive(2.0)`).
inline constexpr double kMaxMu = 2.0;
// "(0, 2]", for help texts and messages.
std::string mu_range_text();
// UsageError "FLAG must be a friction coefficient in (0, 2], got V" unless 0 < mu <= kMaxMu.
void check_mu(double mu, const std::string& flag = "--mu");

// --integrator of drive, run, compare and bench: "vehicle" (the vehicle file's own setting, the
// default), "rk4" or "semi-implicit-euler". UsageError for anything else.
void check_integrator(const std::string& name);
std::string integrator_help();  // the help text of --integrator

// --engine of eval, run, compare and bench: "native" or "fuzzylite". UsageError otherwise.
void check_engine(const std::string& name, const std::string& flag = "--engine");

// The output of a command that writes a file or a directory: -o, --out and --output are the
// same option everywhere.
CLI::Option* add_output_option(CLI::App& app, std::string& target, const std::string& help);

// A comma-separated list given as ONE argument (`--controllers kinematic,dynamic`, `--mu
// 0.75,0.45`): CLI11's own delimiter would let `--mu , --out D` swallow `--out D` as values.
// An empty list or an empty item ("a,,b", ",") is a usage error naming the option; numbers
// must parse whole (parse_number).
CLI::Option* add_list_option(CLI::App& app, const std::string& name, std::vector<std::string>& target,
                             const std::string& help);
CLI::Option* add_number_list_option(CLI::App& app, const std::string& name, std::vector<double>& target,
                                    const std::string& help);

// For seeds and counts read into unsigned values: a whole number >= 0. CLI11 reads "-1" into an
// unsigned value as 2^64 - 1 (strtoull wraps); this validator refuses a leading minus sign, so
// `--seed -1` is a usage error (exit 2) in every command. Use: add_option(...)->check(whole_number()).
CLI::Validator whole_number();
// The same, within [min, max]: "must be a whole number from MIN to MAX, got TEXT".
CLI::Validator whole_number(std::uint64_t min, std::uint64_t max);

// A single output file of a command (plot's -o, generate's -o and --svg, convert's OUT, ...):
// "-" is stdout, anything else is written atomically with the command's output set.
void write_output(const std::string& path, std::string_view content);

// Two outputs of one command on the same path would lose one: UsageError naming both options.
// Empty paths are ignored; "-" (stdout) counts as a path. `outputs`: (option, path) pairs.
void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);

// ---- Small helpers every command may use -------------------------------------------------------

// A whole-string number: decimal or exponent notation, "nan", "inf", "-inf" (any case), an
// optional leading '+'; nothing else (no spaces, no trailing text): std::nullopt.
std::optional<double> parse_number(std::string_view text);

// A number for messages and help texts: printf's "%g" (6 significant digits).
std::string number_text(double value);

// `path` made absolute against the working directory and lexically normalised; empty stays
// empty, and a path the system cannot resolve is only normalised.
std::string absolute_path(const std::string& path);

// "a, b, c": names (strings, string_views, or the names of (name, value) pairs) for messages.
template <typename Names>
std::string join_names(const Names& names) {
  std::string text;
  for (const auto& name : names) {
    std::string_view n;
    if constexpr (requires { name.first; })
      n = name.first;
    else
      n = name;
    text += (text.empty() ? "" : ", ") + std::string(n);
  }
  return text;
}

}  // namespace fuzzynav::app
