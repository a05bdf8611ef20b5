// SPDX-License-Identifier: GPL-3.0-or-later
// Diagnostics moved to the shared base library (common/diagnostic.hpp, fuzzynav::common) so that
// every module reports through the same type without depending on dsl. This header keeps the
// dsl:: names: existing code and tests keep compiling unchanged.
#pragma once

#include "common/diagnostic.hpp"

namespace fuzzynav::dsl {

using common::Diagnostic;
using common::Severity;
using common::SourcePosition;

using common::closest_name;
using common::diagnostic_at;
using common::file_error;
using common::format;
using common::has_errors;
using common::name_of;
using common::position_of;
using common::to_json;

}  // namespace fuzzynav::dsl
