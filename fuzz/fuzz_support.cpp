// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzz/fuzz_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "fuzzy_engine/engine.hpp"

namespace fuzzynav::fuzz {

void invariant_failed(const char* condition, const char* file, int line, std::string_view detail) {
  std::fprintf(stderr, "fuzz invariant failed at %s:%d: %s\n", file, line, condition);
  if (!detail.empty()) std::fprintf(stderr, "%.*s\n", static_cast<int>(detail.size()), detail.data());
  std::abort();
}

void check_diagnostics(std::span<const dsl::Diagnostic> diagnostics, std::string_view file,
                       std::string_view text, bool has_value) {
  const long lines = 1 + std::count(text.begin(), text.end(), '\n');
  for (const dsl::Diagnostic& d : diagnostics) {
    FUZZ_CHECK_MSG(d.file == file, d.file);
    FUZZ_CHECK_MSG(!d.message.empty(), dsl::format(d));
    // Messages are prose: never a parser's mangled C++ type name (X3 names an unnamed parser
    // so, e.g. "N5boost6spirit2x34plus..."), unless the input itself says "boost".
    FUZZ_CHECK_MSG(
        text.find("boost") != std::string_view::npos || d.message.find("boost") == std::string::npos,
        dsl::format(d));
    FUZZ_CHECK_MSG(d.line >= 0 && d.line <= lines, dsl::format(d));
    FUZZ_CHECK_MSG(d.column >= 0, dsl::format(d));
    const std::string shown = dsl::format(d);
    FUZZ_CHECK_MSG(shown.rfind(std::string(file), 0) == 0, shown);
  }
  (void)dsl::to_json(diagnostics);
  FUZZ_CHECK_MSG(has_value != dsl::has_errors(diagnostics), dsl::format(diagnostics));
}

void exercise_engine(const fuzzy::EngineModel& model) {
  std::optional<fuzzy::Engine> engine;
  try {
    engine.emplace(fuzzy::compile(model));
  } catch (const fuzzy::CompileError&) {
    return;  // reported by every command as invalid input
  }
  fuzzy::Workspace workspace(*engine);
  std::vector<double> inputs(model.inputs.size());
  std::vector<double> outputs(model.outputs.size());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Sample points of each input, as fractions of its range (outside it too), then NaN.
  constexpr double kFractions[] = {0.0, 0.5, 1.0, -0.25, 1.25};
  for (double fraction : kFractions) {
    for (std::size_t i = 0; i < model.inputs.size(); ++i) {
      const auto& in = model.inputs[i];
      const bool finite = std::isfinite(in.minimum) && std::isfinite(in.maximum);
      inputs[i] = finite ? in.minimum + fraction * (in.maximum - in.minimum) : fraction;
    }
    fuzzy::evaluate(*engine, inputs, workspace, outputs);
  }
  std::fill(inputs.begin(), inputs.end(), kNaN);
  fuzzy::evaluate(*engine, inputs, workspace, outputs);
  // The trace mode allocates; once is enough.
  std::fill(inputs.begin(), inputs.end(), 0.0);
  fuzzy::Trace trace;
  fuzzy::evaluate(*engine, inputs, workspace, outputs, trace);
}

}  // namespace fuzzynav::fuzz
