// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the rule language on its own (dsl::parse_rule), as the JSON reader uses it for
// every rule string. A rule that parses must format to text that parses again to the same
// text (the canonical form is a fixed point), and must run in an engine.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "dsl/rulebase.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

// Variables to resolve names against: the navigator's names, hedge-like and keyword-like
// term names, a term-less output.
constexpr const char* kVariables = R"(Engine: rules
InputVariable: course
  enabled: true
  range: -1.570 1.570
  lock-range: false
  term: LEFT Gaussian -1.000 0.400
  term: AHEAD Gaussian 0.000 0.400
  term: RIGHT Gaussian 1.000 0.400
InputVariable: proximityFwd
  enabled: true
  range: 0.000 3.000
  lock-range: true
  term: NEAR ZShape 0.300 1.000
  term: FAR SShape 0.500 2.000
InputVariable: motion
  enabled: true
  range: -1.500 1.500
  lock-range: false
  term: BACK Ramp 0.000 -1.500
  term: STOP Triangle -0.300 0.000 0.300
  term: FWD Ramp 0.000 1.500
OutputVariable: speed
  enabled: true
  range: -1.000 3.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0.000
  lock-previous: false
  term: REVERSE Triangle -1.000 -0.500 0.000
  term: SLOW Triangle 0.000 0.500 1.000
  term: FAST Triangle 0.500 2.000 3.000
OutputVariable: yawrate
  enabled: true
  range: -2.000 2.000
  lock-range: false
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  lock-previous: true
  term: LEFT Triangle -2.000 -1.000 0.000
  term: ZERO Triangle -0.500 0.000 0.500
  term: RIGHT Triangle 0.000 1.000 2.000
RuleBlock: navigation
  enabled: true
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if course is AHEAD then speed is FAST
)";

const fuzzynav::fuzzy::EngineModel& variables() {
  static const fuzzynav::fuzzy::EngineModel model = [] {
    auto loaded = fuzzynav::dsl::parse_rulebase(kVariables, fuzzynav::dsl::Format::Fll, "variables.fll");
    if (!loaded.model) {
      std::fputs(fuzzynav::dsl::format(loaded.diagnostics).c_str(), stderr);
      std::abort();
    }
    return *loaded.model;
  }();
  return model;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fuzzynav;
  const std::string_view text = fuzz::as_text(data, size);
  const fuzzy::EngineModel& model = variables();
  const dsl::RuleResult parsed = dsl::parse_rule(text, model, "rule");
  fuzz::check_diagnostics(parsed.diagnostics, "rule", text, parsed.rule.has_value());
  if (!parsed.rule) return 0;

  const std::string canonical = dsl::format_rule(*parsed.rule, model);
  const dsl::RuleResult again = dsl::parse_rule(canonical, model, "canonical");
  FUZZ_CHECK_MSG(again.rule.has_value(), canonical + "\n" + dsl::format(again.diagnostics));
  FUZZ_CHECK_MSG(dsl::format_rule(*again.rule, model) == canonical, canonical);
  FUZZ_CHECK(again.uses_and == parsed.uses_and && again.uses_or == parsed.uses_or);

  // The rule alone in the block, with the operators it needs (as the readers would ask for).
  fuzzy::EngineModel with_rule = model;
  with_rule.rule_blocks.front().rules = {*parsed.rule};
  fuzz::exercise_engine(with_rule);
  return 0;
}
