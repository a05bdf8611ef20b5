// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/coverage_output.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "apps/command.hpp"
#include "dsl/mirror.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/engine.hpp"

namespace fuzzynav::app {
namespace {

using fuzzy::Box;
using fuzzy::CoverageReport;
using fuzzy::EngineModel;
using fuzzy::MirrorMap;
using fuzzy::RuleRef;

// A number for reports: up to `digits` significant digits, no exponent for ordinary values.
std::string number(double value, int digits = 4) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string percent(double fraction) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f %%", 100.0 * fraction);
  return buffer;
}

std::string seconds(double s) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2f s", s);
  return buffer;
}

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// "course=0.1 proximityFwd=2.9 ..." for a point in model input order.
std::string point_text(const EngineModel& model, const std::vector<double>& point) {
  std::string text;
  for (std::size_t i = 0; i < point.size() && i < model.inputs.size(); ++i)
    text += (i ? " " : "") + model.inputs[i].name + "=" + number(point[i], 3);
  return text;
}

nlohmann::json point_json(const EngineModel& model, const std::vector<double>& point) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < point.size() && i < model.inputs.size(); ++i)
    out[model.inputs[i].name] = number_or_null(point[i]);
  return out;
}

// "proximityBck [0, 0.176] motion [-1.5, -0.52]": only the inputs the box restricts.
std::string box_text(const EngineModel& model, const Box& box, const Box& whole) {
  std::string text;
  for (std::size_t i = 0; i < box.ranges.size(); ++i) {
    if (box.ranges[i].lo == whole.ranges[i].lo && box.ranges[i].hi == whole.ranges[i].hi) continue;
    text += (text.empty() ? "" : " ") + model.inputs[i].name + " [" + number(box.ranges[i].lo) + ", " +
            number(box.ranges[i].hi) + "]";
  }
  return text.empty() ? "the whole input box" : text;
}

nlohmann::json box_json(const EngineModel& model, const Box& box) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < box.ranges.size(); ++i)
    out[model.inputs[i].name] = {box.ranges[i].lo, box.ranges[i].hi};
  return out;
}

const fuzzy::Rule& rule_of(const EngineModel& model, const RuleRef& ref) {
  return model.rule_blocks[ref.block].rules[ref.rule];
}

std::string rule_text(const EngineModel& model, const RuleRef& ref) {
  const fuzzy::Rule& rule = rule_of(model, ref);
  return rule.text.empty() ? dsl::format_rule(rule, model) : rule.text;
}

std::string rule_list(const EngineModel& model, const std::vector<RuleRef>& rules) {
  std::string text;
  for (const RuleRef& r : rules) text += (text.empty() ? "" : ", ") + rule_name(model, r);
  return text.empty() ? "none" : text;
}

std::size_t shown(std::size_t count, std::size_t max) { return max == 0 ? count : std::min(count, max); }

// The line and column of each rule's text in the file (best effort: the first occurrence of the
// text after the previous rule's), for warnings that point at a rule.
struct RulePositions {
  std::vector<std::vector<std::size_t>> offsets;  // [block][rule], npos when not found
};

RulePositions locate_rules(const EngineModel& model, std::string_view source) {
  RulePositions positions;
  std::size_t from = 0;
  for (const fuzzy::RuleBlock& block : model.rule_blocks) {
    positions.offsets.emplace_back();
    for (const fuzzy::Rule& rule : block.rules) {
      std::size_t at = rule.text.empty() ? std::string::npos : source.find(rule.text, from);
      positions.offsets.back().push_back(at);
      if (at != std::string::npos) from = at + rule.text.size();
    }
  }
  return positions;
}

}  // namespace

std::string rule_name(const EngineModel& model, const RuleRef& rule) {
  if (model.rule_blocks.size() == 1) return std::to_string(rule.rule + 1);
  return fuzzy::rule_label(rule);
}

namespace {

// Progress of a long analysis on stderr, when stderr is a terminal: a line redrawn in place,
// from two seconds on (a shorter analysis shows nothing). Logs and pipes get no progress lines,
// so what a script reads does not depend on how fast the machine was.
class CoverageProgressLine {
 public:
  explicit CoverageProgressLine(std::string file) : file_(std::move(file)), tty_(::isatty(2) != 0) {}
  void update(const fuzzy::CoverageProgress& p) {
    if (!tty_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (elapsed < 2.0) return;
    const int tenth = static_cast<int>(10.0 * p.fraction);
    if (!tty_ && std::string(p.phase) == phase_ && tenth == tenth_) return;
    if (tty_ && elapsed - drawn_ < 0.2) return;
    phase_ = std::string(p.phase);
    tenth_ = tenth;
    drawn_ = elapsed;
    std::fprintf(stderr, "%scoverage: %s: %s part %3.0f %% (%.0f s)%s", tty_ ? "\r" : "", file_.c_str(),
                 phase_.c_str(), 100.0 * p.fraction, elapsed, tty_ ? "\x1b[K" : "\n");
    std::fflush(stderr);
    shown_ = true;
  }
  void done() {
    if (shown_ && tty_) std::fprintf(stderr, "\r\x1b[K");
    shown_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string file_;
  bool tty_;
  Clock::time_point start_ = Clock::now();
  std::string phase_;
  int tenth_ = -1;
  double drawn_ = -1.0;
  bool shown_ = false;
};

}  // namespace

CoverageCheck check_coverage(const EngineModel& model, const std::string& file, std::string_view source,
                             const CoverageCheckOptions& options) {
  CoverageCheck check;
  const auto fail = [&](std::string message) {
    dsl::Diagnostic d;
    d.file = file;
    d.message = "coverage: " + std::move(message);
    check.diagnostics.push_back(std::move(d));
    return check;
  };
  std::string error;
  if (options.mirror_spec) {
    check.mirror = fuzzy::parse_mirror_spec(model, *options.mirror_spec, error);
    if (!check.mirror) {
      if (error.rfind("mirror: ", 0) == 0) error.erase(0, 8);
      throw UsageError{"--mirror: " + error};
    }
  } else {
    check.mirror = dsl::declared_mirror(model, error);
    if (!error.empty()) return fail(error);
  }
  fuzzy::CoverageOptions analysis;
  analysis.threshold = options.threshold;
  analysis.samples = options.samples;
  analysis.seed = options.seed;
  analysis.box_budget = options.box_budget;
  analysis.time_limit_s = options.time_limit_s;
  CoverageProgressLine progress(file);
  analysis.progress = [&progress](const fuzzy::CoverageProgress& p) { progress.update(p); };
  try {
    check.report = fuzzy::analyze_coverage(model, analysis, check.mirror ? &*check.mirror : nullptr);
  } catch (const std::invalid_argument& e) {
    progress.done();
    return fail(e.what());
  } catch (const fuzzy::CompileError& e) {
    progress.done();
    return fail(e.what());
  }
  progress.done();
  const CoverageReport& r = *check.report;
  const MirrorMap* mirror = check.mirror ? &*check.mirror : nullptr;
  check.text = coverage_text(model, r, mirror, options.max_boxes);

  // One warning per finding, at the rule's line where the rule text is found in the file.
  const RulePositions positions = locate_rules(model, source);
  const auto warn = [&](std::string message, const RuleRef* rule = nullptr) {
    dsl::Diagnostic d;
    d.file = file;
    d.severity = dsl::Severity::Warning;
    d.message = "coverage: " + std::move(message);
    if (rule && rule->block < positions.offsets.size() &&
        rule->rule < positions.offsets[rule->block].size() &&
        positions.offsets[rule->block][rule->rule] != std::string::npos) {
      const dsl::SourcePosition at = dsl::position_of(source, positions.offsets[rule->block][rule->rule]);
      d.line = at.line;
      d.column = at.column;
      d.source_line = std::string(at.line_text);
    }
    check.diagnostics.push_back(std::move(d));
  };
  const std::string t = number(r.options.threshold);
  if (!r.exact.proven) {
    std::string message;
    if (r.samples_below > 0) {
      message = "the strongest rule activation is below " + t + " on " + percent(r.sampled_fraction) +
                " of the input box (sampled); weakest " + number(r.worst.front().strongest) + " at " +
                point_text(model, r.worst.front().inputs);
    } else {
      message = "not proven that the strongest rule activation reaches " + t + " everywhere (" +
                percent(r.exact.uncovered_fraction) + " proven below, " +
                percent(r.exact.undecided_fraction) + " undecided), though no sample was below it";
    }
    warn(message);
  }
  for (const fuzzy::RuleStatistics& s : r.rule_statistics)
    if (s.dead)
      warn("rule " + rule_name(model, s.rule) + " never reaches " + t + " (dead; upper bound " +
               number(s.max_bound) + ")",
           &s.rule);
  for (const fuzzy::Overlap& o : r.overlaps) {
    std::string conflicts;
    for (const std::string& c : o.conflicts) conflicts += (conflicts.empty() ? "" : "; ") + c;
    warn("rules " + rule_name(model, o.first) + " and " + rule_name(model, o.second) + " both fire at " +
             number(o.degree, 3) + " with contradictory consequents (" + conflicts + ") at " +
             point_text(model, o.at),
         &o.second);
  }
  for (const fuzzy::Subsumption& s : r.subsumed)
    warn("rule " + rule_name(model, s.rule) + " is subsumed by rule " + rule_name(model, s.by) +
             (s.proven ? " (proven)" : " (on every sample)") + ": it never changes the outputs",
         &s.rule);
  // Unused terms are reported by the readers already (a warning of their own): not repeated.
  if (r.symmetry) {
    for (const RuleRef& rule : r.symmetry->unmirrored_rules)
      warn("symmetry: rule " + rule_name(model, rule) + " has no mirror image under " +
               dsl::describe_mirror(model, *mirror),
           &rule);
    for (const fuzzy::SymmetryResult& s : r.symmetry->outputs)
      if (s.relative > r.options.symmetry_tolerance)
        warn("symmetry: output " + model.outputs[s.output].name + " is asymmetric by " +
             number(s.asymmetry, 3) + " (" + percent(s.relative) + " of its range) at " +
             point_text(model, s.at) + ": " + number(s.value, 4) + ", mirrored " +
             number(s.mirrored_value, 4));
  }
  if (r.inconsistent_samples > 0)
    warn("internal error: " + std::to_string(r.inconsistent_samples) +
         " sampled points contradict the exact part (please report this)");
  if (r.partial) warn("partial result: " + r.partial_reason);
  return check;
}

std::string coverage_text(const EngineModel& model, const CoverageReport& r, const MirrorMap* mirror,
                          std::size_t max_boxes) {
  std::ostringstream out;
  const std::string t = number(r.options.threshold);
  out << "coverage (threshold " << t << ", strength = the strongest rule activation at a point):\n";
  if (r.partial) out << "  PARTIAL RESULT: " << r.partial_reason << "\n";
  out << "  sampled: " << r.samples << " quasi-random points (seed " << r.options.seed
      << "): " << percent(r.sampled_fraction) << " below " << t << " (" << r.samples_below << " points; "
      << seconds(r.sampled_seconds) << ")\n";
  if (!r.worst.empty()) {
    out << "    weakest points found:\n";
    for (const fuzzy::SampledPoint& p : r.worst)
      out << "      " << number(p.strongest) << " at " << point_text(model, p.inputs) << " (strongest: rule "
          << rule_name(model, r.rules[p.rule]) << ")\n";
  }
  const fuzzy::ExactCoverage& e = r.exact;
  out << "  exact: ";
  if (e.proven) {
    out << "proven: the strongest activation is >= " << t << " on the whole input box (lowest bound "
        << number(e.lowest_bound) << ")";
  } else {
    out << "not proven: " << percent(e.uncovered_fraction) << " of the box proven below " << t << " ("
        << e.uncovered.size() << (e.uncovered.size() == 1 ? " box" : " boxes") << "), "
        << percent(e.undecided_fraction) << " undecided (" << e.undecided.size()
        << (e.undecided.size() == 1 ? " box" : " boxes") << ")";
  }
  out << "; " << e.evaluations << " box evaluations" << (e.budget_exhausted ? " (budget reached)" : "")
      << " (" << seconds(r.exact_seconds) << ")\n";
  const auto list_boxes = [&](const char* title, const std::vector<Box>& boxes) {
    if (boxes.empty()) return;
    const std::size_t n = shown(boxes.size(), max_boxes);
    out << "    " << title
        << (n < boxes.size() ? " (largest " + std::to_string(n) + " of " + std::to_string(boxes.size()) + ")"
                             : "")
        << ":\n";
    for (std::size_t k = 0; k < n; ++k) out << "      " << box_text(model, boxes[k], r.box) << "\n";
  };
  list_boxes("proven below the threshold", e.uncovered);
  list_boxes("undecided", e.undecided);
  if (!e.proven)
    out << "    agreement: " << (r.inconsistent_samples == 0 ? "every" : "NOT every")
        << " sampled point below " << t
        << " lies in a box above, and none at or above it in a proven-below box (" << r.inconsistent_samples
        << " inconsistent)\n";
  else if (r.inconsistent_samples > 0)
    out << "    agreement: " << r.inconsistent_samples << " sampled points contradict the proof\n";

  out << "  rules (strongest: share of the samples where the rule fires strongest; max: largest sampled "
         "activation; bound: proven upper bound):\n";
  char line[96];
  std::snprintf(line, sizeof line, "    %5s %9s %7s %7s  %s\n", "rule", "strongest", "max", "bound", "");
  out << line;
  for (const fuzzy::RuleStatistics& s : r.rule_statistics) {
    std::snprintf(line, sizeof line, "    %5s %8.2f%% %7.3f %7.3f  ", rule_name(model, s.rule).c_str(),
                  100.0 * s.strongest_fraction, s.max_sampled, s.max_bound);
    out << line << (s.dead ? "DEAD " : "") << rule_text(model, s.rule) << "\n";
  }
  std::vector<RuleRef> dead;
  for (const fuzzy::RuleStatistics& s : r.rule_statistics)
    if (s.dead) dead.push_back(s.rule);
  out << "  dead rules (never reach " << t << "): " << rule_list(model, dead) << "\n";
  out << "  contradictory overlaps (both rules above " << number(r.options.overlap_threshold) << "):";
  if (r.overlaps.empty()) out << " none";
  out << "\n";
  for (const fuzzy::Overlap& o : r.overlaps) {
    out << "    rules " << rule_name(model, o.first) << " and " << rule_name(model, o.second) << " at "
        << number(o.degree, 3) << ":";
    for (const std::string& c : o.conflicts) out << " " << c << ";";
    out << " at " << point_text(model, o.at) << "\n";
  }
  out << "  subsumed rules:";
  if (r.subsumed.empty()) out << " none";
  for (std::size_t k = 0; k < r.subsumed.size(); ++k)
    out << (k ? "," : "") << " " << rule_name(model, r.subsumed[k].rule) << " by "
        << rule_name(model, r.subsumed[k].by) << (r.subsumed[k].proven ? " (proven)" : " (on every sample)");
  out << "\n  unused terms:";
  if (r.unused_terms.empty()) out << " none";
  for (std::size_t k = 0; k < r.unused_terms.size(); ++k)
    out << (k ? "," : "") << " " << r.unused_terms[k].name;
  out << "\n";
  if (r.symmetry && mirror) {
    const fuzzy::SymmetryReport& s = *r.symmetry;
    out << "  symmetry (mirror: " << dsl::describe_mirror(model, *mirror) << "):\n";
    out << "    rules without a mirror image: " << rule_list(model, s.unmirrored_rules) << "\n";
    out << "    terms without a mirror image:";
    if (s.unmirrored_terms.empty()) out << " none";
    for (std::size_t k = 0; k < s.unmirrored_terms.size(); ++k)
      out << (k ? "," : "") << " " << s.unmirrored_terms[k].name;
    out << "\n";
    for (const fuzzy::SymmetryResult& o : s.outputs) {
      out << "    " << model.outputs[o.output].name << ": largest asymmetry " << number(o.asymmetry, 3)
          << " (" << percent(o.relative) << " of the range) over " << s.samples << " mirrored pairs";
      if (o.relative > r.options.symmetry_tolerance && !o.at.empty())
        out << ", at " << point_text(model, o.at) << ": " << number(o.value) << ", mirrored "
            << number(o.mirrored_value);
      out << "\n";
    }
    out << "    (" << seconds(r.symmetry_seconds) << ")\n";
  } else {
    out << "  symmetry: not checked (no mirror map: declare one in the rulebase's properties or give "
           "--mirror)\n";
  }
  out << "  findings: " << r.findings() << "\n";
  return out.str();
}

nlohmann::json coverage_json(const EngineModel& model, const CoverageReport& r, const MirrorMap* mirror,
                             std::size_t max_boxes) {
  nlohmann::json out;
  out["partial"] = r.partial;
  if (r.partial) out["partial_reason"] = r.partial_reason;
  out["threshold"] = r.options.threshold;
  out["box"] = box_json(model, r.box);
  nlohmann::json worst = nlohmann::json::array();
  for (const fuzzy::SampledPoint& p : r.worst)
    worst.push_back({{"inputs", point_json(model, p.inputs)},
                     {"strongest", number_or_null(p.strongest)},
                     {"rule", rule_name(model, r.rules[p.rule])}});
  out["sampled"] = {{"samples", r.samples},     {"seed", r.options.seed},
                    {"below", r.samples_below}, {"fraction", r.sampled_fraction},
                    {"worst", worst},           {"seconds", r.sampled_seconds}};
  const auto boxes = [&](const std::vector<Box>& list) {
    nlohmann::json array = nlohmann::json::array();
    for (std::size_t k = 0; k < shown(list.size(), max_boxes); ++k) array.push_back(box_json(model, list[k]));
    return array;
  };
  const fuzzy::ExactCoverage& e = r.exact;
  out["exact"] = {{"proven", e.proven},
                  {"uncovered_fraction", e.uncovered_fraction},
                  {"undecided_fraction", e.undecided_fraction},
                  {"uncovered_boxes", e.uncovered.size()},
                  {"undecided_boxes", e.undecided.size()},
                  {"uncovered", boxes(e.uncovered)},
                  {"undecided", boxes(e.undecided)},
                  {"lowest_bound", number_or_null(e.lowest_bound)},
                  {"evaluations", e.evaluations},
                  {"budget_exhausted", e.budget_exhausted},
                  {"seconds", r.exact_seconds}};
  out["inconsistent_samples"] = r.inconsistent_samples;
  nlohmann::json rules = nlohmann::json::array();
  for (const fuzzy::RuleStatistics& s : r.rule_statistics)
    rules.push_back({{"rule", rule_name(model, s.rule)},
                     {"text", rule_text(model, s.rule)},
                     {"strongest_fraction", s.strongest_fraction},
                     {"max_sampled", number_or_null(s.max_sampled)},
                     {"max_sampled_at", point_json(model, s.max_sampled_at)},
                     {"max_bound", number_or_null(s.max_bound)},
                     {"dead", s.dead}});
  out["rules"] = rules;
  nlohmann::json overlaps = nlohmann::json::array();
  for (const fuzzy::Overlap& o : r.overlaps)
    overlaps.push_back({{"rules", {rule_name(model, o.first), rule_name(model, o.second)}},
                        {"degree", o.degree},
                        {"at", point_json(model, o.at)},
                        {"conflicts", o.conflicts}});
  out["overlaps"] = overlaps;
  nlohmann::json subsumed = nlohmann::json::array();
  for (const fuzzy::Subsumption& s : r.subsumed)
    subsumed.push_back(
        {{"rule", rule_name(model, s.rule)}, {"by", rule_name(model, s.by)}, {"proven", s.proven}});
  out["subsumed"] = subsumed;
  nlohmann::json unused = nlohmann::json::array();
  for (const fuzzy::TermRef& term : r.unused_terms) unused.push_back(term.name);
  out["unused_terms"] = unused;
  if (r.symmetry && mirror) {
    const fuzzy::SymmetryReport& s = *r.symmetry;
    nlohmann::json rules_out = nlohmann::json::array();
    for (const RuleRef& rule : s.unmirrored_rules) rules_out.push_back(rule_name(model, rule));
    nlohmann::json terms_out = nlohmann::json::array();
    for (const fuzzy::TermRef& term : s.unmirrored_terms) terms_out.push_back(term.name);
    nlohmann::json outputs = nlohmann::json::array();
    for (const fuzzy::SymmetryResult& o : s.outputs)
      outputs.push_back({{"output", model.outputs[o.output].name},
                         {"asymmetry", number_or_null(o.asymmetry)},
                         {"relative", number_or_null(o.relative)},
                         {"at", point_json(model, o.at)},
                         {"value", number_or_null(o.value)},
                         {"mirrored_value", number_or_null(o.mirrored_value)}});
    out["symmetry"] = {{"mirror", dsl::describe_mirror(model, *mirror)},
                       {"unmirrored_rules", rules_out},
                       {"unmirrored_terms", terms_out},
                       {"samples", s.samples},
                       {"outputs", outputs},
                       {"seconds", r.symmetry_seconds}};
  } else {
    out["symmetry"] = nullptr;
  }
  out["findings"] = r.findings();
  return out;
}

}  // namespace fuzzynav::app
