// SPDX-License-Identifier: GPL-3.0-or-later
// The navigator loader lives in the experiment library (experiment/navigator_loader.hpp), which
// the runners of bench, sweep and tune share; the commands keep their app:: names for it.
#pragma once

#include "experiment/navigator_loader.hpp"
#include "apps/rulebase_loader.hpp"

namespace fuzzynav::app {
using experiment::choose_rulebase;
using experiment::load_navigator;
using experiment::LoadedNavigator;
using experiment::NavigatorSources;
using experiment::read_navigator_or_report;
}  // namespace fuzzynav::app
