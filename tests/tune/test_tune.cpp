// SPDX-License-Identifier: GPL-3.0-or-later
// run_tune end to end: known parameters recovered from data made by a perturbed rulebase, the
// same result at any --jobs, --resume after a kill equal to an uninterrupted run, Pareto fronts
// of non-dominated members, validation with early stopping, and the suite objective measuring
// each candidate as bench does.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common.hpp"
#include "dsl/rulebase.hpp"
#include "experiment/bench.hpp"
#include "experiment/runner.hpp"
#include "sim/suite.hpp"
#include "tune/tune.hpp"

using namespace fuzzynav;
namespace fs = std::filesystem;

namespace {

const fuzzy::EngineModel& paper() {
  static const fuzzy::EngineModel model = test::load_model("rulebases/rodic_mester.fll");
  return model;
}

double& gaussian(fuzzy::EngineModel& m, std::size_t output, std::size_t term, bool mean) {
  auto& g = std::get<fuzzy::Gaussian>(m.outputs[output].terms[term].shape);
  return mean ? g.mean : g.standard_deviation;
}

// The paper's navigator with speed.HIGH, speed.LOW and yawrate.TURNLEFT moved.
fuzzy::EngineModel truth() {
  fuzzy::EngineModel m = paper();
  gaussian(m, 0, 4, true) = 1.42;   // speed.HIGH.mean 1.3
  gaussian(m, 0, 4, false) = 0.26;  // speed.HIGH.standard_deviation 0.3
  gaussian(m, 0, 2, true) = 0.36;   // speed.LOW.mean 0.4
  gaussian(m, 1, 4, true) = 1.2;    // yawrate.TURNLEFT.mean 1.3
  return m;
}

tune::TuneRequest data_request(const tune::DataSet& data, const fs::path& out) {
  tune::TuneRequest r;
  r.model = paper();
  r.rulebase = "rulebases/rodic_mester.fll";
  r.format = dsl::Format::Fll;
  r.space.free = {"speed.HIGH.*", "speed.LOW.mean", "yawrate.TURNLEFT.mean"};
  r.space.fix = {"*.height"};
  r.data = &data;
  r.data_file = "made.csv";
  r.optimiser = {"cmaes", 400, 0, 1, 1};
  r.jobs = 2;
  r.quiet = true;
  r.out = out;
  r.command = "test";
  r.coverage_box_budget = 20'000;  // the check's own tests are in tests/fuzzy_engine; here it only has to run
  return r;
}

double value_of(const tune::TuneResult& r, const tune::ParameterSpace& space, const std::string& name) {
  for (std::size_t i = 0; i < space.parameters().size(); ++i)
    if (space.parameters()[i].name == name) return r.history[r.tuned].values[i];
  FAIL("no parameter " << name);
  return 0;
}

// tune.json without what depends on the clock or on resuming.
nlohmann::json result_json(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "tune.json"));
  j.erase("timing");
  j.erase("resumed_evaluations");
  return j;
}

std::string report_without_run_facts(const fs::path& dir) {
  std::string html = test::read_text(dir / "report.html");
  for (const std::string fact : {"<dt>evaluations</dt><dd>", "<dt>speed</dt><dd>"}) {
    const std::size_t at = html.find(fact);
    if (at != std::string::npos) html.erase(at, html.find("</dd>", at) - at);
  }
  return html;
}

std::string lines(const std::string& text, std::size_t count) {
  std::istringstream in(text);
  std::string out, line;
  for (std::size_t k = 0; k < count && std::getline(in, line); ++k) out += line + "\n";
  return out;
}

}  // namespace

TEST_CASE("known parameters are recovered from data made by a perturbed rulebase", "[tune][run]") {
  const tune::DataSet data = test::make_data(truth(), 600, 5);
  const fs::path out = test::scratch_directory("recover");
  std::ostringstream err;
  const tune::TuneRequest request = data_request(data, out);
  const std::optional<tune::TuneResult> r = tune::run_tune(request, err);
  REQUIRE(r);
  INFO(err.str());
  const double initial = r->history[r->start].objectives[0], tuned = r->history[r->tuned].objectives[0];
  CHECK(initial > 0.005);
  CHECK(tuned < initial / 20);  // the cost falls
  const tune::ParameterSpace space(request.model, request.space);
  // Near the truth: within 0.02 of each range width (the data pin them down; the
  // remaining error is the search's, not the data's: the truth has cost 0).
  CHECK(value_of(*r, space, "speed.HIGH.mean") == Approx(1.42).margin(0.02 * 4));
  CHECK(value_of(*r, space, "speed.HIGH.standard_deviation") == Approx(0.26).margin(0.02 * 4));
  CHECK(value_of(*r, space, "speed.LOW.mean") == Approx(0.36).margin(0.02 * 4));
  CHECK(value_of(*r, space, "yawrate.TURNLEFT.mean") == Approx(1.2).margin(0.02 * 4));
  // The outputs are there and the tuned file reads back as the tuned candidate.
  for (const char* f : {"tuned.fll", "tune.json", "history.jsonl", "report.html"}) CHECK(fs::exists(out / f));
  const dsl::LoadResult tuned_file = dsl::load_rulebase(out / "tuned.fll");
  REQUIRE(tuned_file.model);
  CHECK(std::get<fuzzy::Gaussian>(tuned_file.model->outputs[0].terms[4].shape).mean ==
        value_of(*r, space, "speed.HIGH.mean"));
  const std::string text = test::read_text(out / "tuned.fll");
  CHECK_THAT(text,
             Catch::StartsWith("# Tuned by fuzzynav tune") && Catch::Contains("# seed 1, method cmaes"));
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out / "tune.json"));
  CHECK(j["method"] == "cmaes");
  CHECK(j["evaluations"] == r->history.size());
  CHECK(j["initial_cost"].get<double>() == initial);
  CHECK(j["best_cost"].get<double>() == tuned);
  CHECK(j["parameters"].size() == 4);  // speed.HIGH's height is fixed
  CHECK(j["parameters"][0]["name"] == "speed.LOW.mean");
  CHECK(j["parameters"][0].contains("lower"));
}

TEST_CASE("the same seed and inputs give the same result at any --jobs", "[tune][run][determinism]") {
  const tune::DataSet data = test::make_data(truth(), 900, 6);
  std::string first;
  for (unsigned jobs : {1u, 3u}) {
    const fs::path out = test::scratch_directory("jobs" + std::to_string(jobs));
    tune::TuneRequest request = data_request(data, out);
    request.jobs = jobs;
    request.optimiser.budget = 120;
    std::ostringstream err;
    REQUIRE(tune::run_tune(request, err));
    const std::string history = test::read_text(out / "history.jsonl");
    if (first.empty())
      first = history;
    else
      CHECK(history == first);
  }
  CHECK(std::count(first.begin(), first.end(), '\n') == 120);
}

TEST_CASE("resume (--resume) after a kill gives what an uninterrupted run gives", "[tune][run][resume]") {
  const tune::DataSet data = test::make_data(truth(), 500, 7);
  const tune::DataSet held_out = test::make_data(truth(), 300, 8);
  for (const char* method : {"cmaes", "cmaes+bobyqa"}) {
    INFO(method);
    const fs::path whole = test::scratch_directory(std::string("whole_") + method);
    const fs::path resumed = test::scratch_directory(std::string("resumed_") + method);
    tune::TuneRequest request = data_request(data, whole);
    request.optimiser = {method, 150, 0, 4, 1};
    request.validation_data = &held_out;
    std::ostringstream err;
    REQUIRE(tune::run_tune(request, err));
    // A kill after 60 evaluations, in the middle of writing the 61st line (and of a validation line).
    const std::string history = test::read_text(whole / "history.jsonl");
    const std::string validation = test::read_text(whole / "validation.jsonl");
    std::ofstream(resumed / "history.jsonl", std::ios::binary)
        << lines(history, 60) << "{\"evaluation\":60,\"inp";
    std::ofstream(resumed / "validation.jsonl", std::ios::binary) << lines(validation, 1) << "{\"eval";
    request.out = resumed;
    request.resume = true;
    request.jobs = 1;
    std::ostringstream resume_err;
    const std::optional<tune::TuneResult> r = tune::run_tune(request, resume_err);
    REQUIRE(r);
    CHECK(r->resumed == 60);
    CHECK_THAT(resume_err.str(), Catch::Contains("ignoring its truncated last line"));
    for (const char* f : {"history.jsonl", "validation.jsonl", "tuned.fll"}) {
      INFO(f);
      CHECK(test::read_text(resumed / f) == test::read_text(whole / f));
    }
    // The report too, but for the two facts that say how this run went (resumed, its speed).
    CHECK(report_without_run_facts(resumed) == report_without_run_facts(whole));
    CHECK(result_json(resumed) == result_json(whole));
    // A second resume of a finished run changes nothing and evaluates nothing.
    const std::optional<tune::TuneResult> again = tune::run_tune(request, resume_err);
    REQUIRE(again);
    CHECK(again->resumed == again->history.size());
    CHECK(test::read_text(resumed / "history.jsonl") == history);
  }
}

TEST_CASE("resume (--resume) refuses a history made from other inputs, a new run refuses an old directory",
          "[tune][run][resume]") {
  const tune::DataSet data = test::make_data(truth(), 300, 9);
  const fs::path out = test::scratch_directory("refuse");
  tune::TuneRequest request = data_request(data, out);
  request.optimiser.budget = 30;
  std::ostringstream err;
  REQUIRE(tune::run_tune(request, err));
  std::ostringstream again;
  CHECK_FALSE(tune::run_tune(request, again));
  CHECK_THAT(again.str(), Catch::Contains("history.jsonl: error: already exists: continue it with --resume"));
  request.resume = true;
  request.optimiser.seed = 2;  // another search
  std::ostringstream other;
  CHECK_FALSE(tune::run_tune(request, other));
  CHECK_THAT(other.str(), Catch::Contains("was made from other inputs"));
}

TEST_CASE("two objectives: a Pareto front of mutually non-dominated members, one file each",
          "[tune][run][pareto]") {
  const tune::DataSet data = test::make_data(truth(), 400, 10);
  const fs::path out = test::scratch_directory("pareto");
  tune::TuneRequest request = data_request(data, out);
  request.objectives = {{"rmse.speed", false}, {"rmse.yawrate", false}};
  request.optimiser = {"", 200, 0, 1, 2};
  std::ostringstream err;
  const std::optional<tune::TuneResult> r = tune::run_tune(request, err);
  REQUIRE(r);
  CHECK(r->optimiser.method == "nsga2");
  std::vector<std::vector<double>> front;
  std::istringstream in(test::read_text(out / "pareto.jsonl"));
  bool tuned = false;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    front.push_back(
        {j["objectives"]["rmse.speed"].get<double>(), j["objectives"]["rmse.yawrate"].get<double>()});
    CHECK(fs::exists(out / j["rulebase"].get<std::string>()));
    tuned = tuned || j["tuned"].get<bool>();
  }
  CHECK(tuned);
  REQUIRE(front.size() >= 3);
  for (const auto& a : front)
    for (const auto& b : front) {
      const bool dominates = a[0] <= b[0] && a[1] <= b[1] && (a[0] < b[0] || a[1] < b[1]);
      CHECK_FALSE(dominates);
    }
  // Every evaluated candidate is dominated by a member or is one.
  for (const tune::Evaluated& e : r->history) {
    bool covered = false;
    for (const auto& f : front) covered = covered || (f[0] <= e.objectives[0] && f[1] <= e.objectives[1]);
    CHECK(covered);
  }
}

TEST_CASE("validation: the best candidate by held-out data is kept, and the search stops early",
          "[tune][run]") {
  // Training data from a rulebase that differs from the validation one: pushing the training
  // cost down moves away from what the validation data wants.
  const tune::DataSet training = test::make_data(truth(), 400, 11);
  fuzzy::EngineModel other = truth();
  gaussian(other, 0, 4, true) = 1.3;  // validation: speed.HIGH as the start
  gaussian(other, 0, 4, false) = 0.3;
  const tune::DataSet validation = test::make_data(other, 400, 12);
  const fs::path out = test::scratch_directory("validation");
  tune::TuneRequest request = data_request(training, out);
  request.validation_data = &validation;
  request.optimiser.budget = 1000;
  request.patience = 3;
  std::ostringstream err;
  const std::optional<tune::TuneResult> r = tune::run_tune(request, err);
  REQUIRE(r);
  REQUIRE(r->best_validation);
  CHECK(r->validation.front().evaluation == 0);
  CHECK(r->tuned == r->validation[*r->best_validation].evaluation);
  for (const tune::ValidationCheck& c : r->validation) CHECK(c.objectives[0] >= (*r->tuned_validation)[0]);
  CHECK((*r->tuned_validation)[0] <= r->validation.front().objectives[0]);
  CHECK(r->stopped_early);
  CHECK(r->history.size() < 1000);
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out / "tune.json"));
  CHECK(j["validation"]["stopped_early"] == true);
  CHECK(j["validation"]["tuned"].get<double>() == (*r->tuned_validation)[0]);
}

TEST_CASE("suite objective: each candidate is measured as bench measures it", "[tune][run][suite]") {
  std::ostringstream load_err;
  const std::unique_ptr<experiment::BenchInputs> inputs =
      experiment::load_bench_inputs(test::source_path("tests/tune/data/tiny_suite.json"), {}, load_err);
  REQUIRE(inputs);
  const std::optional<experiment::BenchPlan> plan =
      experiment::plan_bench(*inputs, {"kinematic", "dynamic"}, {0.75, 0.45}, 1, 1, 2, load_err);
  REQUIRE(plan);
  tune::SuiteSetup setup;
  setup.name = inputs->suite.name;
  setup.worlds = plan->worlds;
  setup.runs = plan->runs;
  setup.context = inputs->context;

  // What bench records for the start, through the experiment runner.
  double score = 0, trip = 0, success = 0;
  for (const experiment::RunRecord& record :
       experiment::run_records(setup.worlds, setup.runs, inputs->context, 2)) {
    score += record.score;
    success += record.success;
    const sim::SuiteWorld& world = setup.worlds[record.world_index];
    REQUIRE(world.id == record.world);
    trip += record.reached_goal ? *record.trip_time_s : world.scenario.timing.time_limit;
  }
  const double runs = static_cast<double>(setup.runs.size());

  const fs::path out = test::scratch_directory("suite");
  tune::TuneRequest request;
  request.model = paper();
  request.rulebase = "rulebases/rodic_mester.fll";
  request.space.free = {"speed.HIGH.*", "speed.LOW.*"};
  request.space.fix = {"*.height"};
  request.suite = &setup;
  request.suite_file = "tiny_suite.json";
  request.objectives = {{"trip_time_s", false}};
  request.optimiser = {"cmaes", 24, 0, 1, 1};
  request.jobs = 2;
  request.quiet = true;
  request.out = out;
  request.command = "test";
  request.coverage_box_budget = 20'000;
  std::ostringstream err;
  const std::optional<tune::TuneResult> r = tune::run_tune(request, err);
  REQUIRE(r);
  CHECK(r->runs_per_evaluation == 8);
  const tune::Evaluated& start = r->history[0];
  CHECK(start.objectives[0] == Approx(trip / runs).epsilon(1e-12));
  const auto metric = [](const tune::Evaluated& e, const std::string& name) {
    for (const auto& [n, v] : e.metrics)
      if (n == name) return v;
    return std::nan("");
  };
  CHECK(metric(start, "score") == Approx(score / runs).epsilon(1e-12));
  CHECK(metric(start, "success") == Approx(success / runs).epsilon(1e-12));
  // --keep success, collisions (the default): the tuned candidate succeeds at least as often as
  // the start and collides no more often.
  REQUIRE(r->keep.size() == 2);
  CHECK(r->keep[0].metric == "success");
  CHECK(r->keep[1].metric == "collisions");
  CHECK(metric(r->history[r->tuned], "success") >= metric(start, "success"));
  CHECK(metric(r->history[r->tuned], "collisions") <= metric(start, "collisions"));
  CHECK(r->history[r->tuned].objectives[0] <= start.objectives[0]);
  CHECK(r->runs_per_second > 0);
}

TEST_CASE("coverage of the result: a gap the tuning opens is flagged", "[tune][run][coverage]") {
  // Two Gaussians that cover [0, 1] at the start (0.25 at x = 0.5); the data come from narrower
  // ones, which leave the middle without a rule above 0.1: fitting them opens a gap there.
  const auto model = [](double sd) {
    const dsl::LoadResult loaded = dsl::parse_rulebase(
        "Engine: g\nInputVariable: x\n  range: 0 1\n  term: LOW Gaussian 0 " + std::to_string(sd) +
            "\n  term: HIGH Gaussian 1 " + std::to_string(sd) +
            "\nOutputVariable: y\n  range: 0 1\n  default: 0.5\n  aggregation: Maximum\n  defuzzifier: "
            "Centroid 100\n"
            "  term: A Triangle 0 0.25 0.5\n  term: B Triangle 0.5 0.75 1\nRuleBlock: b\n  implication: "
            "Minimum\n"
            "  activation: General\n  rule: if x is LOW then y is A\n  rule: if x is HIGH then y is B\n",
        dsl::Format::Fll, "g.fll");
    REQUIRE(loaded.model);
    return *loaded.model;
  };
  const fuzzy::EngineModel start = model(0.3);
  const tune::DataSet data = test::make_data(model(0.12), 400, 3);
  const fs::path out = test::scratch_directory("gap");
  tune::TuneRequest request;
  request.model = start;
  request.rulebase = "g.fll";
  request.space.free = {"x.*.standard_deviation"};
  request.data = &data;
  request.data_file = "made.csv";
  request.optimiser = {"bobyqa", 80, 0, 1, 1};
  request.quiet = true;
  request.out = out;
  request.command = "test";
  std::ostringstream err;
  const std::optional<tune::TuneResult> r = tune::run_tune(request, err);
  REQUIRE(r);
  CHECK(r->coverage_initial.proven);
  CHECK_FALSE(r->coverage_tuned.proven);
  REQUIRE_FALSE(r->new_gaps.empty());
  // The gap is in the middle of the range.
  CHECK(r->new_gaps.front().ranges[0].lo > 0.2);
  CHECK(r->new_gaps.front().ranges[0].hi < 0.8);
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out / "tune.json"));
  CHECK(j["coverage"]["new_gaps"].size() == r->new_gaps.size());
  CHECK_THAT(test::read_text(out / "report.html"), Catch::Contains("NEW GAP"));
}
