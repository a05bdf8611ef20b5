#include "experiment/navigator_loader.hpp"

#include <ostream>

#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/engine.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::experiment {

std::optional<LoadedNavigator> load_navigator(const NavigatorSources& sources, std::ostream& err) {
  LoadedNavigator n;
  if (sources.vehicle.empty()) {
    n.vehicle = vehicle::table_a1();
  } else {
    const vehicle::ParamsLoad load = vehicle::load_params_file(sources.vehicle);
    err << dsl::format(load.diagnostics);
    if (!load.ok()) return std::nullopt;
    n.vehicle = *load.params;
  }

  if (sources.rulebase.empty()) {
    err << sources.origin << ": error: the " << sources.origin_kind
        << " names no rulebase; give one with --rulebase FILE\n";
    return std::nullopt;
  }
  n.engine = sources.engine.empty() ? "native" : sources.engine;
  // The native evaluator compiles the model itself: no separate check compile for it.
  std::optional<LoadedRulebase> rulebase =
      load_rulebase_or_report(sources.rulebase, err, /*compile_check=*/n.engine != "native");
  if (!rulebase) return std::nullopt;
  n.rulebase = std::move(*rulebase);
  const sim::NavigatorBindingResult bound = sim::bind_navigator(*n.rulebase.model);
  if (!bound.binding) {
    err << n.rulebase.path << ": error: " << bound.error << "\n";
    return std::nullopt;
  }
  n.binding = *bound.binding;
  try {
    n.navigator = fuzzy::make_evaluator(
        n.engine, *n.rulebase.model,
        n.rulebase.format == "fll" ? std::string_view(n.rulebase.text) : std::string_view());
  } catch (const fuzzy::CompileError& e) {
    // What load_rulebase_or_report's check compile would have said.
    dsl::Diagnostic d;
    d.file = n.rulebase.path;
    d.message = e.what();
    err << dsl::format(d);
    return std::nullopt;
  } catch (const std::exception& e) {
    err << n.rulebase.path << ": error: the " << n.engine
        << " engine cannot evaluate this rulebase: " << e.what() << "\n";
    return std::nullopt;
  }
  return n;
}

}  // namespace fuzzynav::experiment
