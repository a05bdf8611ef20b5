// SPDX-License-Identifier: GPL-3.0-or-later
// The bad-input battery (issue 10): every fuzzynav subcommand on missing, unreadable, empty,
// binary, truncated, huge and malformed files, on wrong flags and on out-of-range values.
// Each run must end by itself with exit status 1 (2 for a usage error), no signal, one clear
// message on stderr naming the file (and its line and column or JSON path where the defect
// has one), leave no output file behind, and never touch an output that was already there.
//
// Covers every subcommand: validate, convert, eval, bench-engine, drive, run, compare, info,
// test-mf, plot, generate, bench and bench-merge.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "run.hpp"

namespace fs = std::filesystem;
using fuzzynav::test::run_fuzzynav;
using fuzzynav::test::RunResult;
using fuzzynav::test::source_dir;

namespace {

// The documented limits (docs/reliability.md; dsl::kMaxFileBytes, sim::kMaxScenarioFileBytes).
constexpr std::uintmax_t kRulebaseLimit = 16u << 20;
constexpr std::uintmax_t kVehicleLimit = 16u << 20;
constexpr std::uintmax_t kScenarioLimit = 64u << 20;
constexpr std::uintmax_t kCsvLimit = 64u << 20;
constexpr std::uintmax_t kExpectationsLimit = 16u << 20;
constexpr std::uintmax_t kSuiteLimit = 16u << 20;

const std::string kRulebase = "rulebases/rodic_mester.fll";
const std::string kVehicle = "scenarios/vehicles/robulab10.json";
const std::string kScenario = "scenarios/paper_s_bend_low_mu.json";
const std::string kExpectations = "rulebases/rodic_mester.expect.json";
const std::string kSuite = "scenarios/suites/smoke.json";
const std::vector<std::string> kInputs = {"course=0",       "proximityFwd=3", "proximityBck=3",
                                          "proximityRgt=3", "proximityLft=3", "motion=0.5"};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

// A fresh directory per test case (ctest runs cases in parallel, in separate processes).
fs::path fresh_directory(const std::string& name) {
  return fuzzynav::test::fresh_directory("bad_input", name);
}

bool running_as_root() { return ::geteuid() == 0; }

// The error diagnostics about `file`: lines "FILE: error: ..." or "FILE:LINE:COL: error: ...".
std::size_t diagnostics_about(const std::string& err, const std::string& file) {
  std::size_t n = 0;
  std::istringstream lines(err);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind(file + ":", 0) == 0 && line.find(": error:") != std::string::npos) ++n;
  return n;
}

// Every file below `dir`, with its content (the outputs' state before and after a run).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).string()] = read_text(entry.path());
  return files;
}

// What every refused run must show. `file` is the path the message must name.
void check_refused(const RunResult& r, const std::string& file, int exit_code) {
  INFO("stderr: " << r.err);
  INFO("stdout: " << r.out);
  CHECK(r.signal == 0);
  CHECK(r.exit_code == exit_code);
  CHECK(r.err.find(file) != std::string::npos);
  CHECK(r.err.find("error") != std::string::npos);
  // No exception text, sanitizer or assertion report leaked to the user.
  CHECK(r.err.find("terminate called") == std::string::npos);
  CHECK(r.err.find("Sanitizer") == std::string::npos);
  CHECK(r.err.find("json.exception") == std::string::npos);
  CHECK(r.err.find("std::") == std::string::npos);
}

// `FILE:LINE:COL: error:` with a line >= 1 (the defect's position).
bool names_position(const std::string& err, const std::string& file) {
  const std::regex pattern(std::regex_replace(file, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                           R"(:[1-9][0-9]*:[1-9][0-9]*: error:)");
  return std::regex_search(err, pattern);
}

// ---- the commands that read a file, each with a valid example of that file -------------------

struct FileCommand {
  std::string name;
  std::string extension;  // of the bad file
  std::string valid;      // a valid file of that kind (relative to the source tree)
  std::uintmax_t limit;   // documented size limit
  // The arguments, given the bad file and the output directory.
  std::function<std::vector<std::string>(const std::string& file, const fs::path& out)> args;
  std::vector<std::string> outputs;  // files the command writes into `out` (pre-seeded)
  bool quiet_stdout = false;         // stdout must stay empty on failure (results go there)
};

std::vector<FileCommand> file_commands(const fs::path& work) {
  // A scenario whose vehicle is the bad file (run reads the vehicle through the scenario).
  auto scenario_with_vehicle = [work](const std::string& vehicle) {
    nlohmann::json s = nlohmann::json::parse(read_text(source_dir() + "/" + kScenario));
    s["vehicle"] = vehicle;
    s["rulebase"] = source_dir() + "/" + kRulebase;
    s["timing"]["time_limit"] = 2.0;
    const fs::path path = work / ("scenario_for_" + fs::path(vehicle).filename().string());
    write_text(path, s.dump(2));
    return path.string();
  };
  return {
      {"validate",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"validate", f};
       },
       {},
       false},
      {"validate (JSON)",
       ".json",
       "fuzz/seeds/json_rulebase/rodic_mester.json",
       kRulebaseLimit,
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"validate", f};
       },
       {},
       false},
      {"validate (.fis)",
       ".fis",
       "fuzz/seeds/fis/rodic_mester.fis",
       kRulebaseLimit,
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"validate", f};
       },
       {},
       false},
      {"convert",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"convert", f, (out / "converted.json").string()};
       },
       {"converted.json"},
       false},
      {"eval",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path&) {
         std::vector<std::string> a{"eval", f};
         a.insert(a.end(), kInputs.begin(), kInputs.end());
         return a;
       },
       {},
       true},
      {"eval --csv",
       ".csv",
       "fuzz/seeds/eval_csv/header.csv",
       kCsvLimit,
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"eval", kRulebase, "--csv", f};
       },
       {},
       true},
      {"bench-engine",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"bench-engine", f, "--n", "10"};
       },
       {},
       true},
      {"drive",
       ".json",
       kVehicle,
       kVehicleLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"drive",  f,     "--wheels", "10,10",
                                         "--time", "0.2", "--out",    out.string()};
       },
       {"trace.csv"},
       false},
      {"run",
       ".json",
       kScenario,
       kScenarioLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"run", f, "--out", out.string()};
       },
       {"metrics.json", "trace.csv", "scenario.json"},
       false},
      {"run --dump-scenario",
       ".json",
       kScenario,
       kScenarioLimit,
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"run", f, "--dump-scenario"};
       },
       {},
       true},
      {"run --rulebase",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"run", kScenario, "--rulebase", f, "--out", out.string()};
       },
       {"metrics.json", "trace.csv", "scenario.json"},
       false},
      {"run (the scenario's vehicle)",
       ".json",
       kVehicle,
       kVehicleLimit,
       [scenario_with_vehicle](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"run", scenario_with_vehicle(f), "--out", out.string()};
       },
       {"metrics.json", "trace.csv", "scenario.json"},
       false},
      {"compare",
       ".json",
       kScenario,
       kScenarioLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"compare", f, "--out", out.string()};
       },
       {"comparison.json", "report.html"},
       false},
      {"compare --rulebase",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"compare", kScenario, "--rulebase", f, "--out", out.string()};
       },
       {"comparison.json", "report.html"},
       false},
      {"test-mf (rulebase)",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"test-mf", f, kExpectations};
       },
       {},
       true},
      {"test-mf (expectations)",
       ".json",
       kExpectations,
       kExpectationsLimit,
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"test-mf", kRulebase, f};
       },
       {},
       true},
      {"plot mf",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"plot", "mf", f, "-o", (out / "mf.svg").string()};
       },
       {"mf.svg"},
       false},
      {"plot surface",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"plot",         "surface", f,    "course",
                                         "proximityFwd", "speed",   "-o", (out / "surface.svg").string()};
       },
       {"surface.svg"},
       false},
      {"generate --vehicle",
       ".json",
       kVehicle,
       kVehicleLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"generate",  "room",
                                         "--seed",    "1",
                                         "--vehicle", f,
                                         "-o",        (out / "world.json").string(),
                                         "--svg",     (out / "world.svg").string()};
       },
       {"world.json", "world.svg"},
       false},
      {"bench (suite)",
       ".json",
       kSuite,
       kSuiteLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"bench", f, "--jobs", "1", "--quiet", "--out", out.string()};
       },
       {"runs.jsonl", "summary.json", "summary.md", "report.html"},
       false},
      {"bench --rulebase",
       ".fll",
       kRulebase,
       kRulebaseLimit,
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"bench", kSuite,    "--rulebase", f,           "--jobs",
                                         "1",     "--quiet", "--out",      out.string()};
       },
       {"runs.jsonl", "summary.json", "summary.md", "report.html"},
       false},
  };
}

// Runs `command` on `file` with its output directory pre-seeded with earlier outputs, and checks
// the run was refused and the outputs are exactly as they were.
RunResult run_and_check_outputs(const FileCommand& command, const std::string& file, const fs::path& out) {
  fs::remove_all(out);
  fs::create_directories(out);
  for (const std::string& name : command.outputs)
    write_text(out / name, "earlier output of a successful run\n");
  const auto before = snapshot(out);
  const RunResult r = run_fuzzynav(command.args(file, out));
  CHECK(snapshot(out) == before);  // nothing clobbered, nothing half-written or left behind
  if (command.quiet_stdout) CHECK(r.out.empty());
  return r;
}

// A valid file cut inside a record so that the rest is missing: JSON in its middle (an open
// object), FLL and .fis after a term type (its parameters missing), CSV in its last row.
std::string truncated(const std::string& text, const std::string& extension) {
  if (extension == ".fll" || extension == ".fis") {
    const std::string marker = extension == ".fll" ? "Gaussian " : "'gaussmf',";
    const std::size_t at = text.find(marker, text.size() / 2);
    REQUIRE(at != std::string::npos);
    return text.substr(0, at + marker.size());
  }
  if (extension == ".csv") return text.substr(0, text.rfind(',', text.size() - 2));
  return text.substr(0, text.size() / 2);
}

}  // namespace

TEST_CASE("bad input: missing, unreadable, empty, binary, truncated and huge files are refused cleanly",
          "[cli][bad-input]") {
  const fs::path work = fresh_directory("files");
  for (const FileCommand& command : file_commands(work)) {
    SECTION(command.name) {
      const fs::path out = work / "out";
      const std::string valid = read_text(source_dir() + "/" + command.valid);
      REQUIRE(!valid.empty());

      {
        INFO(command.name << ": missing file");
        const std::string file = (work / ("missing" + command.extension)).string();
        check_refused(run_and_check_outputs(command, file, out), file, 1);
      }
      {
        INFO(command.name << ": a directory in place of the file");
        const fs::path file = work / ("directory" + command.extension);
        fs::create_directories(file);
        const RunResult r = run_and_check_outputs(command, file.string(), out);
        check_refused(r, file.string(), 1);
        CHECK(r.err.find("directory") != std::string::npos);
      }
      if (running_as_root()) {
        static bool said = false;  // once per process, not once per section
        if (!said)
          WARN(
              "running as root: a chmod 000 file stays readable, so the unreadable-file case uses a "
              "directory only");
        said = true;
      } else {
        INFO(command.name << ": a file without read permission");
        const fs::path file = work / ("unreadable" + command.extension);
        write_text(file, valid);
        fs::permissions(file, fs::perms::none);
        check_refused(run_and_check_outputs(command, file.string(), out), file.string(), 1);
        fs::permissions(file, fs::perms::owner_all);
      }
      {
        INFO(command.name << ": empty file");
        const fs::path file = work / ("empty" + command.extension);
        write_text(file, "");
        const RunResult r = run_and_check_outputs(command, file.string(), out);
        check_refused(r, file.string(), 1);
        CHECK(diagnostics_about(r.err, file.string()) == 1);  // one message, not a cascade
      }
      {
        INFO(command.name << ": binary file");
        const fs::path file = work / ("binary" + command.extension);
        write_text(file, std::string("\x7f"
                                     "ELF\x02\x01\x01\0\0\0\xff\xfe\x80 binary\n",
                                     19));
        check_refused(run_and_check_outputs(command, file.string(), out), file.string(), 1);
      }
      {
        INFO(command.name << ": truncated file");
        const fs::path file = work / ("truncated" + command.extension);
        write_text(file, truncated(valid, command.extension));
        const RunResult r = run_and_check_outputs(command, file.string(), out);
        check_refused(r, file.string(), 1);
        CHECK(names_position(r.err, file.string()));
      }
      {
        INFO(command.name << ": a file one byte above the documented limit of " << command.limit);
        const fs::path file = work / ("huge" + command.extension);
        {
          std::ofstream create(file, std::ios::binary);
          create << valid;
        }
        fs::resize_file(file, command.limit + 1);  // sparse: no disk, no time
        const RunResult r = run_and_check_outputs(command, file.string(), out);
        check_refused(r, file.string(), 1);
        CHECK(r.err.find(std::to_string(command.limit)) != std::string::npos);  // names the limit
        CHECK(diagnostics_about(r.err, file.string()) == 1);
        fs::remove(file);
      }
    }
  }
}

namespace {

// `text` with the first `from` (which must be there) replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

// The 1-based line and column of the first `what` in `text`.
std::pair<int, int> position_of(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  REQUIRE(at != std::string::npos);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const std::size_t line_start = text.rfind('\n', at);
  const int column = static_cast<int>(at - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return {line, column};
}

struct Malformed {
  std::string what;
  std::string file_name;
  std::string source;  // the valid file it is made from
  std::string from, to;
  std::string at;  // the text the diagnostic points at (in the malformed file); empty: no position
  std::vector<std::string> says;  // the message names these (JSON path, expected/found, ...)
  std::function<std::vector<std::string>(const std::string& file, const fs::path& out)> args;
  std::vector<std::string> outputs;
};

}  // namespace

TEST_CASE("bad input: malformed and out-of-range content is reported at its line and column or JSON path",
          "[cli][bad-input]") {
  const fs::path work = fresh_directory("content");
  const std::string rulebase = source_dir() + "/" + kRulebase;
  auto run_scenario = [](const std::string& f, const fs::path& out) {
    return std::vector<std::string>{"run", f, "--out", out.string()};
  };
  auto validate = [](const std::string& f, const fs::path&) {
    return std::vector<std::string>{"validate", f};
  };
  auto drive = [](const std::string& f, const fs::path& out) {
    return std::vector<std::string>{"drive", f, "--wheels", "10,10", "--time", "0.2", "--out", out.string()};
  };
  // The scenario's relative vehicle and rulebase paths are made absolute: the file lives in `work`.
  const std::string scenario =
      replaced(replaced(read_text(source_dir() + "/" + kScenario), "\"vehicles/robulab10.json\"",
                        "\"" + source_dir() + "/" + kVehicle + "\""),
               "\"../rulebases/rodic_mester.fll\"", "\"" + rulebase + "\"");
  const std::vector<std::string> run_outputs = {"metrics.json", "trace.csv", "scenario.json"};

  const std::vector<Malformed> cases = {
      {"FLL: a misspelled term type",
       "misspelled.fll",
       read_text(rulebase),
       "term: RIGHT Gaussian",
       "term: RIGHT Gausian",
       "Gausian",
       {"Gaussian"},
       validate,
       {}},
      {"JSON rulebase: a rule without 'then'",
       "no_then.json",
       read_text(source_dir() + "/fuzz/seeds/json_rulebase/rodic_mester.json"),
       "is FORWARD then speed is HIGH",
       "is FORWARD speed is HIGH",
       "speed is HIGH",
       {"then"},
       validate,
       {}},
      {".fis: an unknown membership function",
       "bad_mf.fis",
       read_text(source_dir() + "/fuzz/seeds/fis/rodic_mester.fis"),
       "'RIGHT':'gaussmf'",
       "'RIGHT':'gaussian'",
       "",
       {"gaussian"},
       validate,
       {}},
      {"scenario: a negative physics step",
       "negative_step.json",
       scenario,
       "\"physics_step\": 0.001",
       "\"physics_step\": -0.001",
       "-0.001",
       {"/timing/physics_step"},
       run_scenario,
       run_outputs},
      {"scenario: mu = 0",
       "mu_zero.json",
       scenario,
       "\"mu\": 0.45",
       "\"mu\": 0",
       "0, \"rolling_resistance\"",
       {"/ground/mu"},
       run_scenario,
       run_outputs},
      {"scenario: mu < 0",
       "mu_negative.json",
       scenario,
       "\"mu\": 0.45",
       "\"mu\": -0.3",
       "-0.3",
       {"/ground/mu"},
       run_scenario,
       run_outputs},
      {"scenario: NaN (not JSON)",
       "nan.json",
       scenario,
       "\"mu\": 0.45",
       "\"mu\": NaN",
       "NaN",
       {"invalid JSON"},
       run_scenario,
       run_outputs},
      {"scenario: a number beyond a double",
       "overflow.json",
       scenario,
       "\"mu\": 0.45",
       "\"mu\": 1e999",
       "",
       {"1e999"},
       run_scenario,
       run_outputs},
      {"scenario: an unknown key",
       "unknown_key.json",
       scenario,
       "\"goal_radius\"",
       "\"goal_radious\"",
       "\"goal_radious\"",
       {"goal_radious"},
       run_scenario,
       run_outputs},
      {"scenario: NaN in compare",
       "nan_compare.json",
       scenario,
       "\"mu\": 0.45",
       "\"mu\": NaN",
       "NaN",
       {"invalid JSON"},
       [](const std::string& f, const fs::path& out) {
         return std::vector<std::string>{"compare", f, "--out", out.string()};
       },
       {"comparison.json", "report.html"}},
      {"vehicle: zero mass (drive)",
       "zero_mass.json",
       read_text(source_dir() + "/" + kVehicle),
       "\"mass\": {\"value\": 20,",
       "\"mass\": {\"value\": 0,",
       "",
       {"/inertia/mass"},
       drive,
       {"trace.csv"}},
      {"vehicle: negative wheel radius",
       "negative_radius.json",
       read_text(source_dir() + "/" + kVehicle),
       "\"wheel_radius\": {\"value\": 0.05,",
       "\"wheel_radius\": {\"value\": -0.05,",
       "",
       {"/geometry/wheel_radius"},
       drive,
       {"trace.csv"}},
      {"eval --csv: a cell that is not a number",
       "bad_cell.csv",
       read_text(source_dir() + "/fuzz/seeds/eval_csv/header.csv"),
       "0,3,3,3,3,0.5",
       "0,3,x3,3,3,0.5",
       "x3",
       {"x3", "proximityBck"},
       [](const std::string& f, const fs::path&) {
         return std::vector<std::string>{"eval", kRulebase, "--csv", f};
       },
       {}},
  };
  for (const Malformed& c : cases) {
    SECTION(c.what) {
      const fs::path file = work / c.file_name;
      const std::string text = replaced(c.source, c.from, c.to);
      write_text(file, text);
      const fs::path out = work / "out";
      fs::create_directories(out);
      for (const std::string& name : c.outputs)
        write_text(out / name, "earlier output of a successful run\n");
      const auto before = snapshot(out);
      const RunResult r = run_fuzzynav(c.args(file.string(), out));
      check_refused(r, file.string(), 1);
      CHECK(snapshot(out) == before);
      for (const std::string& word : c.says) CHECK(r.err.find(word) != std::string::npos);
      if (!c.at.empty()) {
        const auto [line, column] = position_of(text, c.at);
        CHECK(r.err.find(file.string() + ":" + std::to_string(line) + ":" + std::to_string(column) +
                         ": error:") != std::string::npos);
      }
    }
  }
}

TEST_CASE("bad input: a vehicle with zero mass or a rulebase that is not the navigator's, through a scenario",
          "[cli][bad-input]") {
  const fs::path work = fresh_directory("parts");
  const fs::path out = work / "out";
  fs::create_directories(out);
  write_text(out / "metrics.json", "earlier\n");
  const auto before = snapshot(out);
  nlohmann::json s = nlohmann::json::parse(read_text(source_dir() + "/" + kScenario));
  s["rulebase"] = source_dir() + "/" + kRulebase;

  SECTION("a zero-mass vehicle named by the scenario") {
    const fs::path vehicle = work / "zero_mass_vehicle.json";
    write_text(vehicle, replaced(read_text(source_dir() + "/" + kVehicle), "\"mass\": {\"value\": 20,",
                                 "\"mass\": {\"value\": 0,"));
    s["vehicle"] = vehicle.string();
    write_text(work / "scenario.json", s.dump(2));
    const RunResult r = run_fuzzynav({"run", (work / "scenario.json").string(), "--out", out.string()});
    check_refused(r, vehicle.string(), 1);
    CHECK(r.err.find("/inertia/mass") != std::string::npos);
  }
  SECTION("a rulebase whose inputs are not the navigator's six (--rulebase)") {
    s["vehicle"] = source_dir() + "/" + kVehicle;
    write_text(work / "scenario.json", s.dump(2));
    const std::string other = source_dir() + "/tests/dsl/data/valid/activations.fll";
    for (const std::string command : {"run", "compare"}) {
      const RunResult r = run_fuzzynav(
          {command, (work / "scenario.json").string(), "--rulebase", other, "--out", out.string()});
      INFO(command);
      check_refused(r, other, 1);
      CHECK(r.err.find("proximityFwd") != std::string::npos);  // names what is missing
    }
  }
  SECTION("a rulebase without the output 'yawrate'") {
    s["vehicle"] = source_dir() + "/" + kVehicle;
    const fs::path no_yawrate = work / "no_yawrate.fll";
    std::string text = read_text(source_dir() + "/" + kRulebase);
    text = std::regex_replace(text, std::regex("yawrate"), "turnrate");
    write_text(no_yawrate, text);
    s["rulebase"] = no_yawrate.string();
    write_text(work / "scenario.json", s.dump(2));
    const RunResult r = run_fuzzynav({"run", (work / "scenario.json").string(), "--out", out.string()});
    check_refused(r, no_yawrate.string(), 1);
    CHECK(r.err.find("yawrate") != std::string::npos);
  }
  CHECK(snapshot(out) == before);
}

TEST_CASE("bad input: wrong flags are usage errors (exit 2) and write nothing", "[cli][bad-input]") {
  const fs::path work = fresh_directory("flags");
  const std::string out = (work / "out").string();
  const std::vector<std::vector<std::string>> cases = {
      {"validate"},
      {"validate", kRulebase, "--no-such-flag"},
      {"convert", kRulebase},
      {"convert", kRulebase, (work / "out.txt").string()},  // unknown output format
      {"eval"},
      {"eval", kRulebase, "--backend", "matlab", "course=0"},
      {"eval", kRulebase, "--csv"},
      {"eval", kRulebase, "--csv", "x.csv", "--json"},
      {"bench-engine", kRulebase, "--n", "0"},
      {"bench-engine", kRulebase, "--n", "-5"},
      {"bench-engine", kRulebase, "--n", "many"},
      {"drive", kVehicle, "--out", out},
      {"drive", kVehicle, "--wheels", "1", "--out", out},
      {"drive", kVehicle, "--wheels", "1,1", "--dt", "fast", "--out", out},
      {"drive", kVehicle, "--wheels", "1,1", "--integrator", "euler", "--out", out},
      {"drive", kVehicle, "--controller", "pid", "--ref", "1,0", "--out", out},
      {"drive", kVehicle, "--wheels", "1,1"},
      {"run"},
      {"run", kScenario, "--controller", "pid", "--out", out},
      {"run", kScenario, "--engine", "matlab", "--out", out},
      {"run", kScenario, "--mu", "slippery", "--out", out},
      {"run", kScenario, "--mu", "0", "--out", out},
      {"run", kScenario, "--mu", "-0.5", "--out", out},
      {"run", kScenario, "--mu", "nan", "--out", out},
      {"run", kScenario, "--mu", "inf", "--out", out},
      {"run", kScenario, "--mu"},
      {"compare", kScenario},
      {"compare", kScenario, "--mu", "0", "--out", out},
      {"compare", kScenario, "--mu", "-1", "--out", out},
      {"compare", kScenario, "--engine", "none", "--out", out},
      {"info", "--bogus"},
      {"info", "extra"},
      {"test-mf", kRulebase},
      {"test-mf", kRulebase, kExpectations, "--bogus"},
      {"plot"},
      {"plot", "histogram", kRulebase, "-o", out},
      {"plot", "mf", kRulebase},
      {"plot", "mf", kRulebase, "-o", out, "--samples", "1"},
      {"plot", "surface", kRulebase, "course", "speed", "-o", out},
      {"plot", "surface", kRulebase, "course", "proximityFwd", "speed", "-o", out, "--grid", "1"},
      {"plot", "surface", kRulebase, "course", "proximityFwd", "speed", "-o", out, "--grid", "100000"},
      {"generate", "maze", "--seed", "1"},
      {"generate", "labyrinth", "--seed", "1", "-o", out},
      {"generate", "maze", "--seed", "-1", "-o", out},
      {"bench-engine", kRulebase, "--seed", "-1"},
      {"validate", kRulebase, "--coverage", "--seed", "-1"},
      {"bench", kSuite, "--jobs", "-1", "--out", out},
      {"bench", kSuite, "--integrator", "euler", "--out", out},
      {"drive", kVehicle, "--wheels", "1,1", "--mu", "3", "--out", out},
      {"run", kScenario, "--mu", "2.5", "--out", out},
      {"eval", kRulebase, "course=fast"},
      {"generate", "maze", "--seed", "many", "-o", out},
      {"generate", "barn", "--seed", "1", "--fill", "2", "-o", out},
      {"generate", "maze", "--seed", "1", "--no-such-setting", "3", "-o", out},
      {"bench", kSuite},
      {"bench", kSuite, "--jobs", "0", "--out", out},
      {"bench", kSuite, "--shard", "3/2", "--out", out},
      {"bench", kSuite, "--shard", "half", "--out", out},
      {"bench", kSuite, "--controllers", "pid", "--out", out},
      {"bench", kSuite, "--mu", "0", "--out", out},
      {"bench", kSuite, "--mu", "-0.45", "--out", out},
      {"bench", kSuite, "--mu", "0.45,0.45", "--out", out},
      {"bench", kSuite, "--engine", "matlab", "--out", out},
      {"bench-merge", "--out", out},
      {"bench-merge", (work / "a").string()},
  };
  for (const auto& args : cases) {
    std::string shown;
    for (const auto& a : args) shown += a + " ";
    INFO(shown);
    const RunResult r = run_fuzzynav(args);
    INFO("stderr: " << r.err);
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 2);
    CHECK(!r.err.empty());
    CHECK(r.err.find("std::") == std::string::npos);
    CHECK(!fs::exists(out));
    CHECK(!fs::exists(work / "out.txt"));
  }
}

// Out-of-range flag values: the project rule is exit 2 (a flag value that parses but is out of
// range is a usage error), in drive as in every command. The run is refused with a message
// naming the flag, writes nothing, and keeps an earlier trace.
TEST_CASE("bad input: out-of-range drive values are refused, naming the flag, keeping an earlier trace",
          "[cli][bad-input]") {
  const fs::path work = fresh_directory("values");
  const fs::path out = work / "out";
  fs::create_directories(out);
  write_text(out / "trace.csv", "earlier output of a successful run\n");
  const auto before = snapshot(out);
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--wheels", "10,10", "--dt", "-0.001"}, "--dt"},
      {{"--wheels", "10,10", "--dt", "0"}, "--dt"},
      {{"--wheels", "10,10", "--dt", "nan"}, "--dt"},
      {{"--wheels", "10,10", "--mu", "0"}, "--mu"},
      {{"--wheels", "10,10", "--mu", "-0.75"}, "--mu"},
      {{"--wheels", "10,10", "--time", "-1"}, "--time"},
      {{"--wheels", "10,10", "--time", "1e9"}, "--time"},
      {{"--wheels", "inf,1"}, "--wheels"},
      {{"--wheels", "10,10", "--slope", "95,0"}, "--slope"},
      {{"--controller", "dynamic", "--ref", "nan,0"}, "--ref"},
  };
  for (const auto& [flags, flag] : cases) {
    std::vector<std::string> args = {"drive", kVehicle};
    args.insert(args.end(), flags.begin(), flags.end());
    args.insert(args.end(), {"--out", out.string()});
    INFO(flags[flags.size() - 2] << " " << flags.back());
    const RunResult r = run_fuzzynav(args);
    INFO("stderr: " << r.err);
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(flag) != std::string::npos);
    CHECK(snapshot(out) == before);
  }
}

TEST_CASE("bad input: an output that cannot be written is an error naming it, and nothing else is written",
          "[cli][bad-input]") {
  const fs::path work = fresh_directory("outputs");
  // --out names an existing regular file, not a directory.
  const fs::path blocker = work / "a_file";
  write_text(blocker, "not a directory\n");
  const std::vector<std::vector<std::string>> cases = {
      {"drive", kVehicle, "--wheels", "10,10", "--time", "0.2", "--out", blocker.string()},
      {"run", kScenario, "--out", blocker.string()},
      {"compare", kScenario, "--out", blocker.string()},
      {"convert", kRulebase, (blocker / "x.json").string()},
  };
  for (const auto& args : cases) {
    INFO(args[0]);
    const RunResult r = run_fuzzynav(args);
    check_refused(r, blocker.string(), 1);
    CHECK(read_text(blocker) == "not a directory\n");
  }
  // convert onto an existing file that is a directory: refused, the directory kept as it was.
  const fs::path directory_target = work / "target.json";
  fs::create_directories(directory_target / "inside");
  const RunResult r = run_fuzzynav({"convert", kRulebase, directory_target.string()});
  check_refused(r, directory_target.string(), 1);
  CHECK(fs::is_directory(directory_target / "inside"));
  // No temporary file was left next to the targets.
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(work)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{"a_file", "target.json"});
}

// A vehicle and a rulebase the readers accept, each value plausible on its own (0.5 m wheels,
// 10 kN m motors, a navigator that asks for 950 m/s), whose wheels run away: the run must end
// as "diverged" with the time and the variable (beyond its physical bound), and write no NaN or
// infinity anywhere (issue 10, numerical safety). A 1 mg robot, which blew the integration up,
// is refused by the vehicle reader now (issue 19).
TEST_CASE("bad input: a run that diverges ends as 'diverged' and writes no NaN or infinity",
          "[cli][bad-input]") {
  const fs::path work = fresh_directory("diverge");
  const fs::path vehicle = work / "runaway.json";
  write_text(
      vehicle,
      replaced(replaced(read_text(source_dir() + "/" + kVehicle), "\"wheel_radius\": {\"value\": 0.05,",
                        "\"wheel_radius\": {\"value\": 0.5,"),
               "\"motor_torque_limit\": {\"value\": 3.0,", "\"motor_torque_limit\": {\"value\": 10000,"));
  std::string fast;
  for (const char* input :
       {"course", "proximityFwd", "proximityBck", "proximityRgt", "proximityLft", "motion"})
    fast += std::string("InputVariable: ") + input + "\n  range: -3 3\n  term: ALL Rectangle -4 4\n";
  fast +=
      "OutputVariable: speed\n  range: 0 1000\n  default: 0\n  aggregation: Maximum\n  defuzzifier: Centroid "
      "100\n"
      "  term: FAST Triangle 900 950 1000\nOutputVariable: yawrate\n  range: -1 1\n  default: 0\n"
      "  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: ZERO Triangle -0.1 0 0.1\n"
      "RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n"
      "  rule: if course is ALL and proximityFwd is ALL and proximityBck is ALL and proximityRgt is ALL and "
      "proximityLft is ALL and motion is ALL then speed is FAST and yawrate is ZERO\n";
  write_text(work / "fast.fll", fast);
  nlohmann::json s = nlohmann::json::parse(read_text(source_dir() + "/" + kScenario));
  s["vehicle"] = vehicle.string();
  s["rulebase"] = (work / "fast.fll").string();
  write_text(work / "scenario.json", s.dump(2));
  const fs::path out = work / "out";
  const RunResult r = run_fuzzynav(
      {"run", (work / "scenario.json").string(), "--controller", "kinematic", "--out", out.string()});
  INFO(r.err << r.out);
  CHECK(r.signal == 0);
  REQUIRE(fs::exists(out / "metrics.json"));
  const std::string metrics_text = read_text(out / "metrics.json");
  const auto metrics = nlohmann::json::parse(metrics_text);  // throws on a bare NaN/Infinity token
  CHECK(metrics["end_reason"] == "diverged");
  CHECK(metrics["diverged_time_s"].is_number());
  CHECK(metrics["diverged_time_s"].get<double>() > 0.0);
  CHECK(metrics["diverged_variable"].is_string());
  CHECK(!metrics["diverged_variable"].get<std::string>().empty());
  CHECK(r.out.find("diverged") != std::string::npos);
  const std::string trace = read_text(out / "trace.csv");
  CHECK(!trace.empty());
  const std::regex non_finite("nan|inf", std::regex::icase);
  CHECK_FALSE(std::regex_search(trace, non_finite));
  CHECK_FALSE(std::regex_search(metrics_text, non_finite));
}

// bench-merge reads directories written by bench: each must hold bench.json (the manifest) and
// runs.jsonl. Broken or foreign directories are refused, naming the file, and --out is untouched.
TEST_CASE("bad input: bench-merge refuses missing, foreign and broken bench directories",
          "[cli][bad-input]") {
  const fs::path work = fresh_directory("merge");
  const fs::path out = work / "merged";
  fs::create_directories(out);
  write_text(out / "runs.jsonl", "earlier output of a successful merge\n");
  const auto before = snapshot(out);
  const fs::path empty = work / "empty_dir";
  fs::create_directories(empty);
  const fs::path binary = work / "binary_manifest";
  fs::create_directories(binary);
  write_text(binary / "bench.json", std::string("\0\xff\xfe binary", 10));
  write_text(binary / "runs.jsonl", "");
  const fs::path truncated = work / "truncated_manifest";
  fs::create_directories(truncated);
  write_text(truncated / "bench.json", "{\"suite\": \"scenarios/suites/smoke.json\", \"suite_name\": ");
  write_text(truncated / "runs.jsonl", "");
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {work / "missing", "missing"},
      {empty, "bench.json"},
      {binary, "bench.json"},
      {truncated, "bench.json"},
  };
  for (const auto& [dir, file] : cases) {
    INFO(dir.string());
    const RunResult r =
        run_fuzzynav({"bench-merge", dir.string(), dir.string() + "_twin", "--out", out.string()});
    INFO("stderr: " << r.err);
    CHECK(r.signal == 0);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find(dir.string()) != std::string::npos);
    CHECK(r.err.find(file) != std::string::npos);
    CHECK(r.err.find("std::") == std::string::npos);
    CHECK(snapshot(out) == before);
  }
}
