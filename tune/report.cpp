// SPDX-License-Identifier: GPL-3.0-or-later
// report.html of a tuning run: the facts, convergence, the membership functions before and
// after, the parameter table, the Pareto front, validation and coverage.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "fuzzy_engine/membership.hpp"
#include "report/html_report.hpp"
#include "report/plot.hpp"
#include "tune/detail/outputs.hpp"

namespace fuzzynav::tune::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Points as dots: each one on its own (a NaN between points breaks the line).
report::Series dots(std::string name, const std::vector<std::pair<double, double>>& points, std::string color,
                    double radius = 2.0) {
  report::Series s{std::move(name), {}, std::move(color), radius, report::LineStyle::Solid};
  for (const auto& p : points) {
    s.points.push_back(p);
    s.points.emplace_back(kNaN, kNaN);
  }
  return s;
}

report::LineChart convergence_chart(const RunView& v, std::size_t k) {
  const TuneResult& r = v.result;
  const ObjectiveSpec& o = r.objectives[k];
  report::LineChart chart;
  chart.title = "Convergence: " + objective_label(o);
  chart.x = {"evaluation", "", std::nullopt};
  chart.y = {o.metric, "", std::nullopt};
  std::vector<std::pair<double, double>> all;
  report::Series best{"best so far", {}, "#d62728", 2.0, report::LineStyle::Solid};
  double b = o.maximize ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const double y = r.history[i].objectives[k];
    if (!std::isfinite(y)) continue;
    all.emplace_back(static_cast<double>(i), y);
    b = o.maximize ? std::max(b, y) : std::min(b, y);
    best.points.emplace_back(static_cast<double>(i), b);
  }
  chart.series.push_back(dots("evaluations", all, "#9e9e9e", 1.6));
  if (r.objectives.size() == 1) chart.series.push_back(best);
  if (!r.validation.empty()) {
    std::vector<std::pair<double, double>> checks;
    for (const ValidationCheck& c : r.validation)
      if (std::isfinite(c.objectives[k]))
        checks.emplace_back(static_cast<double>(c.evaluation), c.objectives[k]);
    chart.series.push_back(dots("validation", checks, "#1f77b4", 3.0));
  }
  chart.y_markers.push_back({r.history[r.start].objectives[k], "start", "#555555"});
  return chart;
}

template <typename Variable>
report::LineChart membership_before_after(const Variable& before, const Variable& after, const char* kind) {
  report::LineChart chart;
  chart.title = std::string(kind) + " " + before.name;
  chart.x = {before.name, "", report::Range{before.minimum, before.maximum}};
  chart.y = {"membership", "", report::Range{0.0, 1.05}};
  const auto& colours = report::palette();
  constexpr int kSamples = 301;
  for (std::size_t t = 0; t < before.terms.size(); ++t) {
    const std::string colour = colours[t % colours.size()];
    report::Series was{before.terms[t].name + " before", {}, colour, 1.2, report::LineStyle::Dashed};
    report::Series now{before.terms[t].name + " after", {}, colour, 2.0, report::LineStyle::Solid};
    for (int i = 0; i < kSamples; ++i) {
      const double x = before.minimum + (before.maximum - before.minimum) * i / (kSamples - 1);
      was.points.emplace_back(x, fuzzy::membership(before.terms[t].shape, x));
      now.points.emplace_back(x, fuzzy::membership(after.terms[t].shape, x));
    }
    chart.series.push_back(std::move(was));
    chart.series.push_back(std::move(now));
  }
  return chart;
}

std::string value(double v) { return report::format_number(v, 4); }

}  // namespace

std::string report_html(const RunView& v) {
  const TuneResult& r = v.result;
  const TuneRequest& q = v.request;
  report::HtmlReport html("fuzzynav tune: " + q.rulebase);
  std::vector<std::pair<std::string, std::string>> facts{
      {"rulebase", q.rulebase},
      {r.kind == "data" ? "data" : "suite", r.kind == "data" ? q.data_file : q.suite_file},
      {"method", r.optimiser.method + ", population " + std::to_string(r.optimiser.population) + ", seed " +
                     std::to_string(r.seed)},
      {"evaluations", std::to_string(r.history.size()) + " of a budget of " + std::to_string(r.budget) +
                          " (" + r.optimiser.stop_reason + ")" +
                          (r.resumed ? ", " + std::to_string(r.resumed) + " from the resumed history" : "")},
      {"free parameters",
       std::to_string(v.space.free_count()) +
           (v.space.mirrored() ? " (mirror-tied: " + v.space.mirror_description() + ")" : "")},
      {"command", q.command}};
  if (!q.validation_file.empty()) facts.insert(facts.begin() + 2, {"validation", q.validation_file});
  for (std::size_t k = 0; k < r.objectives.size(); ++k)
    facts.push_back({objective_label(r.objectives[k]), value(r.history[r.start].objectives[k]) + " -> " +
                                                           value(r.history[r.tuned].objectives[k])});
  for (const KeptMetric& k : r.keep)
    facts.push_back(
        {"kept: " + k.metric, std::string(k.higher_is_better ? "at least " : "at most ") + value(k.floor) +
                                  " (the start's; every candidate worse on it ranks behind every other)"});
  if (r.evaluations_per_second > 0)
    facts.push_back(
        {"speed",
         report::format_number(r.evaluations_per_second, 2) + " evaluations/s" +
             (r.runs_per_second > 0 ? ", " + report::format_number(r.runs_per_second, 1) + " runs/s" : "") +
             " on " + std::to_string(r.threads) + " threads"});
  html.add_facts(facts);

  html.add_heading("Convergence");
  for (std::size_t k = 0; k < r.objectives.size(); ++k)
    html.add_figure(report::render_svg(convergence_chart(v, k), {760, 360}),
                    "Every evaluation (grey)" +
                        std::string(r.objectives.size() == 1 ? ", the best so far (red)" : "") +
                        (r.validation.empty() ? "" : ", validation checks of the best candidate (blue)") +
                        "; the dashed line is the start.");

  if (!r.pareto.empty()) {
    html.add_heading("Pareto front");
    for (std::size_t a = 0; a < r.objectives.size(); ++a)
      for (std::size_t b = a + 1; b < r.objectives.size() && b < a + 2; ++b) {
        report::LineChart chart;
        chart.title = r.objectives[a].metric + " vs " + r.objectives[b].metric;
        chart.x = {r.objectives[a].metric, "", std::nullopt};
        chart.y = {r.objectives[b].metric, "", std::nullopt};
        std::vector<std::pair<double, double>> all, front, start, tuned;
        for (const Evaluated& e : r.history)
          if (std::isfinite(e.objectives[a]) && std::isfinite(e.objectives[b]))
            all.emplace_back(e.objectives[a], e.objectives[b]);
        std::vector<ParetoMember> members = r.pareto;
        std::sort(members.begin(), members.end(), [&](const ParetoMember& x, const ParetoMember& y) {
          return r.history[x.evaluation].objectives[a] < r.history[y.evaluation].objectives[a];
        });
        report::Series line{"", {}, "#d62728", 1.0, report::LineStyle::Dotted};
        for (const ParetoMember& m : members) {
          const auto& o = r.history[m.evaluation].objectives;
          front.emplace_back(o[a], o[b]);
          line.points.emplace_back(o[a], o[b]);
        }
        start.emplace_back(r.history[r.start].objectives[a], r.history[r.start].objectives[b]);
        tuned.emplace_back(r.history[r.tuned].objectives[a], r.history[r.tuned].objectives[b]);
        chart.series.push_back(dots("evaluated", all, "#bdbdbd", 1.6));
        chart.series.push_back(line);
        chart.series.push_back(dots("Pareto front", front, "#d62728", 3.5));
        chart.series.push_back(dots("start", start, "#000000", 4.5));
        chart.series.push_back(dots("tuned.*", tuned, "#2ca02c", 4.5));
        html.add_figure(
            report::render_svg(chart, {760, 460}),
            "Every candidate (grey) and the non-dominated ones (red, pareto.jsonl); black: the start, "
            "green: the member written as the tuned rulebase (the knee: nearest to the ideal point).");
      }
    report::Table table;
    table.header = {"member", "evaluation"};
    table.numeric = {false, true};
    for (const ObjectiveSpec& o : r.objectives) {
      table.header.push_back(o.metric);
      table.numeric.push_back(true);
    }
    if (!r.pareto_validation.empty())
      for (const ObjectiveSpec& o : r.objectives) {
        table.header.push_back("validation " + o.metric);
        table.numeric.push_back(true);
      }
    for (std::size_t k = 0; k < r.pareto.size(); ++k) {
      std::vector<std::string> row{r.pareto[k].file + (r.pareto[k].evaluation == r.tuned ? " (tuned)" : ""),
                                   std::to_string(r.pareto[k].evaluation)};
      for (double x : r.history[r.pareto[k].evaluation].objectives) row.push_back(value(x));
      if (k < r.pareto_validation.size())
        for (double x : r.pareto_validation[k]) row.push_back(value(x));
      table.rows.push_back(std::move(row));
    }
    html.add_table(table, "The non-dominated candidates, one rulebase file each.");
  }

  if (!r.validation.empty()) {
    html.add_heading("Validation");
    report::Table table;
    table.header = {"", "evaluation"};
    table.numeric = {false, true};
    for (const ObjectiveSpec& o : r.objectives) {
      table.header.push_back("training " + o.metric);
      table.header.push_back("validation " + o.metric);
      table.numeric.push_back(true);
      table.numeric.push_back(true);
    }
    const auto row = [&](std::string name, std::size_t evaluation, const std::vector<double>& validation) {
      std::vector<std::string> cells{std::move(name), std::to_string(evaluation)};
      for (std::size_t k = 0; k < r.objectives.size(); ++k) {
        cells.push_back(value(r.history[evaluation].objectives[k]));
        cells.push_back(value(validation[k]));
      }
      table.rows.push_back(std::move(cells));
    };
    row("start", r.validation.front().evaluation, r.validation.front().objectives);
    if (r.tuned_validation) row("tuned", r.tuned, *r.tuned_validation);
    html.add_table(table,
                   std::to_string(r.validation.size()) + " validation checks" +
                       (r.stopped_early ? "; the search stopped early after " + std::to_string(q.patience) +
                                              " checks without a better validation cost"
                                        : "") +
                       ". The tuned rulebase is the candidate with the best validation cost.");
  }

  // Membership functions of the variables with a free parameter.
  std::set<std::pair<int, std::size_t>> touched;
  for (std::size_t i = 0; i < v.space.parameters().size(); ++i)
    if (v.space.is_free(i) && v.space.parameters()[i].site.owner != ParameterSite::Owner::Rule)
      touched.insert(
          {static_cast<int>(v.space.parameters()[i].site.owner), v.space.parameters()[i].site.variable});
  if (!touched.empty()) {
    html.add_heading("Membership functions before (dashed) and after (solid)");
    std::vector<report::LineChart> charts;
    for (const auto& [owner, index] : touched) {
      if (owner == static_cast<int>(ParameterSite::Owner::Input))
        charts.push_back(
            membership_before_after(v.space.base().inputs[index], v.tuned_model.inputs[index], "input"));
      else
        charts.push_back(
            membership_before_after(v.space.base().outputs[index], v.tuned_model.outputs[index], "output"));
    }
    html.add_figure(report::render_svg_grid(charts, 2, {560, 340}),
                    "Each term in its colour: dashed before, solid after.");
  }

  html.add_heading("Parameters");
  report::Table params;
  params.header = {"parameter", "initial", "tuned", "change", "lower", "upper"};
  params.numeric = {false, true, true, true, true, true};
  for (const ParameterRow& p : parameter_rows(v))
    params.rows.push_back({p.name, value(p.initial), value(p.tuned), value(p.tuned - p.initial),
                           value(p.lower), value(p.upper)});
  html.add_table(params,
                 "The free parameters and their search bounds (--bounds around the start, inside each range, "
                 "made consistent with the order and mirror constraints).");

  html.add_heading("Coverage of the tuned rulebase");
  report::Table cov;
  cov.header = {
      "", "proven covered", "uncovered fraction", "undecided fraction", "lowest bound", "uncovered boxes"};
  cov.numeric = {false, false, true, true, true, true};
  for (const auto& [name, c] : {std::pair{"start", r.coverage_initial}, std::pair{"tuned", r.coverage_tuned}})
    cov.rows.push_back({name, c.proven ? "yes" : "no", value(c.uncovered_fraction),
                        value(c.undecided_fraction), value(c.lowest_bound),
                        std::to_string(c.uncovered_boxes)});
  std::string caption = "Exact coverage (fuzzynav validate --coverage) at threshold " +
                        value(r.coverage_initial.threshold) + ": ";
  if (r.new_gaps.empty()) {
    caption += "no new gap (every proven gap of the tuned rulebase was uncovered or undecided at the start).";
  } else {
    caption += std::to_string(r.new_gaps.size()) + " NEW GAP" + (r.new_gaps.size() == 1 ? "" : "S") +
               ": input regions where no rule reaches the threshold any more, e.g. ";
    const fuzzy::Box& box = r.new_gaps.front();
    for (std::size_t i = 0; i < box.ranges.size() && i < v.space.base().inputs.size(); ++i)
      caption += (i ? ", " : "") + v.space.base().inputs[i].name + " in [" + value(box.ranges[i].lo) + ", " +
                 value(box.ranges[i].hi) + "]";
    caption += " (all in tune.json).";
  }
  html.add_table(cov, caption);
  return html.str();
}

}  // namespace fuzzynav::tune::detail
