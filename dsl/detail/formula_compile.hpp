// SPDX-License-Identifier: GPL-3.0-or-later
// Parses a Function term's formula with the formula grammar and resolves its names against
// the variables declared so far (fuzzylite loads a formula where it reads it), into the
// model's postfix program. Positions are byte offsets into the formula text.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "dsl/detail/rule_compile.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::dsl::detail {

struct CompiledFormula {
  std::optional<fuzzy::Function> function;  // present iff no error
  std::vector<RuleMessage> messages;
};

CompiledFormula compile_formula(std::string_view text, const fuzzy::EngineModel& variables_so_far,
                                const LateNameHint& hint = {});

}  // namespace fuzzynav::dsl::detail
