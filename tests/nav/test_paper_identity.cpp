// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's navigator, now a navigator file (scenarios/navigators/paper.json), gives the
// metrics it gave before navigator files existed, bit for bit, on every shipped scenario with
// both controllers and on every run of the shipped suites: tests/nav/data/paper_golden.txt holds
// the hash of each run's metrics as main computed them at 8b9ad7d (the file says how).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "common/diagnostic.hpp"
#include "dsl/rulebase.hpp"
#include "nav/navigator.hpp"
#include "experiment/records.hpp"
#include "experiment/runner.hpp"
#include "sim/run.hpp"
#include "sim/run_output.hpp"
#include "sim/suite.hpp"
#include "vehicle/params_json.hpp"

using namespace fuzzynav;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

const fs::path kSource(FUZZYNAV_SOURCE_DIR);

const std::map<std::string, std::string>& golden() {
  static const std::map<std::string, std::string> table = [] {
    std::map<std::string, std::string> t;
    std::ifstream in(kSource / "tests" / "nav" / "data" / "paper_golden.txt");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const std::size_t space = line.rfind(' ');
      t[line.substr(0, space)] = line.substr(space + 1);
    }
    return t;
  }();
  return table;
}

// The fields that existed before issue 14, as the golden file hashed them: everything but the
// clocks, the fingerprint (its scenario text now has a navigator member) and the new metrics.
const std::set<std::string> kNotHashed{"wall_time_s",     "real_time_factor", "cpu_time_s",    "fingerprint",
                                       "replans",         "planning_cpu_s",   "mapping_cpu_s", "recoveries",
                                       "map_cells_known", "navigator"};

std::string hash_of(const Json& object) {
  std::map<std::string, std::string> fields;
  for (const auto& [key, value] : object.items()) {
    if (kNotHashed.count(key)) continue;
    if (key == "regions") {
      for (const auto& [name, region] : value.items())
        fields["rms_center_deviation_m." + name] = region["rms_center_deviation_m"].dump();
      continue;
    }
    fields[key] = value.dump();
  }
  std::string text;
  for (const auto& [key, value] : fields) text += key + "=" + value + "\n";
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(experiment::fnv1a64(text)));
  return hex;
}

// paper.json bound to a rulebase (as `fuzzynav run --navigator scenarios/navigators/paper.json`).
struct PaperNavigator {
  fuzzy::EngineModel model;
  std::unique_ptr<fuzzy::Evaluator> evaluator;
  nav::Navigator navigation;
  explicit PaperNavigator(const std::string& rulebase) {
    nav::NavigatorLoad spec = nav::load_navigator(kSource / "scenarios" / "navigators" / "paper.json");
    REQUIRE(spec.ok());
    dsl::LoadResult loaded = dsl::load_rulebase(rulebase.empty() ? spec.spec->rulebase : rulebase);
    REQUIRE(loaded.model);
    model = std::move(*loaded.model);
    evaluator = fuzzy::make_evaluator("native", model);
    nav::NavigatorBind bound = nav::bind_navigator(*spec.spec, model, rulebase);
    REQUIRE(bound.navigator);
    navigation = std::move(*bound.navigator);
  }
};

vehicle::Params vehicle_of(const std::string& file) {
  if (file.empty()) return vehicle::table_a1();
  const vehicle::ParamsLoad load = vehicle::load_params_file(file);
  REQUIRE(load.ok());
  return *load.params;
}

void check_scenario(const std::string& name) {
  sim::ScenarioLoad load = sim::load_scenario(kSource / "scenarios" / name);
  REQUIRE(load.scenario);
  const PaperNavigator paper(load.scenario->rulebase);
  vehicle::Params params = vehicle_of(load.scenario->vehicle);
  params.time_step = load.scenario->timing.physics_step;
  for (const auto kind : {sim::ControllerKind::Kinematic, sim::ControllerKind::Dynamic}) {
    sim::Scenario scenario = *load.scenario;
    scenario.controller = kind;
    const sim::World world(scenario);
    sim::RunSetup setup{&scenario, &world, &params, paper.evaluator.get(), &paper.navigation};
    sim::RunOptions options;
    options.regions = sim::regions_from_metadata(scenario);
    options.record_trace = false;
    const sim::Metrics m = sim::run(setup, options).metrics;
    const std::string key = "scenario:" + name + "|" + std::string(sim::name_of(kind));
    REQUIRE(golden().count(key));
    INFO(key << ": " << sim::metrics_json(m));
    CHECK(hash_of(Json::parse(sim::metrics_json(m))) == golden().at(key));
  }
}

// Every run of a suite, or the runs whose index is `part` modulo `parts`.
void check_suite(const std::string& name, std::size_t part = 0, std::size_t parts = 1) {
  sim::SuiteLoad load = sim::load_suite(kSource / "scenarios" / "suites" / (name + ".json"));
  REQUIRE(load.suite);
  const PaperNavigator paper(load.suite->rulebase);
  const vehicle::Params params = vehicle_of(load.suite->vehicle);
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  const sim::SuiteWorlds worlds = sim::expand_suite(*load.suite, sim::footprint_of(params), threads);
  REQUIRE(worlds.diagnostics.empty());
  std::vector<sim::ControllerKind> kinds;
  for (const std::string& c : load.suite->controllers)
    for (const auto& [n, kind] : sim::controller_names())
      if (n == c) kinds.push_back(kind);
  std::vector<experiment::BatchRun> runs;
  const std::vector<experiment::BatchRun> all = experiment::plan_runs(worlds.worlds, kinds, load.suite->mu);
  for (std::size_t i = part; i < all.size(); i += parts) runs.push_back(all[i]);
  experiment::BatchContext context;
  context.vehicle = &params;
  context.navigator = paper.evaluator.get();
  context.navigation = &paper.navigation;
  context.nominal_speed = load.suite->nominal_speed;
  std::size_t checked = 0;
  std::vector<std::string> wrong;
  experiment::run_batch(
      worlds.worlds, runs, context, threads, [&](std::size_t i, const sim::RunResult& result) {
        const experiment::BatchRun& run = runs[i];
        const sim::SuiteWorld& world = worlds.worlds[run.world];
        const std::string line = experiment::run_record_line(world, run, result.metrics, context);
        const std::string key = "suite:" + name + "|" + world.id + "|" +
                                std::string(sim::name_of(run.controller)) + "|" + Json(run.mu).dump();
        const auto found = golden().find(key);
        if (found == golden().end() || found->second != hash_of(Json::parse(line)))
          wrong.push_back(key + ": " + line);
        ++checked;
      });
  CHECK(checked == runs.size());
  CHECK(runs.size() >= all.size() / parts);
  for (const std::string& w : wrong) FAIL_CHECK("differs from before navigator files: " << w);
}

}  // namespace

TEST_CASE("the golden file covers every shipped scenario and suite run", "[paper][identity]") {
  std::size_t scenarios = 0, suites = 0;
  for (const auto& [key, hash] : golden()) {
    scenarios += key.rfind("scenario:", 0) == 0;
    suites += key.rfind("suite:", 0) == 0;
  }
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios"))
    files += entry.is_regular_file() && entry.path().extension() == ".json";
  CHECK(scenarios == 2 * files);  // both controllers
  CHECK(suites == 40 + 496);      // smoke.json, standard.json
}

TEST_CASE("paper navigator: every shipped scenario, both controllers, byte-identical metrics",
          "[paper][identity]") {
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios"))
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      check_scenario(entry.path().filename());
}

TEST_CASE("paper navigator: smoke suite, byte-identical metrics", "[paper][identity]") {
  check_suite("smoke");
}
TEST_CASE("paper navigator: standard suite 1/4, byte-identical metrics", "[paper][identity]") {
  check_suite("standard", 0, 4);
}
TEST_CASE("paper navigator: standard suite 2/4, byte-identical metrics", "[paper][identity]") {
  check_suite("standard", 1, 4);
}
TEST_CASE("paper navigator: standard suite 3/4, byte-identical metrics", "[paper][identity]") {
  check_suite("standard", 2, 4);
}
TEST_CASE("paper navigator: standard suite 4/4, byte-identical metrics", "[paper][identity]") {
  check_suite("standard", 3, 4);
}
