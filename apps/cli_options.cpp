// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/cli_options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string_view>
#include <system_error>

#include "apps/command.hpp"
#include "common/output.hpp"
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

namespace {

// Why `text` is not a whole number within [min, max], or empty.
std::string whole_number_error(const std::string& text, std::uint64_t min, std::uint64_t max) {
  // Decimal digits that fit 64 bits: CLI11 would wrap "-1" to 2^64 - 1 and clamp
  // 99999999999999999999 to 2^64 - 1 without a word.
  std::string_view digits(text);
  while (!digits.empty() && (digits.front() == ' ' || digits.front() == '\t')) digits.remove_prefix(1);
  while (!digits.empty() && (digits.back() == ' ' || digits.back() == '\t')) digits.remove_suffix(1);
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  const std::string range = min == 0 && max == UINT64_MAX
                                ? std::string(">= 0")
                                : "from " + std::to_string(min) + " to " + std::to_string(max);
  if (digits.empty() || std::any_of(digits.begin(), digits.end(), [](char c) { return c < '0' || c > '9'; }))
    return "must be a whole number " + range + ", got " + text;
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range || end != digits.data() + digits.size() || value < min ||
      value > max)
    return "must be a whole number " + (range == ">= 0" ? "from 0 to " + std::to_string(UINT64_MAX) : range) +
           ", got " + text;
  return {};
}

// The items of a comma-separated list, or a CLI::ValidationError naming the option.
std::vector<std::string> split_list(const std::string& name, const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? std::string() : item.substr(first, last - first + 1);
    if (item.empty())
      throw CLI::ValidationError(name, "'" + text + "' has an empty item (give values separated by commas)");
    items.push_back(std::move(item));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

}  // namespace

void write_output(const std::string& path, std::string_view content) {
  if (path == "-") {
    std::cout << content;
    return;
  }
  common::write_file_atomic(path, content);
}

void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      const auto& [a, path_a] = outputs[i];
      const auto& [b, path_b] = outputs[j];
      if (path_a.empty() || path_b.empty()) continue;
      const bool same =
          path_a == "-" || path_b == "-" ? path_a == path_b : absolute_path(path_a) == absolute_path(path_b);
      if (same)
        throw UsageError{a + " and " + b + " name the same file '" + path_b +
                         "': give each output its own path"};
    }
}

CLI::Validator whole_number() {
  return CLI::Validator([](std::string& text) { return whole_number_error(text, 0, UINT64_MAX); }, "",
                        "WHOLE NUMBER >= 0");
}

CLI::Validator whole_number(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator([min, max](std::string& text) { return whole_number_error(text, min, max); }, "",
                        "WHOLE NUMBER " + std::to_string(min) + "-" + std::to_string(max));
}

CLI::Option* add_list_option(CLI::App& app, const std::string& name, std::vector<std::string>& target,
                             const std::string& help) {
  return app.add_option_function<std::string>(
      name, [name, &target](const std::string& text) { target = split_list(name, text); }, help);
}

CLI::Option* add_number_list_option(CLI::App& app, const std::string& name, std::vector<double>& target,
                                    const std::string& help) {
  return app.add_option_function<std::string>(
      name,
      [name, &target](const std::string& text) {
        std::vector<double> values;
        for (const std::string& item : split_list(name, text)) {
          const auto value = parse_number(item);
          if (!value) throw CLI::ValidationError(name, "'" + item + "' is not a number");
          values.push_back(*value);
        }
        target = std::move(values);
      },
      help);
}

}  // namespace fuzzynav::app
