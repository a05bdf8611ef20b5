// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <filesystem>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;

TEST_CASE("fuzzynav --help lists the subcommands and exits 0", "[cli]") {
  const auto r = run_fuzzynav({"--help"});
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("Subcommands:") != std::string::npos);
  CHECK(r.err.empty());
}

TEST_CASE("fuzzynav --version prints the version", "[cli]") {
  const auto r = run_fuzzynav({"--version"});
  CHECK(r.exit_code == 0);
  CHECK(r.out.rfind("fuzzynav ", 0) == 0);
}

TEST_CASE("an unknown subcommand is a usage error (exit 2, message on stderr)", "[cli]") {
  const auto r = run_fuzzynav({"no-such-command"});
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(r.err.find("no-such-command") != std::string::npos);
}

TEST_CASE("no subcommand at all is a usage error", "[cli]") {
  const auto r = run_fuzzynav({});
  CHECK(r.exit_code == 2);
}

TEST_CASE("an unknown flag is a usage error", "[cli]") {
  const auto r = run_fuzzynav({"--no-such-flag"});
  CHECK(r.exit_code == 2);
  CHECK(r.signal == 0);
}

TEST_CASE("a parse error names the subcommand and where its options are listed", "[cli]") {
  struct Case {
    std::vector<std::string> args;
    std::string command;
  };
  const std::vector<Case> cases = {
      {{"run", "scenarios/paper_labyrinth.json", "--no-such-flag"}, "fuzzynav run"},
      {{"compare", "scenarios/paper_labyrinth.json"}, "fuzzynav compare"},  // --out is required
      {{"generate", "maze", "--seed", "many", "-o", "x.json"}, "fuzzynav generate"},
      {{"plot", "mf", "rulebases/rodic_mester.fll"}, "fuzzynav plot mf"},  // -o is required
      {{"--no-such-flag"}, "fuzzynav"},
  };
  for (const Case& c : cases) {
    const auto r = run_fuzzynav(c.args);
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind(c.command + ": error: ", 0) == 0);
    CHECK(r.err.find("\nsee " + c.command + " --help\n") != std::string::npos);
  }
}

TEST_CASE("a misspelt option is named with the closest real one, a bad value with its option", "[cli]") {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"run", "scenarios/paper_labyrinth.json", "--contoller", "dynamic", "--out", "x"},
       "fuzzynav run: error: unknown option '--contoller'; did you mean '--controller'?"},
      {{"plot", "mf", "rulebases/rodic_mester.fll", "-o", "x.svg", "--sampels", "3"},
       "fuzzynav plot mf: error: unknown option '--sampels'; did you mean '--samples'?"},
      {{"--verison"}, "fuzzynav: error: unknown option '--verison'; did you mean '--version'?"},
      {{"run", "scenarios/paper_labyrinth.json", "--mu", "abc", "--out", "x"},
       "fuzzynav run: error: --mu: 'abc' is not a valid value"},
      // A negative number given as a value is not taken for the unknown option: the stray word is.
      {{"drive", "scenarios/vehicles/robulab10.json", "--wheels", "-5,5", "--out", "x", "stray"},
       "fuzzynav drive: error: The following argument was not expected: stray"},
  };
  for (const Case& c : cases) {
    const auto r = run_fuzzynav(c.args);
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.rfind(c.message, 0) == 0);
    CHECK(r.out.empty());
  }
  CHECK_FALSE(std::filesystem::exists("x"));
  CHECK_FALSE(std::filesystem::exists("x.svg"));
}

TEST_CASE("a bad flag value found by a command names the command too", "[cli]") {
  const auto r = run_fuzzynav({"run", "scenarios/paper_labyrinth.json", "--mu", "0", "--out", "x"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.rfind("fuzzynav run: error: --mu must be a friction coefficient in (0, 2], got 0\n", 0) == 0);
  CHECK(r.err.find("see fuzzynav run --help") != std::string::npos);
}
