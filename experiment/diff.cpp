// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/diff.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <tuple>

#include "common/detail/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"
#include "experiment/bench_report.hpp"
#include "experiment/directory.hpp"
#include "experiment/sweep.hpp"
#include "experiment/usage_error.hpp"
#include "report/html_report.hpp"
#include "report/map.hpp"
#include "sim/output.hpp"

namespace fuzzynav::experiment {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// One directory: what made it and its records.
struct Side {
  fs::path directory;
  std::string kind;  // "bench" or "sweep"
  std::optional<BenchManifest> bench;
  std::optional<SweepRequest> sweep;
  std::string identity;  // what must agree between A and B: the suite's or the sweep's fingerprint
  std::string name;
  std::string identity_text;  // for messages
  std::vector<RunRecord> records;
};

std::optional<Side> load_side(const fs::path& directory, std::ostream& err) {
  Side side;
  side.directory = directory;
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {
    err << directory.string() << ": error: not a directory (give two output directories of bench or sweep)\n";
    return std::nullopt;
  }
  if (const std::optional<std::string> writer = directory_writer(directory)) {
    err << directory.string() << ": error: still being written by " << *writer
        << ": compare it when it has finished\n";
    return std::nullopt;
  }
  std::string error;
  if (fs::exists(directory / "bench.json", ec)) {
    side.kind = "bench";
    side.bench = read_manifest(directory, error);
    if (!side.bench) {
      err << error << "\n";
      return std::nullopt;
    }
    side.identity = side.bench->suite_fingerprint;
    side.name = side.bench->suite_name;
    side.identity_text = "suite " + side.bench->suite_name + " (" + side.bench->suite_path +
                         ", fingerprint " + side.bench->suite_fingerprint + ")";
  } else if (fs::exists(directory / "sweep.json", ec)) {
    side.kind = "sweep";
    side.sweep = read_sweep_manifest(directory, error);
    if (!side.sweep) {
      err << error << "\n";
      return std::nullopt;
    }
    // The sweep's identity: its scenario file and its options (the grid), not its inputs.
    const common::TextFile text =
        common::read_text_file(directory / "sweep.json", common::kMaxTextFileBytes, "sweep manifest");
    const auto parsed = common::detail::parse_json<Json>(text.text, (directory / "sweep.json").string());
    if (!parsed.ok()) {
      err << common::format(*parsed.error);
      return std::nullopt;
    }
    Json identity = Json::object();
    for (const char* member : {"scenario_fingerprint", "options"})
      if (parsed.document->contains(member)) identity[member] = (*parsed.document)[member];
    side.identity = identity.dump();
    side.name = side.sweep->scenario;
    std::string options;
    for (const SweepOption& o : side.sweep->options) options += " " + o.flag() + " '" + o.text + "'";
    side.identity_text = "a sweep of " + side.sweep->scenario + " with" + options +
                         " (scenario fingerprint " +
                         parsed.document->value("scenario_fingerprint", std::string("?")) + ")";
  } else {
    err << directory.string() << ": error: neither bench.json nor sweep.json: " << directory.string()
        << " is not the output of fuzzynav bench or fuzzynav sweep\n";
    return std::nullopt;
  }
  const fs::path runs_file = directory / "runs.jsonl";
  if (!fs::exists(runs_file, ec)) {
    err << runs_file.string() << ": error: missing: " << directory.string() << " holds no runs\n";
    return std::nullopt;
  }
  RunsFile runs = read_runs(runs_file);
  err << dsl::format(runs.diagnostics);
  if (!runs.diagnostics.empty()) return std::nullopt;
  if (runs.truncated_tail)
    err << runs_file.string() << ": warning: its last line was cut short (the run was killed): ignored\n";
  side.records = std::move(runs.records);
  sort_records(side.records);
  return side;
}

// Rates and means rounded to 6 decimals, as in summary.json (0.1, not 0.09999999999999998).
double round6(double value) { return std::round(value * 1e6) / 1e6; }
Json ab(double a, double b) { return Json{{"a", round6(a)}, {"b", round6(b)}, {"delta", round6(b - a)}}; }
Json ab(int a, int b) { return Json{{"a", a}, {"b", b}, {"delta", b - a}}; }
Json ab_or_null(double a, double b, bool valid) {
  return valid ? ab(a, b) : Json{{"a", nullptr}, {"b", nullptr}, {"delta", nullptr}};
}

Json change_json(const RunChange& c) {
  Json j = Json::object();
  j["world"] = c.world;
  j["controller"] = c.controller;
  j["mu"] = c.mu;
  j["end_reason_a"] = c.end_reason_a;
  j["end_reason_b"] = c.end_reason_b;
  j["collisions_a"] = c.collisions_a;
  j["collisions_b"] = c.collisions_b;
  j["trip_time_s_a"] = c.trip_a ? Json(*c.trip_a) : Json(nullptr);
  j["trip_time_s_b"] = c.trip_b ? Json(*c.trip_b) : Json(nullptr);
  return j;
}

std::string end_text(const std::string& end_reason, long collisions, std::optional<double> trip,
                     double distance) {
  std::string text = end_reason;
  if (trip) text += " at " + report::format_number(*trip, 1) + " s";
  if (collisions > 0) text += ", " + std::to_string(collisions) + " collision" + (collisions == 1 ? "" : "s");
  if (end_reason != "goal_reached") text += ", " + report::format_number(distance, 1) + " m short";
  return text;
}

// The traces of one side's changed runs, made again from its inputs (when they are still there).
struct Traces {
  std::map<std::string, sim::RunResult> by_key;
  std::map<std::string, sim::SuiteWorld> worlds;  // by id
  sim::Footprint footprint;
  std::string note;  // why traces are missing
};

Traces make_traces(const Side& side, const std::vector<RunChange>& changed,
                   const std::vector<RunRecord>& records, unsigned jobs) {
  Traces traces;
  std::map<std::string, const RunRecord*> by_key;
  for (const RunRecord& r : records) by_key[r.key()] = &r;
  std::vector<std::string> wanted;
  for (const RunChange& c : changed)
    if (std::find(wanted.begin(), wanted.end(), c.world) == wanted.end()) wanted.push_back(c.world);
  if (wanted.empty()) return traces;
  std::ostringstream quiet;
  const auto unavailable = [&](const std::string& what) {
    traces.note = side.directory.string() + ": " + what + ": no traces of its runs";
    return traces;
  };
  if (side.bench) {
    const BenchManifest& m = *side.bench;
    const std::unique_ptr<BenchInputs> inputs = load_bench_inputs(m.suite_path, m.run_inputs(), quiet);
    if (!inputs) return unavailable("its suite, rulebase or vehicle cannot be loaded any more");
    const BenchManifest now = make_manifest(*inputs, m.controllers, m.mu, "");
    if (now.suite_fingerprint != m.suite_fingerprint || now.inputs_fingerprint != m.inputs_fingerprint)
      return unavailable("its suite, rulebase or vehicle changed since");
    sim::SuiteWorlds worlds = sim::expand_suite(inputs->suite, inputs->footprint, jobs, &wanted);
    apply_integrator(worlds, *inputs);
    std::vector<BatchRun> runs;
    std::vector<std::string> keys;
    for (const RunChange& c : changed) {
      const auto world = std::find_if(worlds.worlds.begin(), worlds.worlds.end(),
                                      [&](const sim::SuiteWorld& w) { return w.id == c.world; });
      const std::optional<sim::ControllerKind> kind = controller_kind(c.controller);
      if (world == worlds.worlds.end() || !kind) continue;
      const BatchRun run{static_cast<std::size_t>(world - worlds.worlds.begin()), *kind, c.mu,
                         run_key(c.world, c.controller, c.mu), nullptr};
      const auto record = by_key.find(run.key);
      if (record == by_key.end() ||
          run_fingerprint(*world, run, inputs->context) != record->second->fingerprint)
        continue;
      runs.push_back(run);
      keys.push_back(run.key);
    }
    std::vector<sim::RunResult> results = trace_runs(worlds.worlds, runs, inputs->context, jobs);
    for (std::size_t i = 0; i < runs.size(); ++i) traces.by_key[keys[i]] = std::move(results[i]);
    for (sim::SuiteWorld& w : worlds.worlds) traces.worlds.emplace(w.id, std::move(w));
    traces.footprint = inputs->footprint;
  } else if (side.sweep) {
    std::optional<SweepPlan> plan;
    try {
      plan = plan_sweep(*side.sweep, quiet);
    } catch (const UsageError&) {
      plan.reset();
    }
    if (!plan) return unavailable("its scenario, rulebase or vehicle cannot be loaded as they were");
    std::map<std::string, const BatchRun*> planned;
    for (const BatchRun& run : plan->runs) planned[run.key] = &run;
    std::vector<BatchRun> runs;
    std::vector<std::string> keys;
    for (const RunChange& c : changed) {
      const std::string key = run_key(c.world, c.controller, c.mu);
      const auto found = planned.find(key);
      const auto record = by_key.find(key);
      if (found == planned.end() || record == by_key.end()) continue;
      const BatchRun& run = *found->second;
      if (run_fingerprint(plan->worlds[run.world], run, *run.context) != record->second->fingerprint)
        continue;
      runs.push_back(run);
      keys.push_back(key);
    }
    std::vector<sim::RunResult> results = runs.empty()
                                              ? std::vector<sim::RunResult>()
                                              : trace_runs(plan->worlds, runs, *runs.front().context, jobs);
    for (std::size_t i = 0; i < runs.size(); ++i) traces.by_key[keys[i]] = std::move(results[i]);
    for (const std::string& id : wanted)
      for (const sim::SuiteWorld& w : plan->worlds)
        if (w.id == id) traces.worlds.emplace(id, w);
    if (!plan->points.empty()) traces.footprint = sim::footprint_of(*plan->points.front().vehicle);
  }
  if (traces.by_key.size() < changed.size() && traces.note.empty())
    traces.note = side.directory.string() + ": " + std::to_string(changed.size() - traces.by_key.size()) +
                  " run(s) were made from other inputs than its files hold now: no trace of them";
  return traces;
}

std::string configuration_label(const std::string& controller, double mu) {
  return controller + " mu " + mu_text(mu);
}

}  // namespace

std::string diff_json(const DiffRequest& q, const DiffOutcome& o) {
  Json j = Json::object();
  j["a"] = q.a.string();
  j["b"] = q.b.string();
  j["kind"] = o.kind;
  j[o.kind == "bench" ? "suite" : "scenario"] = o.name;
  j["runs_compared"] = o.compared;
  j["only_in_a"] = o.only_a;
  j["only_in_b"] = o.only_b;
  Json configurations = Json::array();
  for (const ConfigurationDelta& c : o.configurations) {
    Json k = Json::object();
    k["controller"] = c.controller;
    k["mu"] = c.mu;
    k["runs"] = c.a.runs;
    k["successes"] = ab(c.a.successes, c.b.successes);
    k["success_rate"] = ab(c.a.success_rate(), c.b.success_rate());
    k["collision_rate"] = ab(c.a.rate(c.a.collided), c.b.rate(c.b.collided));
    k["stuck_rate"] = ab(c.a.rate(c.a.stuck), c.b.rate(c.b.stuck));
    k["timeout_rate"] = ab(c.a.rate(c.a.timeouts), c.b.rate(c.b.timeouts));
    k["mean_score"] = ab(c.a.mean_score(), c.b.mean_score());
    k["mean_trip_time_s"] = ab_or_null(c.mean_trip_a, c.mean_trip_b, c.paired_trips > 0);
    k["paired_trips"] = c.paired_trips;
    configurations.push_back(std::move(k));
  }
  j["configurations"] = std::move(configurations);
  for (const auto& [name, list] : {std::pair{"gained", &o.gained}, std::pair{"lost", &o.lost}}) {
    Json runs = Json::array();
    for (const RunChange& c : *list) runs.push_back(change_json(c));
    j[name] = std::move(runs);
  }
  Json changed = Json::array();
  for (const RunChange& c : o.changed)
    if (c.success_a == c.success_b) changed.push_back(change_json(c));
  j["end_reason_changed"] = std::move(changed);
  return j.dump(2) + "\n";
}

std::optional<DiffOutcome> diff_experiments(const DiffRequest& q, std::ostream& err) {
  std::error_code ec;
  if (fs::equivalent(q.a, q.b, ec))
    throw UsageError("DIR_A and DIR_B are the same directory (" + q.a.string() + ")");
  for (const fs::path& input : {q.a, q.b})
    if (fs::equivalent(input, q.out, ec))
      throw UsageError("--out must not be one of the compared directories (" + input.string() + ")");
  const std::optional<Side> a = load_side(q.a, err);
  if (!a) return std::nullopt;
  const std::optional<Side> b = load_side(q.b, err);
  if (!b) return std::nullopt;
  const auto not_comparable = [&](const std::string& why) -> std::optional<DiffOutcome> {
    err << "bench-diff: error: " << q.a.string() << " and " << q.b.string() << " are not comparable: " << why
        << "\n";
    return std::nullopt;
  };
  if (a->kind != b->kind)
    return not_comparable("one is a " + a->kind + " and the other a " + b->kind +
                          " (compare two benches or two sweeps)");
  if (a->identity != b->identity)
    return not_comparable("they were made from different " +
                          std::string(a->kind == "bench" ? "suites (or versions of one)" : "sweeps") +
                          ": A is " + a->identity_text + ", B is " + b->identity_text);

  DiffOutcome o;
  o.kind = a->kind;
  o.name = a->name;
  std::map<std::string, const RunRecord*> in_b;
  for (const RunRecord& r : b->records) in_b[r.key()] = &r;
  std::set<std::string> matched;
  std::vector<std::pair<const RunRecord*, const RunRecord*>> pairs;
  for (const RunRecord& r : a->records) {
    const auto found = in_b.find(r.key());
    if (found == in_b.end()) {
      ++o.only_a;
      continue;
    }
    pairs.push_back({&r, found->second});
    matched.insert(r.key());
  }
  o.only_b = b->records.size() - matched.size();
  o.compared = pairs.size();
  if (pairs.empty())
    return not_comparable("they have no run in common (other worlds, controllers or friction values: A has " +
                          std::to_string(a->records.size()) + " runs, B " +
                          std::to_string(b->records.size()) + ")");

  std::vector<RunRecord> common_a, common_b;
  for (const auto& [ra, rb] : pairs) {
    common_a.push_back(*ra);
    common_b.push_back(*rb);
    RunChange c{ra->world,
                ra->world_index,
                ra->controller,
                ra->mu,
                ra->success,
                rb->success,
                ra->end_reason,
                rb->end_reason,
                ra->collisions,
                rb->collisions,
                ra->trip_time_s,
                rb->trip_time_s,
                ra->final_distance_to_target_m,
                rb->final_distance_to_target_m};
    if (!ra->reached_goal) c.trip_a.reset();
    if (!rb->reached_goal) c.trip_b.reset();
    if (c.success_a != c.success_b || c.end_reason_a != c.end_reason_b) o.changed.push_back(c);
    if (!c.success_a && c.success_b) o.gained.push_back(c);
    if (c.success_a && !c.success_b) o.lost.push_back(c);
  }
  const std::vector<ConfigurationTally> ta = configuration_tallies(common_a),
                                        tb = configuration_tallies(common_b);
  for (std::size_t i = 0; i < ta.size() && i < tb.size(); ++i) {
    ConfigurationDelta d{ta[i].controller, ta[i].mu, ta[i].all, tb[i].all, 0, 0.0, 0.0};
    double sum_a = 0.0, sum_b = 0.0;
    for (const auto& [ra, rb] : pairs)
      if (ra->controller == d.controller && ra->mu == d.mu && ra->reached_goal && rb->reached_goal &&
          ra->trip_time_s && rb->trip_time_s) {
        ++d.paired_trips;
        sum_a += *ra->trip_time_s;
        sum_b += *rb->trip_time_s;
      }
    if (d.paired_trips > 0) {
      d.mean_trip_a = sum_a / static_cast<double>(d.paired_trips);
      d.mean_trip_b = sum_b / static_cast<double>(d.paired_trips);
    }
    o.configurations.push_back(std::move(d));
  }
  std::vector<std::string> changed_worlds;
  for (const RunChange& c : o.changed)
    if (std::find(changed_worlds.begin(), changed_worlds.end(), c.world) == changed_worlds.end())
      changed_worlds.push_back(c.world);
  o.worlds_changed = changed_worlds.size();

  // Both sides' traces of the changed runs, from their own inputs.
  const unsigned jobs = std::max(1u, q.jobs);
  const Traces traces_a = make_traces(*a, o.changed, a->records, jobs);
  const Traces traces_b = make_traces(*b, o.changed, b->records, jobs);
  for (const std::string* note : {&traces_a.note, &traces_b.note})
    if (!note->empty()) o.traces_note += (o.traces_note.empty() ? "" : "; ") + *note;

  // The report.
  report::HtmlReport html("fuzzynav bench-diff: " + o.name);
  html.add_facts(std::vector<std::pair<std::string, std::string>>{
      {"A", q.a.string() + (a->bench ? " (rulebase " + a->bench->rulebase_path + ")" : "")},
      {"B", q.b.string() + (b->bench ? " (rulebase " + b->bench->rulebase_path + ")" : "")},
      {a->kind == "bench" ? "suite" : "sweep", a->identity_text},
      {"runs compared", std::to_string(o.compared) +
                            (o.only_a + o.only_b > 0 ? " (" + std::to_string(o.only_a) + " only in A, " +
                                                           std::to_string(o.only_b) + " only in B: left out)"
                                                     : "")},
      {"gained / lost", std::to_string(o.gained.size()) + " / " + std::to_string(o.lost.size())}});
  report::Table table;
  table.header = {"controller",      "mu",          "runs",    "success A", "success B",  "delta",
                  "collision delta", "stuck delta", "score A", "score B",   "trip A [s]", "trip B [s]"};
  table.numeric.assign(table.header.size(), true);
  table.numeric[0] = false;
  const auto percent = [](double rate) { return report::format_number(100.0 * rate, 1) + " %"; };
  const auto points = [](double delta) {
    return (delta > 0 ? "+" : "") + report::format_number(100.0 * delta, 1) + " pt";
  };
  for (const ConfigurationDelta& c : o.configurations)
    table.rows.push_back({c.controller, mu_text(c.mu), std::to_string(c.a.runs), percent(c.a.success_rate()),
                          percent(c.b.success_rate()), points(c.b.success_rate() - c.a.success_rate()),
                          points(c.b.rate(c.b.collided) - c.a.rate(c.a.collided)),
                          points(c.b.rate(c.b.stuck) - c.a.rate(c.a.stuck)),
                          report::format_number(c.a.mean_score(), 3),
                          report::format_number(c.b.mean_score(), 3),
                          c.paired_trips ? report::format_number(c.mean_trip_a, 2) : "-",
                          c.paired_trips ? report::format_number(c.mean_trip_b, 2) : "-"});
  html.add_heading("Per controller and floor friction");
  html.add_table(
      table,
      "Over the runs both directories have; deltas B - A in percentage points; trip times over the "
      "runs that reached the goal in both (paired)");
  for (const auto& [title, list] : {std::pair{"Gained (a success in B, not in A)", &o.gained},
                                    std::pair{"Lost (a success in A, not in B)", &o.lost}}) {
    html.add_heading(std::string(title) + ": " + std::to_string(list->size()));
    if (list->empty()) continue;
    report::Table runs;
    runs.header = {"world", "controller", "mu", "A", "B"};
    runs.numeric = {false, false, true, false, false};
    for (const RunChange& c : *list)
      runs.rows.push_back({c.world, c.controller, mu_text(c.mu),
                           end_text(c.end_reason_a, c.collisions_a, c.trip_a, c.distance_a),
                           end_text(c.end_reason_b, c.collisions_b, c.trip_b, c.distance_b)});
    html.add_table(runs);
  }
  html.add_heading("Worlds that changed: " + std::to_string(changed_worlds.size()));
  if (!o.traces_note.empty()) html.add_paragraph(o.traces_note + ".");
  std::vector<std::pair<std::string, double>> configurations;  // colour order
  for (const ConfigurationDelta& c : o.configurations) configurations.push_back({c.controller, c.mu});
  for (const std::string& id : changed_worlds) {
    const bool have_world = traces_a.worlds.count(id) > 0 || traces_b.worlds.count(id) > 0;
    std::string caption = id;
    std::vector<report::MapTrace> map_traces;
    std::vector<report::MapMarker> markers;
    for (const RunChange& c : o.changed) {
      if (c.world != id) continue;
      const std::string key = run_key(c.world, c.controller, c.mu);
      const std::size_t k = static_cast<std::size_t>(
          std::find(configurations.begin(), configurations.end(), std::pair{c.controller, c.mu}) -
          configurations.begin());
      const std::string colour = configuration_colours()[k % configuration_colours().size()];
      const std::string short_name = c.controller.substr(0, 3) + ". " + mu_text(c.mu);
      for (const auto& [side, traces, dashed] :
           {std::tuple{"A", &traces_a, false}, std::tuple{"B", &traces_b, true}}) {
        const auto found = traces->by_key.find(key);
        if (found == traces->by_key.end()) continue;
        report::MapTrace trace{short_name + " " + side, colour, {}, 1.6, dashed};
        for (const sim::TraceRow& row : found->second.trace) trace.points.push_back({row.x, row.y});
        map_traces.push_back(std::move(trace));
        for (const sim::CollisionEvent& e : found->second.collision_events)
          markers.push_back({e.point, "", "#000000"});
      }
      caption += "; " + configuration_label(c.controller, c.mu) + ": A " +
                 end_text(c.end_reason_a, c.collisions_a, c.trip_a, c.distance_a) + ", B " +
                 end_text(c.end_reason_b, c.collisions_b, c.trip_b, c.distance_b);
    }
    if (!have_world || map_traces.empty()) {
      html.add_paragraph(caption + " (no map: the runs could not be made again)");
      continue;
    }
    const sim::SuiteWorld& w = traces_a.worlds.count(id) ? traces_a.worlds.at(id) : traces_b.worlds.at(id);
    std::vector<report::MapTrace> all{{"optimal", "#7f7f7f", w.optimal_path, 1.2, true}};
    all.insert(all.end(), map_traces.begin(), map_traces.end());
    report::MapOptions options;
    options.title = id + (w.generator.empty() ? "" : " (" + w.generator + ", " + w.difficulty + ")");
    options.max_width_px = 620;
    options.max_height_px = 760;
    options.footprint = traces_a.worlds.count(id) ? traces_a.footprint : traces_b.footprint;
    html.add_figure(report::map_svg(w.scenario, all, options, markers),
                    caption +
                        ". A solid, B dashed (kin. = kinematic, dyn. = dynamic control, then mu); grey "
                        "dashes: the optimal path; black dots: collisions.");
    ++o.maps;
  }

  std::string lock_error;
  std::optional<DirectoryLock> lock = DirectoryLock::acquire(q.out, command_description(), lock_error);
  if (!lock) {
    err << lock_error << "\n";
    return std::nullopt;
  }
  lock->keep();
  sim::write_file_atomic(q.out / "diff.json", diff_json(q, o));
  sim::write_file_atomic(q.out / "report.html", html.str());
  return o;
}

}  // namespace fuzzynav::experiment
