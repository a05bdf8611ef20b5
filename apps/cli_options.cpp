#include "apps/cli_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "apps/command.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/scenario.hpp"

namespace fuzzynav::app {
namespace {

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

template <typename Names>
std::string join(const Names& names) {
  std::string text;
  for (const auto& name : names) {
    std::string_view n;
    if constexpr (requires { name.first; })
      n = name.first;
    else
      n = name;
    text += (text.empty() ? "" : ", ") + std::string(n);
  }
  return text;
}

}  // namespace

std::string mu_range_text() { return "(0, " + number_text(kMaxMu) + "]"; }

void check_mu(double mu, const std::string& flag) {
  if (!(std::isfinite(mu) && mu > 0.0 && mu <= kMaxMu))
    throw UsageError{flag + " must be a friction coefficient in " + mu_range_text() + ", got " + number_text(mu)};
}

void check_integrator(const std::string& name) {
  const auto names = sim::integrator_names();
  if (std::none_of(names.begin(), names.end(), [&](const auto& entry) { return entry.first == name; }))
    throw UsageError{"--integrator must be one of " + join(names) + "; got '" + name + "'"};
}

std::string integrator_help() {
  return "Physics integrator: vehicle (the vehicle file's own setting), rk4 or semi-implicit-euler";
}

void check_engine(const std::string& name, const std::string& flag) {
  const auto names = fuzzy::evaluator_backends();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw UsageError{flag + " must be one of " + join(names) + "; got '" + name + "'"};
}

CLI::Option* add_output_option(CLI::App& app, std::string& target, const std::string& help) {
  return app.add_option("-o,--out,--output", target, help);
}

CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto first = text.find_first_not_of(" \t");
        if (first != std::string::npos && text[first] == '-') return "must be a whole number >= 0, got " + text;
        return {};
      },
      "", "WHOLE NUMBER >= 0");
}

}  // namespace fuzzynav::app
