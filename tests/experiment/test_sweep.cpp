// SPDX-License-Identifier: GPL-3.0-or-later
// The sweep: LIST syntax, --set/--scale options and their errors, the grid, pointer resolution
// into the scenario, the vehicle file and the navigator (and its usage errors, before anything
// runs), the rulebase that follows an edited navigator, and runs that give the same records on
// any number of threads.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiment/sweep.hpp"
#include "experiment/sweep_report.hpp"
#include "experiment/usage_error.hpp"

using namespace fuzzynav::experiment;
namespace fs = std::filesystem;

namespace {

const std::string kScenario = std::string(FUZZYNAV_SOURCE_DIR) + "/scenarios/paper_s_bend_low_mu.json";

std::vector<double> numbers(const SweepList& list) {
  std::vector<double> v;
  for (const SweepValue& value : list.values) v.push_back(std::get<double>(value));
  return v;
}

// The message of the UsageError that `f` throws ("" when it throws none).
template <typename F>
std::string usage_error(F f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

SweepRequest request(std::vector<std::pair<SweepMode, std::string>> options) {
  SweepRequest q;
  q.scenario = kScenario;
  for (const auto& [mode, text] : options) q.options.push_back(parse_sweep_option(text, mode));
  return q;
}

}  // namespace

TEST_CASE("sweep: LIST is v1,v2,..., A:B:N or A:B:N:log", "[sweep]") {
  CHECK(numbers(parse_sweep_list("1,0.1,0.03", true, "x")) == std::vector<double>{1, 0.1, 0.03});
  CHECK(numbers(parse_sweep_list(" 2 , +3 ,-1e-3", true, "x")) == std::vector<double>{2, 3, -1e-3});
  CHECK(numbers(parse_sweep_list("0:1:5", true, "x")) == std::vector<double>{0, 0.25, 0.5, 0.75, 1});
  CHECK(numbers(parse_sweep_list("3:1:3", true, "x")) == std::vector<double>{3, 2, 1});  // descending
  CHECK(numbers(parse_sweep_list("0.5:7:1", true, "x")) == std::vector<double>{0.5});
  const SweepList log = parse_sweep_list("0.01:1:5:log", true, "x");
  CHECK(log.log);
  REQUIRE(log.values.size() == 5);
  // Geometric: each value 10^0.5 times the one before; the ends exactly as given.
  CHECK(std::get<double>(log.values[0]) == 0.01);
  CHECK(std::get<double>(log.values[4]) == 1.0);
  for (std::size_t i = 1; i < 5; ++i)
    CHECK(std::get<double>(log.values[i]) / std::get<double>(log.values[i - 1]) == Approx(std::sqrt(10.0)));
  CHECK_FALSE(parse_sweep_list("0:1:5", true, "x").log);

  // --set takes words too: true/false, or strings.
  const SweepList words = parse_sweep_list("rk4,semi-implicit-euler,true,0.5", false, "x");
  REQUIRE(words.values.size() == 4);
  CHECK(std::get<std::string>(words.values[0]) == "rk4");
  CHECK(std::get<bool>(words.values[2]) == true);
  CHECK(std::get<double>(words.values[3]) == 0.5);

  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"", "the list of values is empty"},
           {"1,,2", "an empty value in '1,,2'"},
           {"fast", "values must be numbers, got 'fast'"},
           {"1,2:3:4", "a range A:B:N stands alone, without commas"},
           {"1:2", "a range is A:B:N or A:B:N:log, got '1:2'"},
           {"1:2:3:lin", "a range is A:B:N or A:B:N:log"},
           {"1:2:0", "a range's N must be a whole number from 1 to 10000, got '0'"},
           {"1:2:2.5", "a range's N must be a whole number"},
           {"1:2:10001", "a range's N must be a whole number from 1 to 10000"},
           {"a:2:3", "a range's ends must be numbers"},
           {"0:1:3:log", "a log range needs ends > 0"},
           {"1e400", "values must be numbers, got '1e400'"},
           {"nan", "values must be numbers, got 'nan'"},
           {"inf", "values must be numbers, got 'inf'"}}) {
    INFO(text);
    const std::string error = usage_error([&t = text] { parse_sweep_list(t, true, "--scale X"); });
    CHECK(error.rfind("--scale X: ", 0) == 0);
    CHECK(error.find(message) != std::string::npos);
  }
}

TEST_CASE("sweep: options name their pointers, the grid is their product", "[sweep]") {
  const SweepOption o = parse_sweep_option(
      "vehicle:/tire/longitudinal/B/value, /ground/mu,scenario:/sensors/range=1,0.5", SweepMode::Scale);
  REQUIRE(o.pointers.size() == 3);
  CHECK(o.pointers[0].document == SweepDocument::Vehicle);
  CHECK(o.pointers[0].pointer == "/tire/longitudinal/B/value");
  CHECK(o.pointers[0].text() == "vehicle:/tire/longitudinal/B/value");
  CHECK(o.pointers[1].document == SweepDocument::Scenario);
  CHECK(o.pointers[2].text() == "/sensors/range");
  CHECK(o.label() == "x vehicle:/tire/longitudinal/B/value+/ground/mu+/sensors/range");
  CHECK(parse_sweep_option("navigator:/look_ahead=1", SweepMode::Set).pointers[0].document ==
        SweepDocument::Navigator);

  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"/ground/mu", "expected POINTERS=LIST"},
           {"ground/mu=1", "'ground/mu' is not a JSON pointer: it starts with '/'"},
           {"vehicle:=1", "is not a JSON pointer"},
           {"/a~2b=1", "'~' must be followed by 0 or 1"},
           {"/ground/mu=", "the list of values is empty"}}) {
    INFO(text);
    CHECK(usage_error([&t = text] { parse_sweep_option(t, SweepMode::Set); }).find(message) !=
          std::string::npos);
  }
  CHECK(usage_error([&] {
          parse_sweep_option("/name=fast", SweepMode::Scale);
        }).find("values must be numbers") != std::string::npos);

  // The grid: the first option slowest, the last fastest.
  const std::vector<SweepOption> options{parse_sweep_option("/a=1,2", SweepMode::Set),
                                         parse_sweep_option("/b=10,20,30", SweepMode::Set)};
  const std::vector<std::vector<std::size_t>> grid = sweep_grid(options);
  REQUIRE(grid.size() == 6);
  CHECK(grid[0] == std::vector<std::size_t>{0, 0});
  CHECK(grid[1] == std::vector<std::size_t>{0, 1});
  CHECK(grid[3] == std::vector<std::size_t>{1, 0});
  CHECK(grid[5] == std::vector<std::size_t>{1, 2});
  CHECK(sweep_grid(std::vector<SweepOption>{options[0]}).size() == 2);

  // The same pointer twice, and a grid beyond the limit, are refused.
  const std::vector<SweepOption> twice{parse_sweep_option("/a,/b=1", SweepMode::Set),
                                       parse_sweep_option("/b=2,3", SweepMode::Scale)};
  CHECK(usage_error([&] { check_sweep_options(twice); }).find("/b is moved by two options") !=
        std::string::npos);
  const std::vector<SweepOption> big{parse_sweep_option("/a=0:1:200", SweepMode::Set),
                                     parse_sweep_option("/b=0:1:51", SweepMode::Set)};
  CHECK(usage_error([&] { check_sweep_options(big); }).find("more than 10000 points") != std::string::npos);
}

TEST_CASE("sweep: pointers resolve into the scenario and the vehicle, or name what is wrong", "[sweep]") {
  std::ostringstream err;
  // A scale of both tire stiffnesses and a set of the sensor range: 2 x 2 points.
  SweepRequest q =
      request({{SweepMode::Scale, "vehicle:/tire/longitudinal/B/value,vehicle:/tire/lateral/B/value=1,0.1"},
               {SweepMode::Set, "/sensors/range=2,1.5"}});
  q.controllers = {"dynamic"};
  const std::optional<SweepPlan> plan = plan_sweep(q, err);
  INFO(err.str());
  REQUIRE(plan);
  REQUIRE(plan->points.size() == 4);
  REQUIRE(plan->runs.size() == 4);
  // Point 2 is (0.1, 2): the vehicle's B values are Table A1's times 0.1.
  const SweepPoint& p = plan->points[2];
  CHECK(std::get<double>(p.values[0]) == 0.1);
  CHECK(std::get<double>(p.values[1]) == 2.0);
  REQUIRE(p.parameters.size() == 3);
  CHECK(p.parameters[0].first == "vehicle:/tire/longitudinal/B/value");
  CHECK(std::get<double>(p.parameters[0].second) == 0.0985 * 0.1);
  CHECK(std::get<double>(p.parameters[1].second) == 0.1884 * 0.1);
  CHECK(p.parameters[2].first == "/sensors/range");
  CHECK(plan->worlds[3].scenario.sensors.range == 1.5);
  CHECK(plan->worlds[2].scenario.sensors.range == 2.0);
  // Points with the same vehicle share it; the rulebase is compiled once.
  CHECK(plan->points[0].vehicle == plan->points[1].vehicle);
  CHECK(plan->points[0].vehicle != plan->points[2].vehicle);
  CHECK(plan->navigators.size() == 1);
  // No --mu: each point runs on its own floor.
  CHECK(plan->runs[0].mu == 0.45);
  CHECK(plan->runs[0].key == "point/0|dynamic|0.45");

  const auto error_of = [&](std::vector<std::pair<SweepMode, std::string>> options,
                            std::vector<double> mu = {}) {
    SweepRequest bad = request(std::move(options));
    bad.mu = std::move(mu);
    std::ostringstream ignored;
    return usage_error([&] { plan_sweep(bad, ignored); });
  };
  CHECK(error_of({{SweepMode::Scale, "vehicle:/tire/longitudinal/B/valu=1,2"}}) ==
        "--scale vehicle:/tire/longitudinal/B/valu: the vehicle file at point 0 (x "
        "vehicle:/tire/longitudinal/B/valu = "
        "1) has no /tire/longitudinal/B/valu: there is no member \"valu\" at /tire/longitudinal/B; did you "
        "mean "
        "/tire/longitudinal/B/value?");
  CHECK(error_of({{SweepMode::Set, "/groud/mu=0.5"}})
            .find("has no /groud/mu: there is no member \"groud\" at /; "
                  "did you mean /ground?") != std::string::npos);
  CHECK(error_of({{SweepMode::Set, "/walls/7/closed=true"}})
            .find("/walls has 1 elements: there is no element 7") != std::string::npos);
  CHECK(error_of({{SweepMode::Set, "/ground=0.5"}}).find("/ground is an object, not a number") !=
        std::string::npos);
  CHECK(error_of({{SweepMode::Scale, "vehicle:/inertia/mass=2"}})
            .find("/inertia/mass is an object, not a number: --scale multiplies a number (the value is at "
                  "/inertia/mass/value)") != std::string::npos);
  CHECK(error_of({{SweepMode::Scale, "/name=2"}}).find("/name is a string, not a number") !=
        std::string::npos);
  CHECK(error_of({{SweepMode::Set, "/stuck/enabled=3"}}).find("/stuck/enabled is a boolean, not a number") !=
        std::string::npos);
  // Values the field's range refuses: the reader's message, naming the pointer and the point.
  const std::string mu = error_of({{SweepMode::Set, "/ground/mu=0.5,3"}});
  CHECK(mu.rfind("--set /ground/mu: at point 1 (/ground/mu = 3) the scenario is refused: ", 0) == 0);
  CHECK(mu.find("(at /ground/mu)") != std::string::npos);
  const std::string mass = error_of({{SweepMode::Scale, "vehicle:/inertia/mass/value=1,-1"}});
  CHECK(mass.rfind("--scale vehicle:/inertia/mass/value: at point 1", 0) == 0);
  CHECK(mass.find("the vehicle (") != std::string::npos);
  CHECK(error_of({{SweepMode::Set, "navigator:/look_ahead=1"}}) ==
        "--set navigator:/look_ahead: the resolved navigator (fuzzynav run --dump-navigator) has no "
        "/look_ahead: there is no member \"look_ahead\" at / (it has name, description, rulebase, inputs, "
        "outputs, scanner, layers)");
  CHECK(
      error_of({{SweepMode::Set, "/ground/mu=0.3"}}, {0.5}).find("and --mu both set the floor's friction") !=
      std::string::npos);
  CHECK(error_of({}).find("give at least one --set or --scale option") != std::string::npos);
}

TEST_CASE("sweep: the same records on 1 and 2 threads, and summary.csv has a row per record", "[sweep]") {
  const fs::path root = fs::temp_directory_path() / ("fuzzynav_test_sweep_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::vector<std::vector<std::string>> lines;
  for (const unsigned jobs : {1u, 2u}) {
    SweepRequest q = request({{SweepMode::Set, "/sensors/range=2,1.2"}});
    q.mu = {0.45, 0.3};
    q.jobs = jobs;
    q.quiet = true;
    q.out = root / std::to_string(jobs);
    std::ostringstream err;
    const std::optional<SweepOutcome> outcome = run_sweep(q, err);
    INFO(err.str());
    REQUIRE(outcome);
    CHECK(outcome->records.size() == 8);  // 2 points x 2 controllers x 2 mu
    std::vector<std::string> comparable;
    for (const RunRecord& r : outcome->records) comparable.push_back(comparable_record(r.line));
    lines.push_back(comparable);
    const auto first = nlohmann::ordered_json::parse(outcome->records.front().line);
    std::vector<std::string> keys;
    for (const auto& item : first.items()) keys.push_back(item.key());
    REQUIRE(keys.size() > 5);
    CHECK(std::vector<std::string>(keys.begin(), keys.begin() + 5) ==
          std::vector<std::string>{"point", "parameters", "controller", "mu", "reached_goal"});
    CHECK(first["point"] == nlohmann::ordered_json::array({2.0}));
    CHECK(first["parameters"]["/sensors/range"] == 2.0);
    CHECK(first["controller"] == "kinematic");
    CHECK(first["mu"] == 0.45);
  }
  CHECK(lines[0] == lines[1]);
  fs::remove_all(root);
}

TEST_CASE("sweep: navigator: pointers edit the resolved navigator and its rulebase follows", "[sweep]") {
  const std::string root = FUZZYNAV_SOURCE_DIR;
  const std::string paper_navigator = root + "/scenarios/navigators/paper.json";
  const std::string variant = "../../tests/cli/data/rodic_mester_turn_when_blocked.fll";  // from its folder
  std::ostringstream err;
  // --navigator names the paper's navigator file, whose rulebase beats the scenario's: a point
  // that sets navigator:/rulebase runs that rulebase (relative to the navigator's folder, as in
  // the file), and each rulebase is compiled once.
  SweepRequest q =
      request({{SweepMode::Set, "navigator:/rulebase=../../rulebases/rodic_mester.fll," + variant},
               {SweepMode::Set, "navigator:/inputs/course/clamp=true,false"}});
  q.inputs.navigator = paper_navigator;
  q.controllers = {"dynamic"};
  const std::optional<SweepPlan> plan = plan_sweep(q, err);
  INFO(err.str());
  REQUIRE(plan);
  REQUIRE(plan->points.size() == 4);
  CHECK(plan->points[0].rulebase_path == root + "/rulebases/rodic_mester.fll");
  CHECK(plan->points[1].rulebase_path == root + "/rulebases/rodic_mester.fll");
  CHECK(plan->points[2].rulebase_path == root + "/tests/cli/data/rodic_mester_turn_when_blocked.fll");
  CHECK(plan->navigators.size() == 4);  // 2 rulebases x 2 navigators (clamp or not)
  CHECK(std::get<std::string>(plan->points[2].parameters[0].second) == variant);
  CHECK(std::get<bool>(plan->points[1].parameters[1].second) == false);
  // Each point's navigator is the edited one: its fingerprint differs, its clamp is set.
  CHECK(plan->points[0].context.fingerprint_inputs != plan->points[1].context.fingerprint_inputs);
  CHECK(plan->points[0].context.navigation->spec.inputs.front().clamp);
  CHECK_FALSE(plan->points[1].context.navigation->spec.inputs.front().clamp);

  const auto error_of = [&](std::vector<std::pair<SweepMode, std::string>> options, RunInputs inputs = {}) {
    SweepRequest bad = request(std::move(options));
    bad.inputs = std::move(inputs);
    std::ostringstream ignored;
    return usage_error([&] { plan_sweep(bad, ignored); });
  };
  // Without --navigator, the scenario's rulebase comes before its (built-in) navigator's: setting
  // the navigator's would change nothing, and says so.
  CHECK(error_of({{SweepMode::Set, "navigator:/rulebase=" + root + "/rulebases/rodic_mester.fll"}})
            .find("--set navigator:/rulebase: the run's rulebase is the scenario's rulebase " + root +
                  "/rulebases/rodic_mester.fll, which comes before a navigator's") != std::string::npos);
  RunInputs with_rulebase;
  with_rulebase.navigator = paper_navigator;
  with_rulebase.rulebase = root + "/rulebases/rodic_mester.fll";
  CHECK(error_of({{SweepMode::Set, "navigator:/rulebase=" + variant}}, with_rulebase)
            .find("the run's rulebase is --rulebase ") != std::string::npos);
  CHECK(error_of({{SweepMode::Set, "navigator:/rulebase=" + variant}, {SweepMode::Set, "/rulebase=x.fll"}})
            .find("both set the run's rulebase") != std::string::npos);
  // A value the navigator reader refuses names the pointer and the point.
  RunInputs paper;
  paper.navigator = paper_navigator;
  const std::string refused = error_of({{SweepMode::Set, "navigator:/scanner/rays=360,0"}}, paper);
  CHECK(refused.rfind(
            "--set navigator:/scanner/rays: at point 1 (navigator:/scanner/rays = 0) the navigator (" +
                paper_navigator + ") is refused: ",
            0) == 0);
  // A navigator file that does not read is invalid input, reported with its position.
  RunInputs missing;
  missing.navigator = root + "/no_such_navigator.json";
  SweepRequest absent = request({{SweepMode::Set, "navigator:/inputs/course/clamp=false"}});
  absent.inputs = missing;
  std::ostringstream absent_err;
  CHECK_FALSE(plan_sweep(absent, absent_err));
  CHECK(absent_err.str().find("no_such_navigator.json") != std::string::npos);
}
