// SPDX-License-Identifier: GPL-3.0-or-later
// Navigator files (nav/navigator.hpp): the shipped navigators read, the paper's equals the built-in
// default, the writer's output reads back to the same navigator, and every defect is reported at
// its position: golden diagnostics, tests/nav/data/errors/NAME.json -> NAME.expect (regenerate
// with FUZZYNAV_UPDATE_GOLDEN=1 test_nav "[golden]", then review the diff).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/diagnostic.hpp"
#include "dsl/rulebase.hpp"
#include "nav/navigator.hpp"

using namespace fuzzynav;
namespace fs = std::filesystem;

namespace {

const fs::path kSource(FUZZYNAV_SOURCE_DIR);
const fs::path kErrors = kSource / "tests" / "nav" / "data" / "errors";

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

fuzzy::EngineModel rulebase(const std::string& name) {
  dsl::LoadResult loaded = dsl::load_rulebase(kSource / "rulebases" / name);
  REQUIRE(loaded.model);
  return std::move(*loaded.model);
}

// The diagnostics of reading tests/nav/data/errors/NAME.json (and, when it reads, of binding it
// to rodic_mester.fll), as `fuzzynav run` prints them.
std::string diagnose(const std::string& name) {
  const std::string file = name + ".json";
  const nav::NavigatorLoad load = nav::parse_navigator(read(kErrors / file), file, kErrors);
  if (!load.ok()) return common::format(load.diagnostics);
  const nav::NavigatorBind bound =
      nav::bind_navigator(*load.spec, rulebase("rodic_mester.fll"), "rodic_mester.fll");
  return common::format(bound.diagnostics);
}

void check_golden(const std::string& name) {
  const std::string text = diagnose(name);
  const fs::path expect = kErrors / (name + ".expect");
  if (std::getenv("FUZZYNAV_UPDATE_GOLDEN")) std::ofstream(expect, std::ios::binary) << text;
  REQUIRE(fs::exists(expect));
  INFO("diagnostics of " << name << ".json:\n" << text);
  CHECK(!text.empty());
  CHECK(text == read(expect));
}

}  // namespace

#define GOLDEN(name, what) \
  TEST_CASE("navigator diagnostic: " what, "[golden][navigator]") { check_golden(name); }

GOLDEN("unknown_member", "unknown members, with suggestions, at their names")
GOLDEN("unknown_feature", "an unknown feature, with a suggestion, in both spellings")
GOLDEN("out_of_range", "values out of range and of the wrong kind, an unknown planner")
GOLDEN("missing_members", "a missing inputs object and an output that is no name")
GOLDEN("sector_needs_parameters", "a sector without its centre, previous_output without its output")
GOLDEN("planner_without_map", "a planner needs the map")
GOLDEN("duplicate_member", "a member given twice")
GOLDEN("syntax_error", "a JSON syntax error at its byte")
GOLDEN("not_an_object", "a document that is no object")
GOLDEN("nothing_seen_below_range", "cross-member checks: nothing_seen and range, the occupied threshold")
GOLDEN("bind_errors", "binding to a rulebase: unknown inputs and outputs, an input without a feature")

// Every navigator file shipped in scenarios/navigators/, so that a new one is checked too.
static std::vector<fs::path> shipped_navigators() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios" / "navigators"))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST_CASE("the shipped navigators read and bind to their rulebases", "[navigator]") {
  const std::vector<fs::path> files = shipped_navigators();
  REQUIRE(files.size() >= 4);  // paper, eight_sectors, planned, planned_sectors at least
  for (const fs::path& file : files) {
    const nav::NavigatorLoad load = nav::load_navigator(file);
    INFO(file.filename().string() << ": " << common::format(load.diagnostics));
    REQUIRE(load.ok());
    CHECK(load.diagnostics.empty());
    REQUIRE_FALSE(load.spec->rulebase.empty());
    dsl::LoadResult model = dsl::load_rulebase(load.spec->rulebase);
    REQUIRE(model.model);
    const nav::NavigatorBind bound = nav::bind_navigator(*load.spec, *model.model, load.spec->rulebase);
    INFO(common::format(bound.diagnostics));
    REQUIRE(bound.navigator);
    CHECK(bound.navigator->features.size() == model.model->inputs.size());
  }
}

TEST_CASE("paper.json is the built-in default navigator", "[navigator]") {
  nav::NavigatorLoad load = nav::load_navigator(kSource / "scenarios" / "navigators" / "paper.json");
  REQUIRE(load.ok());
  nav::NavigatorSpec file = *load.spec;
  nav::NavigatorSpec built_in = nav::paper_navigator();
  CHECK(file.name == built_in.name);
  // The built-in one leaves the rulebase to the run; the file names the paper's.
  CHECK(fs::path(file.rulebase).filename() == "rodic_mester.fll");
  CHECK(built_in.rulebase.empty());
  file.rulebase.clear();
  file.description = built_in.description;
  CHECK(nav::to_json_text(file) == nav::to_json_text(built_in));
  CHECK_FALSE(built_in.map.enabled);
  CHECK_FALSE(built_in.planner.enabled);
  CHECK_FALSE(built_in.recovery.enabled);
  CHECK_FALSE(built_in.scanner.enabled);
}

TEST_CASE("a navigator written with every default reads back to the same navigator", "[navigator]") {
  for (const fs::path& file : shipped_navigators()) {
    const nav::NavigatorLoad load = nav::load_navigator(file);
    REQUIRE(load.ok());
    const std::string written = nav::to_json_text(*load.spec, file.parent_path());
    const nav::NavigatorLoad again = nav::parse_navigator(written, "written.json", file.parent_path());
    INFO(file.filename().string() << ":\n" << written << common::format(again.diagnostics));
    REQUIRE(again.ok());
    CHECK(nav::to_json_text(*again.spec, file.parent_path()) == written);
    CHECK(again.spec->rulebase == load.spec->rulebase);
  }
}

TEST_CASE("a navigator file that is missing, empty or too large is refused", "[navigator]") {
  CHECK_FALSE(nav::load_navigator(kSource / "no-such-navigator.json").ok());
  CHECK_FALSE(nav::parse_navigator("", "empty.json").ok());
  const std::string huge(nav::kMaxNavigatorFileBytes + 1, ' ');
  const nav::NavigatorLoad load = nav::parse_navigator(huge, "huge.json");
  REQUIRE_FALSE(load.ok());
  CHECK(load.diagnostics[0].message.find("limit") != std::string::npos);
}

TEST_CASE("the feature catalogue names every feature once", "[navigator]") {
  std::vector<std::string> names;
  for (const nav::FeatureInfo& info : nav::feature_catalogue()) {
    CHECK(nav::name_of(info.kind) == info.name);
    CHECK(std::find(names.begin(), names.end(), std::string(info.name)) == names.end());
    names.emplace_back(info.name);
    CHECK_FALSE(info.help.empty());
  }
  CHECK(names.size() == 9);
}
