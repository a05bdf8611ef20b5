// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav plot: SVG plots of a rulebase.
//
//   fuzzynav plot mf RULEBASE [VAR...] -o FILE.svg
//       every term of each variable (all variables when none is named), one panel per variable,
//       like Fig. 6 of Rodic & Mester (2013);
//   fuzzynav plot surface RULEBASE IN1 IN2 OUT [--fix name=value ...] -o FILE.svg
//       the control surface OUT(IN1, IN2) as a colour map with contour lines, the other inputs
//       fixed at the given values or at their range midpoints, like MATLAB's gensurf;
//   fuzzynav plot scenario SCENARIO [--vehicle FILE] -o FILE.svg
//       a scenario before it is run: walls, obstacles, zones, start (with the robot's footprint),
//       target, its sectors, and the optimal path (stored, or computed as bench computes it).
//
// Memberships come from the engine's own fuzzy::membership, surfaces from the compiled engine
// (a fresh state per point). The SVG is written through sim::write_file_atomic, so a failed run
// leaves no partial file. Units on the axes come from a trailing "(unit)" in a variable's
// description, e.g. "reference forward speed (m/s)".
#include <CLI/App.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/rulebase_loader.hpp"
#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/membership.hpp"
#include "report/html_report.hpp"
#include "report/map.hpp"
#include "report/plot.hpp"
#include "sim/generate_world.hpp"
#include "sim/output.hpp"
#include "sim/run.hpp"
#include "sim/scenario.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::app {
namespace {

// A failure the user can fix (exit status 1), e.g. a misspelt variable.
struct PlotError {
  std::string message;
};

struct PlotOptions {
  std::string rulebase;
  std::vector<std::string> variables;  // mf: the variables; surface: IN1 IN2 OUT
  std::string in1, in2, out;           // surface: the positional IN1 IN2 OUT, into `variables`
  std::vector<std::string> fixed;      // surface: --fix name=value
  std::string output;
  std::size_t samples = 401;  // mf: points per term
  std::size_t grid = 61;      // surface: points per axis
  int columns = 2;            // mf: panels per row
};

// The unit in a description's last parenthesised group when it looks like one ("(m/s)",
// "(rad)"): short and without spaces. Empty otherwise.
std::string unit_of(const std::string& description) {
  const auto close = description.rfind(')');
  if (close == std::string::npos) return {};
  const auto open = description.rfind('(', close);
  if (open == std::string::npos) return {};
  const std::string unit = description.substr(open + 1, close - open - 1);
  if (unit.empty() || unit.size() > 8 || unit.find(' ') != std::string::npos) return {};
  return unit;
}

std::vector<std::string> variable_names(const fuzzy::EngineModel& model, bool inputs, bool outputs) {
  std::vector<std::string> names;
  if (inputs)
    for (const auto& v : model.inputs) names.push_back(v.name);
  if (outputs)
    for (const auto& v : model.outputs) names.push_back(v.name);
  return names;
}

[[noreturn]] void unknown(const std::string& what, const std::string& name,
                          const std::vector<std::string>& known) {
  std::string message = "unknown " + what + " '" + name + "'";
  const std::string suggestion = dsl::closest_name(name, known);
  if (!suggestion.empty()) message += "; did you mean '" + suggestion + "'?";
  throw PlotError{message + " (" + what + "s: " + join_names(known) + ")"};
}

std::optional<std::size_t> index_of(const auto& variables, const std::string& name) {
  for (std::size_t i = 0; i < variables.size(); ++i)
    if (variables[i].name == name) return i;
  return std::nullopt;
}

void write(const std::string& path, const std::string& svg) {
  try {
    write_output(path, svg);  // "-": stdout
  } catch (const sim::OutputError& e) {
    throw PlotError{e.what()};
  }
}

// Where the line that says what was written goes: stdout, unless the SVG itself went there.
std::ostream& summary_stream(const std::string& output) { return output == "-" ? std::cerr : std::cout; }

// ---- plot mf ----------------------------------------------------------------------------------

template <typename Variable>
report::LineChart membership_chart(const Variable& variable, const char* kind, std::size_t samples) {
  report::LineChart chart;
  chart.title = variable.name + " (" + kind + ")";
  chart.x.label = variable.name;
  chart.x.unit = unit_of(variable.description);
  chart.y.label = "membership";
  const bool finite = std::isfinite(variable.minimum) && std::isfinite(variable.maximum) &&
                      variable.minimum < variable.maximum;
  double lo = variable.minimum, hi = variable.maximum;
  if (!finite) {
    // No usable range (fuzzylite's default is infinite): centre a window on the terms instead.
    lo = -1.0;
    hi = 1.0;
  }
  chart.x.range = report::Range{lo, hi};
  double top = 1.0;
  for (const fuzzy::Term& term : variable.terms) {
    if (std::holds_alternative<fuzzy::Linear>(term.shape)) {
      std::cerr << "fuzzynav plot: note: term '" << term.name << "' of '" << variable.name
                << "' is Linear (it depends on the inputs): not plotted\n";
      continue;
    }
    if (const auto* constant = std::get_if<fuzzy::Constant>(&term.shape)) {
      // A Takagi-Sugeno constant is a value, not a fuzzy set: mark where it lies.
      chart.x_markers.push_back({constant->value, term.name, "#555555"});
      continue;
    }
    report::Series series;
    series.name = term.name;
    series.width = 2.0;
    for (std::size_t k = 0; k < samples; ++k) {
      const double x =
          k + 1 == samples ? hi : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(samples - 1);
      const double y = fuzzy::membership(term.shape, x);
      series.points.emplace_back(x, y);
      if (std::isfinite(y)) top = std::max(top, y);
    }
    chart.series.push_back(std::move(series));
  }
  chart.y.range = report::Range{0.0, top > 1.0 ? top : 1.0};
  return chart;
}

int plot_mf(const fuzzy::EngineModel& model, const PlotOptions& options) {
  std::vector<report::LineChart> charts;
  if (options.variables.empty()) {
    for (const auto& v : model.inputs) charts.push_back(membership_chart(v, "input", options.samples));
    for (const auto& v : model.outputs) charts.push_back(membership_chart(v, "output", options.samples));
  } else {
    for (const std::string& name : options.variables) {
      if (const auto i = index_of(model.inputs, name)) {
        charts.push_back(membership_chart(model.inputs[*i], "input", options.samples));
      } else if (const auto o = index_of(model.outputs, name)) {
        charts.push_back(membership_chart(model.outputs[*o], "output", options.samples));
      } else {
        unknown("variable", name, variable_names(model, true, true));
      }
    }
  }
  if (charts.empty()) throw PlotError{"the rulebase has no variables to plot"};
  const std::string title = "Membership functions of " + (model.name.empty() ? options.rulebase : model.name);
  const int columns = charts.size() == 1 ? 1 : options.columns;
  const std::string svg = charts.size() == 1
                              ? report::render_svg(charts.front(), {640.0, 400.0})
                              : report::render_svg_grid(charts, columns, {480.0, 300.0}, title);
  write(options.output, svg);
  summary_stream(options.output) << options.output << ": membership functions of " << charts.size()
                                 << (charts.size() == 1 ? " variable" : " variables") << "\n";
  return kSuccess;
}

// ---- plot surface -----------------------------------------------------------------------------

int plot_surface(const fuzzy::EngineModel& model, const PlotOptions& options) {
  if (options.variables.size() != 3) throw UsageError{"plot surface needs IN1 IN2 OUT"};
  const std::vector<std::string> input_list = variable_names(model, true, false);
  const auto in1 = index_of(model.inputs, options.variables[0]);
  if (!in1) unknown("input", options.variables[0], input_list);
  const auto in2 = index_of(model.inputs, options.variables[1]);
  if (!in2) unknown("input", options.variables[1], input_list);
  const auto out = index_of(model.outputs, options.variables[2]);
  if (!out) unknown("output", options.variables[2], variable_names(model, false, true));

  for (std::size_t i : {*in1, *in2}) {
    const auto& v = model.inputs[i];
    if (!(std::isfinite(v.minimum) && std::isfinite(v.maximum) && v.minimum < v.maximum))
      throw PlotError{"input '" + v.name + "' has no finite range to plot over"};
  }
  // Every other input: its --fix value, or its range midpoint.
  std::vector<double> inputs(model.inputs.size());
  std::vector<bool> fixed(model.inputs.size(), false);
  for (const std::string& assignment : options.fixed) {
    const auto eq = assignment.find('=');
    const std::string name = assignment.substr(0, eq);  // checked by check_surface_arguments
    const auto index = index_of(model.inputs, name);
    if (!index) unknown("input", name, input_list);
    inputs[*index] = *parse_number(assignment.substr(eq + 1));
    fixed[*index] = true;
  }
  std::string held;
  for (std::size_t i = 0; i < model.inputs.size(); ++i) {
    if (i == *in1 || i == *in2) continue;
    if (!fixed[i]) {
      const auto& v = model.inputs[i];
      if (!(std::isfinite(v.minimum) && std::isfinite(v.maximum)))
        throw PlotError{"input '" + v.name + "' has no finite range: give its value with --fix " + v.name +
                        "=VALUE"};
      inputs[i] = 0.5 * (v.minimum + v.maximum);
    }
    held += (held.empty() ? "" : ", ") + model.inputs[i].name + " = " + number_text(inputs[i]);
  }

  const fuzzy::Engine engine = fuzzy::compile(model);
  fuzzy::Workspace workspace(engine);
  std::vector<double> outputs(model.outputs.size());
  const auto& x_var = model.inputs[*in1];
  const auto& y_var = model.inputs[*in2];
  const auto& z_var = model.outputs[*out];
  report::Surface surface;
  surface.title = z_var.name + " over " + x_var.name + " and " + y_var.name;
  surface.subtitle = held;
  surface.x = {x_var.name, unit_of(x_var.description), std::nullopt};
  surface.y = {y_var.name, unit_of(y_var.description), std::nullopt};
  surface.value = {z_var.name, unit_of(z_var.description), std::nullopt};
  const std::size_t n = options.grid;
  const auto axis = [n](double lo, double hi) {
    std::vector<double> values(n);
    for (std::size_t k = 0; k < n; ++k)
      values[k] = k + 1 == n ? hi : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(n - 1);
    return values;
  };
  surface.xs = axis(x_var.minimum, x_var.maximum);
  surface.ys = axis(y_var.minimum, y_var.maximum);
  surface.values.resize(n * n);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      inputs[*in1] = surface.xs[i];
      inputs[*in2] = surface.ys[j];
      workspace.reset();  // each point from a fresh state: no lock-previous memory
      fuzzy::evaluate(engine, inputs, workspace, outputs);
      surface.values[j * n + i] = outputs[*out];
    }
  write(options.output, report::render_svg(surface, {720.0, 560.0}));
  summary_stream(options.output) << options.output << ": " << z_var.name << " over " << x_var.name << " x "
                                 << y_var.name << " (" << n << " x " << n << " points"
                                 << (held.empty() ? "" : "; " + held) << ")\n";
  return kSuccess;
}

// What the command line of `plot surface` gets wrong by itself, before the rulebase is read:
// usage errors (exit 2). Names the rulebase does not have are invalid input (exit 1) later.
void check_surface_arguments(const PlotOptions& options) {
  if (options.variables.size() != 3) throw UsageError{"plot surface needs IN1 IN2 OUT"};
  if (options.variables[0] == options.variables[1])
    throw UsageError{"IN1 and IN2 are the same input '" + options.variables[0] + "'"};
  std::vector<std::string> names;
  for (const std::string& assignment : options.fixed) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos) throw UsageError{"--fix expects name=value, got '" + assignment + "'"};
    const std::string name = assignment.substr(0, eq);
    if (name == options.variables[0] || name == options.variables[1])
      throw UsageError{"--fix " + name + ": '" + name + "' is an axis of the surface"};
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw UsageError{"--fix " + name + " is given twice"};
    names.push_back(name);
    const auto value = parse_number(assignment.substr(eq + 1));
    if (!value || !std::isfinite(*value))
      throw UsageError{"--fix " + name + ": '" + assignment.substr(eq + 1) + "' is not a number"};
  }
}

int run_plot(const PlotOptions& options, bool surface) {
  if (surface) check_surface_arguments(options);
  if (surface ? options.grid < 2 || options.grid > 500 : options.samples < 2 || options.samples > 100'000)
    throw UsageError{surface ? "--grid must be from 2 to 500" : "--samples must be from 2 to 100000"};
  if (options.columns < 1) throw UsageError{"--columns must be at least 1"};
  const auto rulebase = load_rulebase_or_report(options.rulebase, std::cerr);
  if (!rulebase) return kFailure;
  try {
    return surface ? plot_surface(*rulebase->model, options) : plot_mf(*rulebase->model, options);
  } catch (const PlotError& e) {
    std::cerr << "fuzzynav plot: error: " << e.message << "\n";
    return kFailure;
  }
}

struct ScenarioPlotOptions {
  std::string scenario;
  std::string vehicle;
  std::string output;
};

// plot scenario: the map a run's report would draw, before the run.
int plot_scenario(const ScenarioPlotOptions& o) {
  sim::ScenarioLoad load = sim::load_scenario(o.scenario);
  std::cerr << dsl::format(load.diagnostics);
  if (!load.scenario) return kFailure;
  const sim::Scenario& scenario = *load.scenario;
  vehicle::Params params = vehicle::table_a1();
  const std::string vehicle_file = o.vehicle.empty() ? scenario.vehicle : o.vehicle;
  if (!vehicle_file.empty()) {
    const vehicle::ParamsLoad vehicle = vehicle::load_params_file(vehicle_file);
    std::cerr << dsl::format(vehicle.diagnostics);
    if (!vehicle.ok()) return kFailure;
    params = *vehicle.params;
  }
  const sim::Footprint footprint = sim::footprint_of(params);
  std::vector<report::MapTrace> traces;
  // The sectors of metadata.sectors (the paper's A, B, C) as thin dotted boxes.
  const std::vector<std::string> sector_colours{"#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"};
  std::size_t k = 0;
  for (const sim::Region& r : sim::regions_from_metadata(scenario)) {
    const sim::Bounds& b = r.box;
    traces.push_back(
        {"sector " + r.name,
         sector_colours[k++ % sector_colours.size()],
         {{b.min.x, b.min.y}, {b.max.x, b.min.y}, {b.max.x, b.max.y}, {b.min.x, b.max.y}, {b.min.x, b.min.y}},
         1.0,
         true});
  }
  std::string title = scenario.name.empty() ? o.scenario : scenario.name;
  const std::optional<sim::OptimalPath> path = sim::optimal_path(scenario, footprint);
  const std::optional<double> stored = sim::stored_optimal_path_length(scenario);
  if (path) {
    traces.push_back({"optimal path", "#2ca02c", path->points, 1.5, true});
    title += ": optimal path " + report::format_number(stored.value_or(path->length_m), 2) + " m";
  } else {
    std::cerr
        << o.scenario
        << ": warning: the robot has no path from the start to the target (with its footprint's bounding "
           "radius on a 5 cm grid, docs/benchmarks.md): drawn without one\n";
    title += ": no path from the start to the target";
  }
  report::MapOptions options;
  options.title = title;
  options.footprint = footprint;
  write_output(o.output, report::map_svg(scenario, traces, options));  // "-": stdout
  if (o.output != "-") std::printf("wrote %s\n", o.output.c_str());
  return kSuccess;
}

const CommandRegistration registration{Command{
    "plot",
    "Plot as SVG: a rulebase's membership functions (plot mf), a control surface (plot surface), a scenario "
    "(plot "
    "scenario)",
    30, [](CLI::App& sub) -> Runner {
      auto mf_options = std::make_shared<PlotOptions>();
      auto surface_options = std::make_shared<PlotOptions>();
      auto scenario_options = std::make_shared<ScenarioPlotOptions>();
      sub.require_subcommand(1);
      CLI::App* mf = sub.add_subcommand(
          "mf", "Every term of each variable (all variables if none is named), like Fig. 6");
      mf->add_option("RULEBASE", mf_options->rulebase, "Rulebase file (.fll, .json, .fis, .fcl)")->required();
      mf->add_option("VAR", mf_options->variables, "Variables to plot (inputs or outputs; default: all)");
      add_output_option(*mf, mf_options->output, "SVG file to write (- for stdout)")->required();
      mf->add_option("--samples", mf_options->samples, "Points per term, 2 to 100000 (default 401)")
          ->check(whole_number());
      mf->add_option("--columns", mf_options->columns, "Panels per row (default 2)")->check(whole_number());
      CLI::App* surface = sub.add_subcommand(
          "surface",
          "The control surface OUT(IN1, IN2) as a colour map with contours (like MATLAB's gensurf)");
      surface->add_option("RULEBASE", surface_options->rulebase, "Rulebase file (.fll, .json, .fis, .fcl)")
          ->required();
      // Three named positionals (one option with expected(3) showed as "IN1(3x)" in the usage).
      surface->add_option("IN1", surface_options->in1, "Input on the x axis")->required();
      surface->add_option("IN2", surface_options->in2, "Input on the y axis")->required();
      surface->add_option("OUT", surface_options->out, "Output shown as colours")->required();
      surface->add_option("--fix", surface_options->fixed,
                          "name=value: hold another input at this value (default: its range midpoint)");
      add_output_option(*surface, surface_options->output, "SVG file to write (- for stdout)")->required();
      surface->add_option("--grid", surface_options->grid, "Points per axis, 2 to 500 (default 61)")
          ->check(whole_number());
      CLI::App* scenario = sub.add_subcommand(
          "scenario",
          "A scenario's map before it is run: walls, obstacles, zones, start, target, optimal path");
      scenario
          ->add_option("SCENARIO", scenario_options->scenario,
                       "Scenario file (JSON, docs/scenario-format.md)")
          ->required();
      scenario->add_option("--vehicle", scenario_options->vehicle,
                           "Vehicle file for the footprint (default: the scenario's, else Table A1)");
      add_output_option(*scenario, scenario_options->output, "SVG file to write (- for stdout)")->required();
      sub.footer(
          "Exit status: 0 written, 1 invalid input (e.g. an unknown variable) or an unwritable file, 2 usage "
          "error.");
      return [mf, mf_options, surface_options, scenario, scenario_options] {
        if (mf->parsed()) return run_plot(*mf_options, false);
        if (scenario->parsed()) return plot_scenario(*scenario_options);
        surface_options->variables = {surface_options->in1, surface_options->in2, surface_options->out};
        return run_plot(*surface_options, true);
      };
    }}};

}  // namespace
}  // namespace fuzzynav::app
