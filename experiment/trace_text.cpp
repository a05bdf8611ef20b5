// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/trace_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <sstream>

#include "fuzzy_engine/fuzzylite_bridge.hpp"

namespace fuzzynav::experiment {

std::string shortest_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string rule_text(const fuzzy::EngineModel& model, const fuzzy::Rule& rule) {
  if (!rule.text.empty()) return rule.text;
  try {
    return fuzzy::fuzzylite_rule_text(model, rule);
  } catch (const std::exception&) {
    return "(rule)";
  }
}

namespace {

std::string bar(double degree) {
  constexpr int kWidth = 10;
  const double clamped = std::isnan(degree) ? 0.0 : std::min(1.0, std::max(0.0, degree));
  const int filled = static_cast<int>(std::lround(clamped * kWidth));
  return "|" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(kWidth - filled), ' ') + "|";
}

std::string fixed(double value) {
  if (std::isnan(value)) return "  nan";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%5.3f", value);
  return buffer;
}

}  // namespace

std::string evaluation_text(const fuzzy::EngineModel& model, std::span<const double> outputs,
                            const fuzzy::Trace* trace) {
  std::ostringstream out;
  if (trace) {
    out << "inputs:\n";
    for (std::size_t i = 0; i < model.inputs.size(); ++i) {
      out << "  " << model.inputs[i].name << " = " << shortest_number(trace->inputs[i]) << "\n    ";
      for (std::size_t t = 0; t < model.inputs[i].terms.size(); ++t)
        out << (t ? "  " : "") << model.inputs[i].terms[t].name << " " << fixed(trace->input_degrees[i][t]);
      out << "\n";
    }
    out << "rules (degree, * = fired):\n";
    std::size_t block_shown = static_cast<std::size_t>(-1);
    for (const fuzzy::RuleTrace& r : trace->rules) {
      const fuzzy::RuleBlock& block = model.rule_blocks[r.block];
      if (r.block != block_shown && model.rule_blocks.size() > 1) {
        out << "  block " << (block.name.empty() ? std::to_string(r.block + 1) : block.name)
            << (block.enabled ? "" : " (disabled)") << ":\n";
      }
      block_shown = r.block;
      char number[16];
      std::snprintf(number, sizeof number, "%3zu", r.rule + 1);
      out << "  " << number << " " << fixed(r.activation_degree) << " " << bar(r.activation_degree)
          << (r.fired ? " * " : "   ") << rule_text(model, block.rules[r.rule]) << "\n";
    }
    out << "outputs:\n";
  }
  for (std::size_t o = 0; o < model.outputs.size(); ++o) {
    out << (trace ? "  " : "") << model.outputs[o].name << " = " << shortest_number(outputs[o]);
    if (trace) {
      const fuzzy::OutputTrace& ot = trace->outputs[o];
      if (!ot.defuzzified) {
        out << "  (no rule fired: "
            << (model.outputs[o].lock_previous ? "previous value or default" : "default") << ")";
      } else {
        // Activated terms, by term, with the strongest degree of each.
        std::map<std::size_t, double> strongest;
        for (const auto& a : ot.activated)
          strongest[a.term] = strongest.count(a.term) ? std::max(strongest[a.term], a.degree) : a.degree;
        out << "  (activated:";
        for (const auto& [term, degree] : strongest)
          out << " " << model.outputs[o].terms[term].name << " " << fixed(degree);
        out << ")";
      }
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace fuzzynav::experiment
