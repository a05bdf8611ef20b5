// SPDX-License-Identifier: GPL-3.0-or-later
// The rulebase loader lives in the experiment library (experiment/rulebase_loader.hpp), which
// the runners of bench, sweep and tune share; the commands keep their app:: names for it.
#pragma once

#include "experiment/rulebase_loader.hpp"

namespace fuzzynav::app {
using experiment::load_rulebase;
using experiment::load_rulebase_or_report;
using experiment::LoadedRulebase;
}  // namespace fuzzynav::app
