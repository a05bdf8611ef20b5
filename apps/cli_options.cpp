#include "apps/cli_options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "apps/command.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/scenario.hpp"

namespace fuzzynav::app {

std::optional<double> parse_number(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

std::string absolute_path(const std::string& path) {
  if (path.empty()) return path;
  std::error_code error;
  const std::filesystem::path result = std::filesystem::absolute(path, error);
  return (error ? std::filesystem::path(path) : result).lexically_normal().string();
}

std::string mu_range_text() { return "(0, " + number_text(kMaxMu) + "]"; }

void check_mu(double mu, const std::string& flag) {
  if (!(std::isfinite(mu) && mu > 0.0 && mu <= kMaxMu))
    throw UsageError{flag + " must be a friction coefficient in " + mu_range_text() + ", got " +
                     number_text(mu)};
}

void check_integrator(const std::string& name) {
  const auto names = sim::integrator_names();
  if (std::none_of(names.begin(), names.end(), [&](const auto& entry) { return entry.first == name; }))
    throw UsageError{"--integrator must be one of " + join_names(names) + "; got '" + name + "'"};
}

std::string integrator_help() {
  return "Physics integrator: vehicle (the vehicle file's own setting), rk4 or semi-implicit-euler";
}

void check_engine(const std::string& name, const std::string& flag) {
  const auto names = fuzzy::evaluator_backends();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw UsageError{flag + " must be one of " + join_names(names) + "; got '" + name + "'"};
}

CLI::Option* add_output_option(CLI::App& app, std::string& target, const std::string& help) {
  return app.add_option("-o,--out,--output", target, help);
}

CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto first = text.find_first_not_of(" \t");
        if (first != std::string::npos && text[first] == '-')
          return "must be a whole number >= 0, got " + text;
        return {};
      },
      "", "WHOLE NUMBER >= 0");
}

}  // namespace fuzzynav::app
