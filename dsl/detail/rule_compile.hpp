// SPDX-License-Identifier: GPL-3.0-or-later
// Parses one rule with the rule-language grammar and resolves its names against the variables
// declared so far. Positions are byte offsets into the rule text.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dsl/detail/source.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::dsl::detail {

struct RuleMessage {
  std::size_t offset = 0;
  Severity severity = Severity::Error;
  std::string message;
};

struct CompiledRule {
  std::optional<fuzzy::Rule> rule;  // present iff no error
  std::vector<RuleMessage> messages;
  std::size_t first_and = kNoOffset;  // offset of the first `and` in the antecedent
  std::size_t first_or = kNoOffset;   // offset of the first `or`
};

// For a name that is not declared (yet): extra words for the message, e.g. " (declared at
// line 40, after this rule: ...)". Empty if there is nothing to add.
using LateNameHint = std::function<std::string(std::string_view name)>;

CompiledRule compile_rule(std::string_view text, const fuzzy::EngineModel& variables_so_far,
                          const LateNameHint& hint = {});

// Whether `name` may name a variable or term: fuzzylite's name characters [A-Za-z0-9_.], not
// empty, and not a word the rule language reserves (if then is and or with, the hedges).
bool is_valid_name(std::string_view name);
bool is_reserved_word(std::string_view name);

}  // namespace fuzzynav::dsl::detail
