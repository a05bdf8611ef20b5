// SPDX-License-Identifier: GPL-3.0-or-later
// The reliability battery, second round (issue 19): the defects a hostile test found, one
// TEST_CASE per class of defect, each checking the mechanism in every command it applies to
// (docs/reliability.md lists the classes). The first round is test_bad_input.cpp.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "run.hpp"

namespace fs = std::filesystem;
using fuzzynav::test::run_fuzzynav;
using fuzzynav::test::run_fuzzynav_file_size_limit;
using fuzzynav::test::run_fuzzynav_stdout_to;

namespace {

const std::string kRulebase = "rulebases/rodic_mester.fll";
const std::vector<std::string> kInputs = {"course=0",       "proximityFwd=3", "proximityBck=3",
                                          "proximityRgt=3", "proximityLft=3", "motion=0.5"};

fs::path fresh_directory(const std::string& name) {
  return fuzzynav::test::fresh_directory("reliability", name);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

}  // namespace

TEST_CASE("reliability: devices and pipes are read only up to the limit, and never a NUL byte",
          "[cli][reliability]") {
  // /dev/zero and /dev/urandom have no size; they were read until memory ran out. Now the first
  // NUL byte ends the read (urandom has one within a few hundred bytes, almost surely: the
  // chance of 64 MiB without one is nil).
  for (const std::string device : {"/dev/zero", "/dev/urandom"}) {
    INFO(device);
    const auto csv = run_fuzzynav({"eval", kRulebase, "--csv", device});
    CHECK(csv.exit_code == 1);
    CHECK(csv.err.rfind(device + ":", 0) == 0);
    CHECK(csv.err.find("NUL byte") != std::string::npos);
    const auto rulebase = run_fuzzynav({"validate", device});
    CHECK(rulebase.exit_code == 1);
  }
  // A pipe (stdin) with more than the CSV limit (64 MiB) is refused while reading.
  std::string rows = "course,proximityFwd,proximityBck,proximityRgt,proximityLft,motion\n";
  const std::string row = "0,3,3,3,3,0.5\n";
  while (rows.size() <= (64u << 20)) rows += row;
  const auto piped = run_fuzzynav({"eval", kRulebase, "--csv", "/dev/stdin"}, rows);
  CHECK(piped.exit_code == 1);
  CHECK(piped.err.find("more than 67108864 bytes, the limit") != std::string::npos);
  CHECK(piped.out.empty());
}

TEST_CASE("reliability: a failed write to stdout is exit status 1, in every command", "[cli][reliability]") {
  const fs::path dir = fresh_directory("stdout");
  const std::vector<std::vector<std::string>> commands = {
      with({"eval", kRulebase}, kInputs),
      {"eval", kRulebase, "--csv", "rulebases/rodic_mester.inputs.csv"},
      {"validate", "--json", kRulebase},
      {"generate", "maze", "--seed", "1", "-o", "-"},
      {"run", "scenarios/paper_labyrinth.json", "--dump-scenario"},
      {"bench-engine", kRulebase, "--json", "--n", "100"},
      {"compare", "scenarios/paper_s_bend_low_mu.json", "--json", "--out", (dir / "cmp").string()},
      {"--help"},
  };
  for (const auto& command : commands) {
    INFO(command[0]);
    const auto r = run_fuzzynav_stdout_to(command, "/dev/full");
    CHECK(r.exit_code == 1);
    CHECK(r.signal == 0);
    CHECK(r.err.find("cannot write to standard output") != std::string::npos);
  }
}

TEST_CASE("reliability: a JSON key given twice is an error at the second, in every JSON reader",
          "[cli][reliability]") {
  const fs::path dir = fresh_directory("duplicates");
  // test-mf: the first condition would have been dropped and the case passed.
  const fs::path expect = dir / "twice.expect.json";
  write_text(
      expect,
      "{\"cases\": [{\"name\": \"x\", \"inputs\": {\"course\": 0, \"proximityFwd\": 3, \"proximityBck\": 3,"
      " \"proximityRgt\": 3, \"proximityLft\": 3, \"motion\": 1},\n"
      "  \"expect\": {\"speed\": \"<= 0\", \"speed\": \">= 0\"}}]}\n");
  const auto mf = run_fuzzynav({"test-mf", kRulebase, expect.string()});
  CHECK(mf.exit_code == 1);
  CHECK(mf.err.rfind(expect.string() + ":2:31: error: duplicate key \"speed\"", 0) == 0);

  // A scenario, a vehicle file and a suite: a key repeated at the top level.
  struct Case {
    std::string source, key, file;
    std::vector<std::string> command;
  };
  const std::vector<Case> cases = {
      {"scenarios/paper_labyrinth.json", "\"goal_radius\"", "s.json", {"run", "", "--dump-scenario"}},
      {"scenarios/vehicles/robulab10.json",
       "\"note\"",
       "v.json",
       {"drive", "", "--wheels", "1,1", "--time", "0.1"}},
      {"scenarios/suites/smoke.json", "\"name\"", "u.json", {"bench", "", "--out", (dir / "b").string()}},
  };
  for (const Case& c : cases) {
    INFO(c.source);
    std::string text = read_text(c.source);
    const std::size_t at = text.find(c.key);
    REQUIRE(at != std::string::npos);
    const std::size_t comma = text.find(',', at);  // "key": value, -> "key": value, "key": value,
    text.insert(comma + 1, " " + text.substr(at, comma - at + 1));
    const fs::path file = dir / c.file;
    write_text(file, text);
    std::vector<std::string> command = c.command;
    command[1] = file.string();
    if (command[0] == "drive") command.insert(command.end(), {"--out", (dir / "d").string()});
    const auto r = run_fuzzynav(command);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("duplicate key " + c.key) != std::string::npos);
    CHECK(r.err.rfind(file.string() + ":", 0) == 0);
  }
  CHECK_FALSE(fs::exists(dir / "b"));
  CHECK_FALSE(fs::exists(dir / "d"));
}

TEST_CASE("reliability: CSV files with a byte order mark, and malformed name=value arguments",
          "[cli][reliability]") {
  const fs::path dir = fresh_directory("csv");
  const fs::path bom = dir / "bom.csv";
  write_text(bom,
             "\xEF\xBB\xBF"
             "course,proximityFwd,proximityBck,proximityRgt,proximityLft,motion\r\n0,3,3,3,3,1\r\n");
  const auto r = run_fuzzynav({"eval", kRulebase, "--csv", bom.string()});
  CHECK(r.exit_code == 0);
  CHECK(r.out.rfind("speed,yawrate\n", 0) == 0);
  // "=0.5" has no name: the command line is wrong by itself, a usage error.
  const auto nameless = run_fuzzynav({"eval", kRulebase, "=0.5"});
  CHECK(nameless.exit_code == 2);
  CHECK(nameless.err.find("no input name") != std::string::npos);
}

TEST_CASE("reliability: a command that fails leaves none of its outputs", "[cli][reliability]") {
  const fs::path dir = fresh_directory("sets");
  // A disk that fills up after the first few kilobytes (RLIMIT_FSIZE): trace.csv fails, and
  // neither scenario.json nor the directories made for the run may stay.
  const auto run = run_fuzzynav_file_size_limit(
      {"run", "scenarios/paper_labyrinth.json", "--out", (dir / "run" / "a").string()}, 32 * 1024);
  CHECK(run.exit_code == 1);
  CHECK(run.err.find("write failed") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "run"));
  const auto compare = run_fuzzynav_file_size_limit(
      {"compare", "scenarios/paper_labyrinth.json", "--out", (dir / "cmp").string()}, 32 * 1024);
  CHECK(compare.exit_code == 1);
  CHECK_FALSE(fs::exists(dir / "cmp"));
  // One output cannot be written: the other, already made, is not left behind.
  const auto generate = run_fuzzynav({"generate", "maze", "--seed", "1", "-o",
                                      (dir / "no" / "x.json").string(), "--svg", (dir / "ok.svg").string()});
  CHECK(generate.exit_code == 1);
  CHECK(generate.err.find("the directory '" + (dir / "no").string() + "' does not exist") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "ok.svg"));
  // An existing directory keeps what it held; a failed command adds nothing to it.
  fs::create_directories(dir / "kept");
  write_text(dir / "kept" / "notes.txt", "mine");
  const auto into = run_fuzzynav_file_size_limit(
      {"run", "scenarios/paper_labyrinth.json", "--out", (dir / "kept").string()}, 32 * 1024);
  CHECK(into.exit_code == 1);
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir / "kept"))
    left.push_back(entry.path().filename().string());
  CHECK(left == std::vector<std::string>{"notes.txt"});
  // The same commands with room to write succeed and leave their files.
  const auto ok = run_fuzzynav({"run", "scenarios/paper_s_bend_low_mu.json", "--out", (dir / "ok").string()});
  CHECK(ok.exit_code == 0);
  CHECK(fs::exists(dir / "ok" / "metrics.json"));
  CHECK(fs::exists(dir / "ok" / "trace.csv"));
}

TEST_CASE("reliability: '-' is stdout for every single-file output, and two outputs may not share a path",
          "[cli][reliability]") {
  const fs::path dir = fresh_directory("paths");
  const auto mf = run_fuzzynav({"plot", "mf", kRulebase, "-o", "-"});
  CHECK(mf.exit_code == 0);
  CHECK(mf.out.rfind("<svg", 0) == 0);
  CHECK(mf.err.find("-: membership functions") != std::string::npos);  // the summary moves to stderr
  CHECK_FALSE(fs::exists(fs::path(fuzzynav::test::source_dir()) / "-"));
  const auto svg =
      run_fuzzynav({"generate", "maze", "--seed", "1", "-o", (dir / "m.json").string(), "--svg", "-"});
  CHECK(svg.exit_code == 0);
  CHECK(svg.out.rfind("<svg", 0) == 0);
  CHECK(fs::exists(dir / "m.json"));
  const auto same = run_fuzzynav({"generate", "maze", "--seed", "1", "-o", (dir / "same.svg").string(),
                                  "--svg", (dir / "." / "same.svg").string()});
  CHECK(same.exit_code == 2);
  CHECK(same.err.find("-o and --svg name the same file") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "same.svg"));
  const auto to_dir = run_fuzzynav({"plot", "mf", kRulebase, "-o", (dir / "sub").string() + "/"});
  CHECK(to_dir.exit_code == 1);
  CHECK(to_dir.err.find("it names a directory (a file name is needed)") != std::string::npos);
}

TEST_CASE("reliability: numbers and lists on the command line are checked, never clamped or swallowed",
          "[cli][reliability]") {
  const fs::path dir = fresh_directory("flags");
  const std::string huge = "99999999999999999999999999";
  for (const auto& command : std::vector<std::vector<std::string>>{
           {"generate", "maze", "--seed", huge, "-o", (dir / "m.json").string()},
           {"bench-engine", kRulebase, "--seed", huge},
           {"validate", kRulebase, "--coverage", "--seed", huge},
           {"bench-engine", kRulebase, "--n", "2000000000"},
           {"bench-engine", kRulebase, "--n", huge},
           {"generate", "room", "--seed", "1", "--min-size", "2", "--max-size", "1", "-o",
            (dir / "r.json").string()},
           {"bench", "scenarios/suites/smoke.json", "--controllers", ",", "--out", (dir / "b").string()},
           {"bench", "scenarios/suites/smoke.json", "--mu", ",", "--out", (dir / "b").string()},
           {"bench", "scenarios/suites/smoke.json", "--mu", "0.75,,0.45", "--out", (dir / "b").string()},
       }) {
    INFO(command[0] << " " << command[command.size() > 3 ? 3 : 1]);
    const auto r = run_fuzzynav(command);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("see fuzzynav") != std::string::npos);
    CHECK(r.err.find("std::") == std::string::npos);  // no exception text reaches a user
    CHECK(r.err.find("--out is required") == std::string::npos);
  }
  const auto n = run_fuzzynav({"bench-engine", kRulebase, "--n", "2000000000"});
  CHECK(n.err.find("from 1 to 1000000") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "m.json"));
  CHECK_FALSE(fs::exists(dir / "b"));
}

namespace {

// The S-bend scenario with `edit` applied, written to DIR/NAME; paths made absolute.
fs::path edited_scenario(const fs::path& dir, const std::string& name,
                         const std::function<void(nlohmann::json&)>& edit) {
  const fs::path source = fs::path(fuzzynav::test::source_dir()) / "scenarios" / "paper_s_bend_low_mu.json";
  nlohmann::json scenario = nlohmann::json::parse(read_text(source));
  for (const char* key : {"rulebase", "vehicle"})
    if (scenario.contains(key))
      scenario[key] = (source.parent_path() / scenario[key].get<std::string>()).string();
  edit(scenario);
  const fs::path file = dir / name;
  write_text(file, scenario.dump(2));
  return file;
}

}  // namespace

TEST_CASE("reliability: a start inside a solid or a target inside an obstacle is refused at its position",
          "[cli][reliability]") {
  const fs::path dir = fresh_directory("placement");
  const auto ring = edited_scenario(dir, "ring.json", [](nlohmann::json& s) {
    s["obstacles"].push_back(
        {{"type", "circle"},
         {"center",
          s["start"].is_object() ? nlohmann::json::array({s["start"]["x"], s["start"]["y"]}) : s["start"]},
         {"radius", 1e5}});
  });
  const auto post = edited_scenario(dir, "post.json", [](nlohmann::json& s) {
    s["obstacles"].push_back({{"type", "circle"},
                              {"center", {s["start"]["x"].get<double>() + 0.2, s["start"]["y"]}},
                              {"radius", 0.1}});
  });
  const auto target = edited_scenario(dir, "target.json", [](nlohmann::json& s) {
    s["obstacles"].push_back({{"type", "rectangle"}, {"center", s["target"]}, {"size", {0.5, 0.5}}});
  });
  for (const auto& [file, member] :
       std::vector<std::pair<fs::path, std::string>>{{ring, "start"}, {post, "start"}, {target, "target"}}) {
    INFO(file.string());
    for (const std::string command : {"run", "compare"}) {
      const auto r = run_fuzzynav({command, file.string(), "--out", (dir / ("out_" + command)).string()});
      CHECK(r.exit_code == 1);
      CHECK(r.err.find("(at /" + member + ")") != std::string::npos);
      // FILE:LINE:COL: the member's position in the file.
      CHECK(std::regex_search(r.err, std::regex("^" + file.string() + ":[0-9]+:[0-9]+: error: ")));
      CHECK_FALSE(fs::exists(dir / ("out_" + command)));
    }
  }
}

TEST_CASE("reliability: timing, polygons and physics steps outside what the loop can run are refused",
          "[cli][reliability]") {
  const fs::path dir = fresh_directory("timing");
  const auto slow =
      edited_scenario(dir, "slow.json", [](nlohmann::json& s) { s["timing"]["physics_step"] = 0.01; });
  const auto r = run_fuzzynav({"run", slow.string(), "--out", (dir / "o").string()});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("must not exceed the controller's period (0.005 s)") != std::string::npos);
  CHECK(r.err.find("(at /timing/physics_step)") != std::string::npos);
  // A symmetric bowtie: zero signed area, but the reason is that it crosses itself.
  const auto bowtie = edited_scenario(dir, "bowtie.json", [](nlohmann::json& s) {
    s["obstacles"].push_back({{"type", "polygon"}, {"points", {{10, 1}, {11, 2}, {11, 1}, {10, 2}}}});
  });
  const auto b = run_fuzzynav({"run", bowtie.string(), "--dump-scenario"});
  CHECK(b.exit_code == 1);
  CHECK(b.err.find("crosses itself: its edge from point 0 to 1 meets the edge from point 2 to 3") !=
        std::string::npos);
  // drive: the scenario format's physics-step limits.
  for (const std::string dt : {"1e-19", "1e-9"}) {
    const auto d = run_fuzzynav({"drive", "scenarios/vehicles/robulab10.json", "--wheels", "20,20", "--time",
                                 "1", "--dt", dt, "--out", (dir / "d").string()});
    CHECK(d.exit_code == 2);
    CHECK(d.err.find("--dt must be in [1e-05, 0.1] s") != std::string::npos);
  }
  const auto closed = run_fuzzynav({"drive", "scenarios/vehicles/robulab10.json", "--controller", "dynamic",
                                    "--ref", "1,0", "--dt", "0.01", "--out", (dir / "d").string()});
  CHECK(closed.exit_code == 2);
  CHECK(closed.err.find("at most the controller's period") != std::string::npos);
}

TEST_CASE("reliability: non-physical vehicles and ranges too wide for a double are refused",
          "[cli][reliability]") {
  const fs::path dir = fresh_directory("physics");
  std::string vehicle =
      read_text(fs::path(fuzzynav::test::source_dir()) / "scenarios/vehicles/robulab10.json");
  const std::string inertia = "\"yaw_inertia\": {\"value\": ";
  const std::size_t at = vehicle.find(inertia);
  REQUIRE(at != std::string::npos);
  const std::size_t end = vehicle.find(',', at);
  vehicle.replace(at, end - at, inertia + "1e-12");
  write_text(dir / "light.json", vehicle);
  const auto v = run_fuzzynav({"drive", (dir / "light.json").string(), "--wheels", "20,20", "--time", "1",
                               "--out", (dir / "d").string()});
  CHECK(v.exit_code == 1);
  CHECK(v.err.find("yaw_inertia") != std::string::npos);
  CHECK(v.err.find("is not plausible for a wheeled robot") != std::string::npos);
  CHECK(std::regex_search(v.err, std::regex("light\\.json:[0-9]+:[0-9]+: error: ")));
  // The unit the program compared is in the message (the file gives milliseconds).
  std::string step = read_text(fs::path(fuzzynav::test::source_dir()) / "scenarios/vehicles/robulab10.json");
  const std::string ms = "\"time_step\": {\"value\": 1,";
  REQUIRE(step.find(ms) != std::string::npos);
  step.replace(step.find(ms), ms.size(), "\"time_step\": {\"value\": 1e9,");
  write_text(dir / "step.json", step);
  const auto t =
      run_fuzzynav({"drive", (dir / "step.json").string(), "--wheels", "1,1", "--out", (dir / "d").string()});
  CHECK(t.exit_code == 1);
  CHECK(t.err.find("must be in (0, 0.1] s, got 1e+06 s") != std::string::npos);

  write_text(dir / "wide.fll",
             "InputVariable: x\n  range: -1e308 1e308\n  term: A Triangle -1 0 1\n"
             "OutputVariable: y\n  range: 0 1\n  default: nan\n  defuzzifier: Centroid 100\n"
             "  term: B Triangle 0 0.5 1\nRuleBlock: r\n  rule: if x is A then y is B\n");
  const auto w = run_fuzzynav({"validate", (dir / "wide.fll").string()});
  CHECK(w.exit_code == 1);
  CHECK(w.err.find("wide.fll:2:10: error: range -1e308 1e308 is wider than a double can hold") !=
        std::string::npos);
}

TEST_CASE("reliability: messages name the real limit and the position", "[cli][reliability]") {
  const fs::path dir = fresh_directory("messages");
  for (const std::string resolution : {"100000001", "2000000"}) {
    write_text(dir / "res.fll",
               "InputVariable: x\n  range: 0 1\n  term: A Triangle 0 0.5 1\n"
               "OutputVariable: y\n  range: 0 1\n  default: nan\n  defuzzifier: Centroid " +
                   resolution +
                   "\n  term: B Triangle 0 0.5 1\nRuleBlock: r\n  rule: if x is A then y is B\n");
    const auto r = run_fuzzynav({"validate", (dir / "res.fll").string()});
    CHECK(r.exit_code == 1);
    CHECK(
        r.err.find("res.fll:7:25: error: resolution of Centroid must be a whole number from 1 to 1000000") !=
        std::string::npos);
  }
  write_text(dir / "many.fis", "[System]\nName='many'\nType='mamdani'\nNumInputs=1000000\nNumOutputs=1\n");
  const auto fis = run_fuzzynav({"validate", (dir / "many.fis").string()});
  CHECK(fis.exit_code == 1);
  CHECK(fis.err.find("NumInputs=1000000 is more than the limit of 100000") != std::string::npos);
}

TEST_CASE("reliability: test-mf refuses conditions and sweeps that can check nothing", "[cli][reliability]") {
  const fs::path dir = fresh_directory("test_mf");
  const std::string inputs =
      "\"inputs\": {\"course\": 0, \"proximityFwd\": 3, \"proximityBck\": 3, \"proximityRgt\": 3, "
      "\"proximityLft\": 3, \"motion\": 1}";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"nan.json", "{\"cases\": [{\"name\": \"x\", " + inputs + ", \"expect\": {\"speed\": \"<= nan\"}}]}"},
      {"empty.json", "{\"cases\": []}"},
      {"sweep.json", "{\"cases\": [{\"name\": \"x\", " + inputs +
                         ", \"sweep\": {\"variable\": \"course\", \"from\": 1e308, \"to\": -1e308, "
                         "\"steps\": 3}, \"expect\": {\"speed\": \">= 0\"}}]}"},
  };
  for (const auto& [name, text] : files) {
    INFO(name);
    write_text(dir / name, text);
    const auto r = run_fuzzynav({"test-mf", kRulebase, (dir / name).string()});
    CHECK(r.exit_code == 1);
    CHECK(r.err.rfind((dir / name).string() + ":1:", 0) == 0);
  }
}

TEST_CASE("reliability: coverage of a huge rulebase is bounded in time and marked partial",
          "[cli][reliability]") {
  const fs::path dir = fresh_directory("coverage");
  // One input, 1000 terms, 1000 rules: inside every limit of the format; took 827 s before.
  std::string fll = "InputVariable: x\n  range: 0 1000\n";
  for (int k = 0; k < 1000; ++k)
    fll += "  term: T" + std::to_string(k) + " Triangle " + std::to_string(k - 1) + " " + std::to_string(k) +
           " " + std::to_string(k + 1) + "\n";
  fll +=
      "OutputVariable: y\n  range: 0 1\n  default: nan\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n"
      "  term: LOW Triangle 0 0.25 0.5\n  term: HIGH Triangle 0.5 0.75 1\n"
      "RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n";
  for (int k = 0; k < 1000; ++k)
    fll += "  rule: if x is T" + std::to_string(k) + " then y is " + (k % 2 ? "HIGH" : "LOW") + "\n";
  write_text(dir / "huge.fll", fll);
  const auto r = run_fuzzynav({"validate", (dir / "huge.fll").string(), "--coverage", "--json",
                               "--time-limit", "1", "--samples", "100000000"});
  INFO(r.err);
  CHECK(r.exit_code == 0);  // a partial result is a warning (exit 1 with --strict)
  const auto report = nlohmann::json::parse(r.out);
  const auto& coverage = report.at("files").at(0).at("coverage");
  CHECK(coverage["partial"] == true);
  CHECK(coverage["partial_reason"].get<std::string>().find("time limit (1 s)") != std::string::npos);
  CHECK(coverage["sampled"]["samples"].get<long long>() < 100000000);
  const auto big_budget =
      run_fuzzynav({"validate", (dir / "huge.fll").string(), "--coverage", "--budget", "100000000"});
  CHECK(big_budget.exit_code == 2);
  CHECK(big_budget.err.find("from 0 to 10000000") != std::string::npos);
}
