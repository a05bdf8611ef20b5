// SPDX-License-Identifier: GPL-3.0-or-later
// What a rulebase file says, before names are resolved: every value as written, with where it
// was written. The FLL and JSON readers produce a Spec; one compile pass (compile.cpp) turns it
// into a fuzzy::EngineModel, so both formats get the same checks and the same messages.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "dsl/detail/source.hpp"

namespace fuzzynav::dsl::detail {

template <typename T>
struct Located {
  T value{};
  Where where;
};
using LocatedText = Located<std::string>;

// Text embedded in the file (a rule, a formula) with where each of its bytes came from.
struct EmbeddedText {
  std::string text;
  Where where;  // the first byte of `text`
  // Source offset of each byte of `text` (and one past its end), when the text is not a
  // contiguous slice of the source (a JSON string with escapes); empty otherwise.
  std::vector<std::size_t> offsets;

  std::size_t source_offset(std::size_t offset_in_text) const;
};

struct TermSpec {
  Where where;  // the term as a whole
  LocatedText name;
  LocatedText type;
  std::vector<LocatedText> parameters;  // as written; numbers as text
  // In FLL the height is the optional trailing parameter; JSON keeps it apart, in `height`.
  bool height_in_parameters = true;
  std::optional<LocatedText> height;
  // A Function term's formula (FLL: the rest of the line; JSON: "formula").
  std::optional<EmbeddedText> formula;
  bool reported = false;  // the reader already reported what is wrong with it
};

struct DefuzzifierSpec {
  LocatedText name;
  std::optional<LocatedText> resolution;     // integral defuzzifiers
  std::optional<LocatedText> weighted_type;  // WeightedAverage, WeightedSum
};

struct ActivationSpec {
  LocatedText name;
  std::vector<LocatedText> parameters;  // positional, as FLL writes them (`Threshold >= 0.1`)
};

struct VariableSpec {
  bool output = false;
  Where where;  // the section header
  LocatedText name;
  std::optional<LocatedText> description;
  std::optional<Located<bool>> enabled;
  Where range_where;
  bool range_given = false;  // a `range:` line was written (even if malformed)
  std::optional<std::pair<LocatedText, LocatedText>> range;
  std::optional<Located<bool>> lock_range;
  std::vector<TermSpec> terms;
  // Outputs only. An operator name of "none" means none.
  std::optional<LocatedText> aggregation;
  std::optional<DefuzzifierSpec> defuzzifier;
  bool defuzzifier_none = false;
  bool defuzzifier_reported = false;  // written but unreadable (reported by the reader)
  bool aggregation_reported = false;
  std::optional<LocatedText> default_value;
  std::optional<Located<bool>> lock_previous;
};

struct RuleSpec {
  std::string text;
  Where where;  // the first byte of `text`
  // Source offset of each byte of `text` (and one past its end), when the text is not a
  // contiguous slice of the source (a JSON string with escapes); empty otherwise.
  std::vector<std::size_t> offsets;
  std::optional<Located<bool>> enabled;

  std::size_t source_offset(std::size_t offset_in_text) const;
};

struct RuleBlockSpec {
  Where where;
  LocatedText name;
  std::optional<LocatedText> description;
  std::optional<Located<bool>> enabled;
  std::optional<LocatedText> conjunction;
  std::optional<LocatedText> disjunction;
  std::optional<LocatedText> implication;
  std::optional<ActivationSpec> activation;
  std::vector<RuleSpec> rules;
};

struct EngineSpec {
  LocatedText name;
  std::optional<LocatedText> description;
  // Variables and rule blocks in file order: a rule sees the variables declared before it.
  std::vector<std::variant<VariableSpec, RuleBlockSpec>> sections;
  std::optional<LocatedText> semantics;   // "fuzzylite" or "matlab"
  std::optional<LocatedText> properties;  // JSON object text
  bool variables_reported = false;        // the reader reported missing inputs/outputs
};

}  // namespace fuzzynav::dsl::detail
