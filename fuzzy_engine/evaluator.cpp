// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzzy_engine/evaluator.hpp"

#include <fl/Headers.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/fuzzylite_bridge.hpp"

namespace fuzzynav::fuzzy {
namespace {

constexpr std::array<std::string_view, 2> kBackends{"native", "fuzzylite"};

class NativeEvaluator final : public Evaluator {
 public:
  explicit NativeEvaluator(Engine engine) : engine_(std::move(engine)), workspace_(engine_) {}
  void evaluate(std::span<const double> inputs, std::span<double> outputs) override {
    fuzzy::evaluate(engine_, inputs, workspace_, outputs);
  }
  void evaluate_rows(std::span<const double> inputs, std::span<double> outputs) override {
    fuzzy::evaluate_batch(engine_, inputs, workspace_, outputs);
  }
  void reset() override { workspace_.reset(); }
  std::unique_ptr<Evaluator> clone() const override { return std::make_unique<NativeEvaluator>(engine_); }
  std::string_view backend() const override { return kBackends[0]; }
  std::size_t input_count() const override { return engine_.input_count(); }
  std::size_t output_count() const override { return engine_.output_count(); }

 private:
  Engine engine_;
  Workspace workspace_;
};

class FuzzyliteEvaluator final : public Evaluator {
 public:
  explicit FuzzyliteEvaluator(FuzzyliteEngine engine) : engine_(std::move(engine)) {}
  void evaluate(std::span<const double> inputs, std::span<double> outputs) override {
    const std::size_t n = engine_->numberOfInputVariables();
    for (std::size_t i = 0; i < n; ++i)
      engine_->getInputVariable(i)->setValue(i < inputs.size() ? inputs[i]
                                                               : std::numeric_limits<double>::quiet_NaN());
    bool failed = false;
    try {
      engine_->process();
    } catch (const std::exception&) {
      failed = true;  // fuzzylite throws for a missing operator; report NaN outputs
    }
    for (std::size_t o = 0; o < outputs.size() && o < engine_->numberOfOutputVariables(); ++o)
      outputs[o] =
          failed ? std::numeric_limits<double>::quiet_NaN() : engine_->getOutputVariable(o)->getValue();
  }
  void reset() override { engine_->restart(); }
  std::unique_ptr<Evaluator> clone() const override {
    auto copy = FuzzyliteEngine(engine_->clone());
    copy->restart();
    return std::make_unique<FuzzyliteEvaluator>(std::move(copy));
  }
  std::string_view backend() const override { return kBackends[1]; }
  std::size_t input_count() const override { return engine_->numberOfInputVariables(); }
  std::size_t output_count() const override { return engine_->numberOfOutputVariables(); }

 private:
  FuzzyliteEngine engine_;
};

void check_same_variables(const fl::Engine& engine, const EngineModel& model) {
  const auto mismatch = [](const std::string& what) {
    throw FuzzyliteError("fuzzylite's import of the rulebase differs from the model: " + what);
  };
  if (engine.numberOfInputVariables() != model.inputs.size()) mismatch("number of input variables");
  if (engine.numberOfOutputVariables() != model.outputs.size()) mismatch("number of output variables");
  for (std::size_t i = 0; i < model.inputs.size(); ++i)
    if (engine.getInputVariable(i)->getName() != model.inputs[i].name)
      mismatch("input variable #" + std::to_string(i + 1) + " is '" + engine.getInputVariable(i)->getName() +
               "'");
  for (std::size_t o = 0; o < model.outputs.size(); ++o)
    if (engine.getOutputVariable(o)->getName() != model.outputs[o].name)
      mismatch("output variable #" + std::to_string(o + 1) + " is '" +
               engine.getOutputVariable(o)->getName() + "'");
}

}  // namespace

std::span<const std::string_view> evaluator_backends() { return kBackends; }

std::unique_ptr<Evaluator> make_evaluator(std::string_view backend, const EngineModel& model,
                                          std::string_view fll_source) {
  if (backend == kBackends[0]) return std::make_unique<NativeEvaluator>(compile(model));
  if (backend == kBackends[1]) {
    FuzzyliteEngine engine =
        fll_source.empty() ? fuzzylite_from_model(model) : fuzzylite_from_fll(fll_source);
    check_same_variables(*engine, model);
    return std::make_unique<FuzzyliteEvaluator>(std::move(engine));
  }
  throw std::invalid_argument("unknown engine backend '" + std::string(backend) +
                              "' (known: native, fuzzylite)");
}

}  // namespace fuzzynav::fuzzy
