// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "experiment/bench.hpp"
#include "experiment/summary.hpp"
#include "report/html_report.hpp"
#include "report/navigation_layers.hpp"
#include "report/map.hpp"
#include "report/plot.hpp"
#include "sim/output.hpp"

namespace fuzzynav::experiment {

const std::vector<std::string>& configuration_colours() {
  static const std::vector<std::string> colours{"#d62728", "#ff9896", "#1f77b4", "#aec7e8",
                                                "#2ca02c", "#98df8a", "#9467bd", "#c5b0d5"};
  return colours;
}

namespace {

struct ConfigurationKey {
  std::string controller;
  double mu;
  friend bool operator==(const ConfigurationKey&, const ConfigurationKey&) = default;
};

std::vector<ConfigurationKey> configuration_keys(const std::vector<RunRecord>& records) {
  std::vector<ConfigurationKey> keys;
  for (const RunRecord& r : records)
    if (std::find(keys.begin(), keys.end(), ConfigurationKey{r.controller, r.mu}) == keys.end())
      keys.push_back({r.controller, r.mu});
  std::sort(keys.begin(), keys.end(), [](const ConfigurationKey& a, const ConfigurationKey& b) {
    if (a.controller != b.controller) return a.controller == "kinematic";
    return a.mu > b.mu;
  });
  return keys;
}

std::string configuration_name(const ConfigurationKey& k) { return k.controller + " mu " + mu_text(k.mu); }
// For map legends, which have three narrow columns: "kin. 0.75".
std::string short_name(const ConfigurationKey& k) { return k.controller.substr(0, 3) + ". " + mu_text(k.mu); }

// Tally with the report's formatting.
struct Rates : Tally {
  std::string percent(int count) const {
    return runs ? report::format_number(100.0 * count / runs, 0) + " %" : std::string("-");
  }
};

report::Table configurations_report_table(const std::vector<RunRecord>& records) {
  report::Table table;
  table.header = {"controller", "mu",    "runs",     "success",    "collision",
                  "timeout",    "stuck", "diverged", "mean score", "mean trip [s]"};
  table.numeric = {false, true, true, true, true, true, true, true, true, true};
  for (const ConfigurationKey& key : configuration_keys(records)) {
    Rates rates;
    for (const RunRecord& r : records)
      if (r.controller == key.controller && r.mu == key.mu) rates.add(r);
    table.rows.push_back({key.controller, mu_text(key.mu), std::to_string(rates.runs),
                          rates.percent(rates.successes), rates.percent(rates.collided),
                          rates.percent(rates.timeouts), rates.percent(rates.stuck),
                          rates.percent(rates.diverged), report::format_number(rates.mean_score(), 3),
                          report::format_number(rates.mean_trip_time(), 1)});
  }
  return table;
}

}  // namespace

std::string outcome_text(const sim::Metrics& m) {
  std::string text =
      std::string(sim::name_of(m.end_reason)) + " at " + report::format_number(m.sim_time_s, 1) + " s";
  if (m.collisions > 0)
    text += ", " + std::to_string(m.collisions) + " collision" + (m.collisions == 1 ? "" : "s");
  if (!m.reached_goal) text += ", " + report::format_number(m.final_distance_to_target_m, 1) + " m short";
  return text;
}

std::string configuration_table(const std::vector<RunRecord>& records) {
  return report::format_text_table(configurations_report_table(records));
}

void write_bench_outputs(const std::filesystem::path& directory, std::vector<RunRecord>& records,
                         const BenchInputs* inputs, std::size_t worst_count, unsigned threads) {
  sort_records(records);
  SummaryInfo info;
  if (inputs) {
    info.suite = inputs->suite.name;
    info.nominal_speed = inputs->suite.nominal_speed;
  }
  const std::string summary = summary_json(records, info);
  const std::string markdown = summary_markdown(records, info);

  report::HtmlReport html("fuzzynav bench: " + info.suite);
  std::vector<std::pair<std::string, std::string>> facts{
      {"suite", inputs ? inputs->suite_path : info.suite},
      {"runs", std::to_string(records.size())},
      {"score", "success * t_opt / clip(t, 2 t_opt, 8 t_opt), t_opt = optimal path length / " +
                    mu_text(info.nominal_speed) + " m/s (docs/benchmarks.md)"}};
  if (inputs) facts.insert(facts.begin() + 1, {"rulebase", inputs->rulebase.path});
  html.add_facts(facts);
  html.add_heading("Per controller and floor friction");
  html.add_table(
      configurations_report_table(records),
      "success: goal reached without a collision; timeout, stuck, diverged: how the other runs ended");

  // Success and score per difficulty bucket (in suite order), one column per configuration.
  const std::vector<ConfigurationKey> keys = configuration_keys(records);
  std::vector<std::string> buckets;
  for (const RunRecord& r : records)
    if (std::find(buckets.begin(), buckets.end(), r.difficulty) == buckets.end())
      buckets.push_back(r.difficulty);
  report::Table by_difficulty;
  by_difficulty.header = {"difficulty", "worlds"};
  by_difficulty.numeric = {false, true};
  for (const ConfigurationKey& k : keys) {
    by_difficulty.header.push_back(configuration_name(k) + ": success");
    by_difficulty.header.push_back("score");
    by_difficulty.numeric.push_back(true);
    by_difficulty.numeric.push_back(true);
  }
  // Categorical buckets: bars, one per configuration in each bucket.
  report::BarChart success_chart, score_chart;
  success_chart.title = "Success rate by difficulty";
  score_chart.title = "Mean score by difficulty";
  for (report::BarChart* chart : {&success_chart, &score_chart}) {
    chart->category_label = "difficulty";
    chart->categories = buckets;
    chart->y = {chart == &success_chart ? "success rate" : "mean score", "",
                report::Range{0.0, chart == &success_chart ? 1.0 : 0.5}};
    chart->value_decimals = 2;
  }
  for (std::size_t k = 0; k < keys.size(); ++k) {
    report::BarSeries success{configuration_name(keys[k]), configuration_colours()[k % 8], {}};
    report::BarSeries score = success;
    for (std::size_t b = 0; b < buckets.size(); ++b) {
      Rates rates;
      for (const RunRecord& r : records)
        if (r.controller == keys[k].controller && r.mu == keys[k].mu && r.difficulty == buckets[b])
          rates.add(r);
      success.values.push_back(rates.runs ? static_cast<double>(rates.successes) / rates.runs : NAN);
      score.values.push_back(rates.runs ? rates.mean_score() : NAN);
    }
    success_chart.series.push_back(std::move(success));
    score_chart.series.push_back(std::move(score));
  }
  for (std::size_t b = 0; b < buckets.size(); ++b) {
    std::set<std::string> worlds;
    for (const RunRecord& r : records)
      if (r.difficulty == buckets[b]) worlds.insert(r.world);
    std::vector<std::string> row{std::to_string(b + 1) + ". " + buckets[b], std::to_string(worlds.size())};
    for (const ConfigurationKey& k : keys) {
      Rates rates;
      for (const RunRecord& r : records)
        if (r.controller == k.controller && r.mu == k.mu && r.difficulty == buckets[b]) rates.add(r);
      row.push_back(rates.percent(rates.successes));
      row.push_back(rates.runs ? report::format_number(rates.mean_score(), 3) : "-");
    }
    by_difficulty.rows.push_back(std::move(row));
  }
  html.add_heading("Success and score by difficulty");
  html.add_table(by_difficulty, "The suite's difficulty labels, in the order they first appear");
  const double width =
      std::clamp(240.0 + 70.0 * static_cast<double>(buckets.size() * keys.size()), 560.0, 1100.0);
  html.add_figure(
      report::render_svg_grid({success_chart, score_chart}, width > 600 ? 1 : 2, {width, 340}),
      "One bar per controller and floor friction in each bucket (its value above it); the score is "
      "at most 0.5 (a trip within 2 t_opt)");

  // The worst worlds, with the trace of every run made on them.
  const std::vector<WorldRanking> worst = worst_worlds(records, worst_count);
  html.add_heading("Worst worlds");
  if (worst.empty()) html.add_paragraph("No runs.");
  std::vector<std::string> wanted;
  for (const WorldRanking& w : worst) wanted.push_back(w.world);
  sim::SuiteWorlds worlds;
  if (inputs && !wanted.empty())
    worlds = sim::expand_suite(inputs->suite, inputs->footprint, threads, &wanted);
  if (inputs) apply_integrator(worlds, *inputs);
  // Every trace first (on threads), then the maps in ranking order.
  struct Drawn {
    std::size_t world = 0, key = 0, run = 0;
  };
  std::vector<BatchRun> to_trace;
  std::vector<Drawn> drawn;
  std::vector<std::string> captions;
  std::vector<std::optional<std::size_t>> world_of;  // index into worlds.worlds per ranking
  for (const WorldRanking& w : worst) {
    const auto world = std::find_if(worlds.worlds.begin(), worlds.worlds.end(),
                                    [&](const sim::SuiteWorld& sw) { return sw.id == w.world; });
    std::string caption = w.world + ": mean score " + report::format_number(w.mean_score, 3) + ", " +
                          std::to_string(w.successes) + " of " + std::to_string(w.runs) + " runs succeeded";
    world_of.push_back(world == worlds.worlds.end() ? std::nullopt
                                                    : std::optional<std::size_t>(static_cast<std::size_t>(
                                                          world - worlds.worlds.begin())));
    if (world != worlds.worlds.end()) {
      for (std::size_t k = 0; k < keys.size(); ++k) {
        const auto record = std::find_if(records.begin(), records.end(), [&](const RunRecord& r) {
          return r.world == w.world && r.controller == keys[k].controller && r.mu == keys[k].mu;
        });
        if (record == records.end()) continue;
        const std::optional<sim::ControllerKind> controller = controller_kind(record->controller);
        if (!controller) continue;
        const BatchRun run{*world_of.back(), *controller, record->mu, record->key(), nullptr};
        if (run_fingerprint(*world, run, inputs->context) != record->fingerprint) {
          caption +=
              "; " + configuration_name(keys[k]) + ": the record was made from other inputs (no trace)";
          continue;
        }
        drawn.push_back({captions.size(), k, to_trace.size()});
        to_trace.push_back(run);
      }
    }
    captions.push_back(std::move(caption));
  }
  const std::vector<sim::RunResult> results =
      inputs ? trace_runs(worlds.worlds, to_trace, inputs->context, threads) : std::vector<sim::RunResult>();
  for (std::size_t i = 0; i < worst.size(); ++i) {
    const WorldRanking& w = worst[i];
    std::string caption = captions[i];
    if (!world_of[i]) {
      html.add_paragraph(caption + " (no map: the suite's world is not available)");
      continue;
    }
    const sim::SuiteWorld& world = worlds.worlds[*world_of[i]];
    std::vector<report::MapTrace> traces;
    traces.push_back({"optimal", "#7f7f7f", world.optimal_path, 1.2, true});
    std::vector<report::MapMarker> markers;
    // Navigators with layers: each run's map cells (one colour: where the runs' maps agree the
    // squares darken), last path (dashed) and sub-goals (dotted) in the run's colour; legend
    // entries for the first run's only.
    std::vector<report::MapCells> cells;
    std::vector<report::MapTrace> layers;
    bool has_layers = false;
    for (const Drawn& d : drawn) {
      if (d.world != i) continue;
      const sim::RunResult& result = results[d.run];
      report::MapTrace trace{short_name(keys[d.key]), configuration_colours()[d.key % 8], {}, 1.6, false};
      for (const sim::TraceRow& row : result.trace) trace.points.push_back({row.x, row.y});
      traces.push_back(std::move(trace));
      report::NavigationLayerStyle style;
      style.cell_colour = "#9467bd";
      style.path_colour = style.trail_colour = configuration_colours()[d.key % 8];
      style.dashed_path = true;
      style.labelled = false;
      report::add_navigation_layers(result, style, layers, cells);
      has_layers = has_layers || result.map.has_value();
      for (const sim::CollisionEvent& e : result.collision_events)
        markers.push_back({e.point, "", "#000000"});
      caption += "; " + configuration_name(keys[d.key]) + ": " + outcome_text(result.metrics);
    }
    // Several runs' maps overlap: each run's cells at a lower opacity.
    for (report::MapCells& c : cells) c.opacity = std::max(0.2, 0.55 / static_cast<double>(cells.size()));
    traces.insert(traces.end(), layers.begin(), layers.end());
    report::MapOptions options;
    options.title = w.world + " (" + world.generator + ", " + world.difficulty + ")";
    options.max_width_px = 620;
    options.max_height_px = 760;
    options.footprint = inputs->footprint;
    html.add_figure(report::map_svg(world.scenario, traces, options, markers, cells),
                    caption +
                        ". Traces of the reference point (kin. = kinematic, dyn. = dynamic control, then "
                        "mu); grey dashes: the optimal path; black dots: collisions" +
                        (has_layers ? "; purple squares: the cells each run's map held occupied at its end, "
                                      "thin dashes: each run's last planned path, dots: its sub-goals, in "
                                      "the run's colour."
                                    : "."));
  }

  sim::write_file_atomic(directory / "summary.json", summary);
  sim::write_file_atomic(directory / "summary.md", markdown);
  sim::write_file_atomic(directory / "report.html", html.str());
}

}  // namespace fuzzynav::experiment
