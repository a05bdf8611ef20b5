#include "experiment/inputs.hpp"

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "experiment/navigator_loader.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::experiment {

namespace {

std::string absolute(const std::string& path) {
  if (path.empty()) return path;
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::absolute(path, error);
  return (error ? std::filesystem::path(path) : resolved).lexically_normal().string();
}

}  // namespace

std::string fingerprint_inputs(std::string_view rulebase_text, const vehicle::Params& vehicle,
                               sim::EngineKind engine) {
  return "rulebase\n" + std::string(rulebase_text) + "\nvehicle\n" +
         vehicle::params_to_json(vehicle, "vehicle") + "\nengine " + std::string(sim::name_of(engine));
}

BatchContext make_context(const vehicle::Params& vehicle, const fuzzy::Evaluator& navigator,
                          const sim::NavigatorBinding& binding, sim::EngineKind engine, double nominal_speed,
                          std::string fingerprint) {
  BatchContext c;
  c.vehicle = &vehicle;
  c.navigator = &navigator;
  c.binding = binding;
  c.engine = engine;
  c.nominal_speed = nominal_speed;
  c.fingerprint_inputs = std::move(fingerprint);
  return c;
}

void apply_integrator(sim::SuiteWorlds& worlds, const BenchInputs& inputs) {
  if (!inputs.integrator) return;
  for (sim::SuiteWorld& world : worlds.worlds) world.scenario.timing.integrator = *inputs.integrator;
}

std::unique_ptr<BenchInputs> load_bench_inputs(const std::string& suite_path, const RunInputs& given,
                                               std::ostream& err) {
  auto inputs = std::make_unique<BenchInputs>();
  sim::SuiteLoad load = sim::load_suite(suite_path);
  err << dsl::format(load.diagnostics);
  if (!load.suite) return nullptr;
  inputs->suite = std::move(*load.suite);
  inputs->suite_path = absolute(suite_path);
  inputs->given = given;
  inputs->given.rulebase = absolute(given.rulebase);
  inputs->given.vehicle = absolute(given.vehicle);
  if (!given.rulebase.empty()) inputs->suite.rulebase = inputs->given.rulebase;
  if (!given.vehicle.empty()) inputs->suite.vehicle = inputs->given.vehicle;
  inputs->vehicle_path = absolute(inputs->suite.vehicle);

  std::optional<LoadedNavigator> loaded =
      load_navigator({suite_path, "suite", inputs->suite.vehicle, inputs->suite.rulebase, given.engine}, err);
  if (!loaded) return nullptr;
  inputs->vehicle = std::move(loaded->vehicle);
  inputs->rulebase = std::move(loaded->rulebase);
  inputs->navigator = std::move(loaded->navigator);
  inputs->footprint = sim::footprint_of(inputs->vehicle);
  sim::EngineKind engine = sim::EngineKind::Native;
  for (const auto& [name, kind] : sim::engine_names())
    if (name == loaded->engine) engine = kind;
  // The rulebase's bytes as the loader read them (any format, byte for byte).
  inputs->context =
      make_context(inputs->vehicle, *inputs->navigator, loaded->binding, engine, inputs->suite.nominal_speed,
                   fingerprint_inputs(inputs->rulebase.text, inputs->vehicle, engine));
  for (const auto& [name, kind] : sim::integrator_names())
    if (name == given.integrator) inputs->integrator = kind;
  return inputs;
}

}  // namespace fuzzynav::experiment
