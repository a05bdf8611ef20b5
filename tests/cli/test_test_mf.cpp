// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav test-mf, run as a user runs it: the shipped expectations in ctest, and the failures
// and file errors it must report.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;

namespace {

const std::string kData = "tests/cli/data/test_mf/";

std::string read(const std::string& path) {
  std::ifstream in(fuzzynav::test::source_dir() + "/" + path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int count_lines(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("test-mf: the shipped expectations pass on the paper's rulebase and its JSON twin",
          "[cli][test-mf]") {
  for (const std::string rulebase : {"rulebases/rodic_mester.fll", "rulebases/rodic_mester.json"}) {
    const auto r = run_fuzzynav({"test-mf", rulebase, "rulebases/rodic_mester.expect.json"});
    INFO(rulebase << "\n" << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.err.empty());
    const auto cases = nlohmann::json::parse(read("rulebases/rodic_mester.expect.json"))["cases"].size();
    CHECK(r.out == "test-mf: " + std::to_string(cases) + " of " + std::to_string(cases) + " cases passed\n");
  }
}

TEST_CASE("test-mf: the as-printed table fails the behaviour the paper describes", "[cli][test-mf]") {
  // The shipped expectations without the case on NOTHIGH, a term the as-printed file lacks.
  nlohmann::json expectations = nlohmann::json::parse(read("rulebases/rodic_mester.expect.json"));
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& c : expectations["cases"])
    if (c.dump().find("NOTHIGH") == std::string::npos) kept.push_back(c);
  REQUIRE(kept.size() + 1 == expectations["cases"].size());
  expectations["cases"] = kept;
  const auto path = std::filesystem::temp_directory_path() /
                    ("fuzzynav_test_mf_as_printed_" + std::to_string(::getpid()) + ".json");
  std::ofstream(path) << expectations.dump(2);
  const auto r = run_fuzzynav({"test-mf", "rulebases/rodic_mester_as_printed.fll", path.string()});
  std::filesystem::remove(path);
  CHECK(r.exit_code == 1);
  // Rows 4 and 13 test the right side: the robot turns towards a near left wall, and (row 5)
  // does not slow down beside one; row 10's ZERO is drowned by rows 6/7's `not HIGH` boxed in.
  CHECK(r.err.find("\"does not turn into a near left wall\": yawrate = ") != std::string::npos);
  CHECK(r.err.find("\"shifts right away from a near left wall\": speed = ") != std::string::npos);
  CHECK(r.err.find("\"crawls and shifts right when boxed in\": speed = ") != std::string::npos);
  CHECK(r.err.find(path.string() + ":") != std::string::npos);  // failures name the file, line and column
  CHECK(r.out.find(" failed\n") != std::string::npos);
}

TEST_CASE("test-mf: every condition form holds where it should", "[cli][test-mf]") {
  const auto r = run_fuzzynav({"test-mf", kData + "ramp.fll", kData + "conditions.expect.json"});
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(r.out == "test-mf: 7 of 7 cases passed\n");
}

TEST_CASE("test-mf: a broken expectation file fails, naming each failure with file, line, case and value",
          "[cli][test-mf]") {
  const auto r = run_fuzzynav({"test-mf", kData + "ramp.fll", kData + "broken.expect.json"});
  CHECK(r.exit_code == 1);
  CHECK(r.out == "test-mf: 1 of 6 cases passed, 5 failed\n");
  const std::string file = kData + "broken.expect.json";
  // The values are exact: LOW = 1 - x, the rule fires at x, BIG's centroid is 0.75.
  CHECK(r.err.find(file + ":5:66: case 1 \"LOW too high\": x LOW(0.25) = 0.75, expected >= 0.8\n") !=
        std::string::npos);
  CHECK(r.err.find(file + ":6:58: case 2 \"y too high\": y = 0.75, expected < 0.5 (inputs: x=0.3)\n") !=
        std::string::npos);
  CHECK(r.err.find(
            file +
            ":7:60: case 3 \"rule too weak\": rule 1 activation = 0.3, expected >= 0.5 (inputs: x=0.3)\n") !=
        std::string::npos);
  CHECK(
      r.err.find(file +
                 ":9:21: case 4 \"rule does not fall\": rule 1 activation goes from 0 to 0.1 between x=0 and "
                 "x=0.1, expected decreasing") != std::string::npos);
  CHECK(r.err.find(
            file +
            ":11:22: case 5 \"y undefined at x = 0\": y = nan at step 1 of 11 (x=0), expected not nan") !=
        std::string::npos);
  CHECK(r.err.find("case 6") == std::string::npos);
}

TEST_CASE("test-mf: a malformed file is reported whole, at lines and JSON paths, and nothing runs",
          "[cli][test-mf]") {
  const auto r = run_fuzzynav({"test-mf", kData + "ramp.fll", kData + "malformed.expect.json"});
  CHECK(r.exit_code == 1);
  CHECK(r.out.empty());
  const std::string file = kData + "malformed.expect.json";
  CHECK(r.err.find(file +
                   ":4:43: error: case 1 \"misspelt term\": unknown term 'LWO' of variable 'x'; did you mean "
                   "'LOW'? (at /cases/0/mf/1)") != std::string::npos);
  CHECK(r.err.find(file + ":5:66: error: case 2 \"bad condition\": condition '<== 3' does not parse") !=
        std::string::npos);
  CHECK(r.err.find(file +
                   ":6:53: error: case 3 \"misspelt key\": unknown key 'expct'; did you mean 'expect'?") !=
        std::string::npos);
  CHECK(
      r.err.find(file +
                 ":7:84: error: case 4 \"a sequence condition without a sweep\": 'nondecreasing' compares") !=
      std::string::npos);
  CHECK(r.err.find(file + ":8:59: error: case 5 \"no such rule\": no rule 3: rule block 1 has 2 rules") !=
        std::string::npos);
  CHECK(r.err.find(file + ":9:47: error: case 6 \"no such input\": unknown input 'w'; did you mean 'x'?") !=
        std::string::npos);
  CHECK(r.err.find(file + ":10:5: error: case 7: expected \"name\": a non-empty string") !=
        std::string::npos);
  CHECK(count_lines(r.err, ": error: ") == 8);
  CHECK(r.err.find("test-mf: " + file + " is invalid (8 errors); no case was run\n") != std::string::npos);
}

TEST_CASE("test-mf: bad files and arguments", "[cli][test-mf]") {
  const auto syntax = run_fuzzynav({"test-mf", kData + "ramp.fll", kData + "syntax.expect.json"});
  CHECK(syntax.exit_code == 1);
  CHECK(syntax.err.rfind(kData + "syntax.expect.json:4:3: error: invalid JSON: ", 0) == 0);
  const auto missing = run_fuzzynav({"test-mf", kData + "ramp.fll", "no/such/file.json"});
  CHECK(missing.exit_code == 1);
  CHECK(missing.err == "no/such/file.json: error: cannot open the expectations file\n");
  const auto bad_rulebase =
      run_fuzzynav({"test-mf", "no/such/rulebase.fll", kData + "conditions.expect.json"});
  CHECK(bad_rulebase.exit_code == 1);
  CHECK(bad_rulebase.err.rfind("no/such/rulebase.fll: error: ", 0) == 0);
  const auto binary = run_fuzzynav({"test-mf", kData + "ramp.fll", "tests/dsl/data/errors/binary.fll"});
  CHECK(binary.exit_code == 1);
  CHECK(binary.signal == 0);
  // Refused by the bounded reader at the first NUL byte, with its position.
  CHECK(binary.err.rfind("tests/dsl/data/errors/binary.fll:3:1: error: binary file (NUL byte at offset 8)",
                         0) == 0);
  CHECK(run_fuzzynav({"test-mf", kData + "ramp.fll"}).exit_code == 2);
}
