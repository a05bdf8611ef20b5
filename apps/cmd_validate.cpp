// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav validate FILE... [--strict] [--json]: reads rulebases (.fll, .json, .fis, .fcl) and reports
// every error and warning, as FILE:LINE:COL: error: MESSAGE with the source line and a caret.
// Exit status 0 when every file is valid, 1 otherwise; warnings fail only with --strict.
// With --coverage [--threshold T] [--mirror SPEC] each valid file also gets a coverage report
// (apps/coverage_output.hpp); every coverage finding is a warning, so --strict fails on it.
//
// Structure: each file becomes a FileReport (load, then run_model_checks on a model that
// loaded), and reports are printed at the end. Further checks on a loaded model (e.g. a
// coverage analysis with its own options) belong in run_model_checks: they add diagnostics and
// JSON fields to the report, and their options to ValidateOptions and setup_validate.
#include <CLI/App.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/coverage_output.hpp"
#include "dsl/rulebase.hpp"

namespace fuzzynav::app {
namespace {

struct ValidateOptions {
  std::vector<std::string> files;
  bool strict = false;
  bool json = false;
  bool coverage = false;                  // --coverage
  CoverageCheckOptions coverage_options;  // --threshold, --mirror, --samples, --seed, --budget, --max-boxes
};

struct FileReport {
  std::string file;
  std::optional<dsl::Format> format;
  std::optional<fuzzy::EngineModel> model;  // present when the file loaded without errors
  std::vector<dsl::Diagnostic> diagnostics;
  std::string text;                                 // the file as read
  nlohmann::json extra = nlohmann::json::object();  // fields that further checks add to --json output
  std::string text_report;  // what further checks print after the file's line (text output)

  std::size_t count(dsl::Severity severity) const {
    std::size_t n = 0;
    for (const auto& d : diagnostics) n += d.severity == severity;
    return n;
  }
  bool valid(bool strict) const {
    return model.has_value() && !dsl::has_errors(diagnostics) &&
           !(strict && count(dsl::Severity::Warning) > 0);
  }
};

// Checks that need a loaded model. Hook: add them here (they append to report.diagnostics and
// report.extra); nothing beyond the readers' own checks yet.
void run_model_checks(const ValidateOptions& options, FileReport& report) {
  if (options.coverage) {
    CoverageCheck check = check_coverage(*report.model, report.file, report.text, options.coverage_options);
    report.diagnostics.insert(report.diagnostics.end(), check.diagnostics.begin(), check.diagnostics.end());
    report.text_report += check.text;
    if (check.report)
      report.extra["coverage"] =
          coverage_json(*report.model, *check.report, check.mirror ? &*check.mirror : nullptr,
                        options.coverage_options.max_boxes);
  }
}

FileReport validate_file(const ValidateOptions& options, const std::string& file) {
  FileReport report;
  report.file = file;
  report.format = dsl::format_from_extension(file);
  dsl::LoadResult loaded = dsl::load_rulebase(file);
  report.model = std::move(loaded.model);
  report.diagnostics = std::move(loaded.diagnostics);
  report.text = std::move(loaded.text);
  if (report.model) run_model_checks(options, report);
  return report;
}

std::size_t rule_count(const fuzzy::EngineModel& model) {
  std::size_t n = 0;
  for (const auto& block : model.rule_blocks) n += block.rules.size();
  return n;
}

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

void print_text(const ValidateOptions& options, const std::vector<FileReport>& reports) {
  for (const FileReport& report : reports) {
    std::cerr << dsl::format(report.diagnostics);
    const std::size_t errors = report.count(dsl::Severity::Error);
    const std::size_t warnings = report.count(dsl::Severity::Warning);
    std::cout << report.file << ": ";
    if (report.valid(options.strict)) {
      std::cout << "valid (" << plural(report.model->inputs.size(), "input") << ", "
                << plural(report.model->outputs.size(), "output") << ", "
                << plural(rule_count(*report.model), "rule") << ", " << plural(warnings, "warning") << ")\n";
    } else if (errors > 0 || !report.model) {
      std::cout << "invalid (" << plural(errors, "error") << ", " << plural(warnings, "warning") << ")\n";
    } else {
      std::cout << "invalid with --strict (" << plural(warnings, "warning") << ")\n";
    }
    std::cout << report.text_report;
  }
}

void print_json(const ValidateOptions& options, const std::vector<FileReport>& reports) {
  nlohmann::json files = nlohmann::json::array();
  bool all_valid = true;
  for (const FileReport& report : reports) {
    nlohmann::json entry;
    entry["file"] = report.file;
    entry["format"] = report.format ? std::string(dsl::name_of(*report.format)) : std::string();
    entry["valid"] = report.valid(options.strict);
    entry["errors"] = report.count(dsl::Severity::Error);
    entry["warnings"] = report.count(dsl::Severity::Warning);
    if (report.model) {
      entry["inputs"] = report.model->inputs.size();
      entry["outputs"] = report.model->outputs.size();
      entry["rules"] = rule_count(*report.model);
    }
    entry["diagnostics"] = nlohmann::json::parse(dsl::to_json(report.diagnostics));
    for (const auto& [key, value] : report.extra.items()) entry[key] = value;
    all_valid = all_valid && report.valid(options.strict);
    files.push_back(std::move(entry));
  }
  const nlohmann::json out = {{"valid", all_valid}, {"strict", options.strict}, {"files", std::move(files)}};
  std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
}

Runner setup_validate(CLI::App& sub) {
  auto options = std::make_shared<ValidateOptions>();
  sub.add_option("FILE", options->files, "Rulebase files (.fll, .json, .fis, .fcl)")->required();
  sub.add_flag("--strict", options->strict, "Fail on warnings too");
  sub.add_flag("--json", options->json, "Print the diagnostics as JSON on stdout (nothing on stderr)");
  sub.add_flag("--coverage", options->coverage,
               "Also analyse coverage: sampled and exact (interval) gaps, per-rule statistics, symmetry");
  std::vector<CLI::Option*> coverage_only;
  coverage_only.push_back(sub.add_option(
      "--threshold", options->coverage_options.threshold,
      "Coverage: a point is covered when some rule fires at least this strongly (default 0.1)"));
  coverage_only.push_back(sub.add_option(
      "--mirror", options->coverage_options.mirror_spec,
      "Coverage: mirror map for the symmetry check, e.g. \"course=-course,proximityRgt<->proximityLft,"
      "yawrate=-yawrate\" (default: the rulebase's properties.mirror)"));
  coverage_only.push_back(sub.add_option("--samples", options->coverage_options.samples,
                                         "Coverage: quasi-random samples, 1 to 100000000 (default 1000000)")
                              ->check(whole_number(1, kMaxCoverageSamples)));
  coverage_only.push_back(
      sub.add_option("--seed", options->coverage_options.seed,
                     "Coverage: seed of the sample sequence, a whole number >= 0 (default 1)")
          ->check(whole_number()));
  coverage_only.push_back(
      sub.add_option("--budget", options->coverage_options.box_budget,
                     "Coverage: box evaluations the exact part may spend, up to 10000000 (default 300000)")
          ->check(whole_number(0, kMaxCoverageBudget)));
  coverage_only.push_back(
      sub.add_option("--time-limit", options->coverage_options.time_limit_s,
                     "Coverage: seconds the analysis of a file may take before it ends with a partial, "
                     "marked result (default 120; 0 = no limit)"));
  coverage_only.push_back(
      sub.add_option("--max-boxes", options->coverage_options.max_boxes,
                     "Coverage: boxes listed per kind in the report (default 10; 0 = all)")
          ->check(whole_number()));
  sub.footer(
      "Exit status: 0 every file valid, 1 a file has errors (or warnings, with --strict; every coverage "
      "finding is a warning), 2 usage error.");
  return [options, coverage_only] {
    bool coverage_flags = false;
    for (const CLI::Option* option : coverage_only) coverage_flags = coverage_flags || option->count() > 0;
    if (coverage_flags && !options->coverage)
      throw UsageError{
          "--threshold, --mirror, --samples, --seed, --budget, --time-limit and --max-boxes need --coverage"};
    const double limit = options->coverage_options.time_limit_s;
    if (!(std::isfinite(limit) && limit >= 0.0 && limit <= 86400.0))
      throw UsageError{"--time-limit must be in [0, 86400] s (0: no limit), got " + number_text(limit)};
    const double threshold = options->coverage_options.threshold;
    if (!(threshold > 0.0 && threshold <= 1.0))
      throw UsageError{"--threshold must be in (0, 1], not " + std::to_string(threshold)};
    if (options->coverage_options.samples == 0) throw UsageError{"--samples must be at least 1"};
    std::vector<FileReport> reports;
    for (const std::string& file : options->files) reports.push_back(validate_file(*options, file));
    if (options->json)
      print_json(*options, reports);
    else
      print_text(*options, reports);
    for (const FileReport& report : reports)
      if (!report.valid(options->strict)) return kFailure;
    return kSuccess;
  };
}

const CommandRegistration registration{
    Command{"validate", "Check rulebases (.fll, .json, .fis) and report every error and warning", 10,
            setup_validate}};

}  // namespace
}  // namespace fuzzynav::app
