// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/rulebase.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "common/text_file.hpp"
#include "dsl/detail/compile.hpp"
#include "dsl/detail/fll_reader.hpp"
#include "dsl/detail/json_reader.hpp"
#include "dsl/detail/rule_compile.hpp"
#include "dsl/detail/source.hpp"
#include "dsl/detail/writers.hpp"

namespace fuzzynav::dsl {

std::optional<Format> format_from_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".fll") return Format::Fll;
  if (extension == ".json") return Format::Json;
  if (extension == ".fis") return Format::Fis;
  if (extension == ".fcl") return Format::Fcl;
  return std::nullopt;
}

std::string_view extension_of(Format format) {
  switch (format) {
    case Format::Fll:
      return ".fll";
    case Format::Json:
      return ".json";
    case Format::Fis:
      return ".fis";
    case Format::Fcl:
      return ".fcl";
  }
  return "";
}

std::string_view name_of(Format format) {
  switch (format) {
    case Format::Fll:
      return "FLL";
    case Format::Json:
      return "JSON";
    case Format::Fis:
      return "FIS";
    case Format::Fcl:
      return "FCL";
  }
  return "";
}

namespace {

// The counts of rulebase.hpp (kMaxVariables, ...): a rulebase beyond them is refused before
// an engine samples its output terms (terms x resolution doubles each).
void check_limits(const fuzzy::EngineModel& model, detail::DiagnosticList& diagnostics) {
  const auto too_many = [&](const std::string& what, std::size_t count, std::size_t limit) {
    diagnostics.error({}, "the rulebase has " + std::to_string(count) + " " + what +
                              ", more than the limit of " + std::to_string(limit) + " (docs/reliability.md)");
  };
  const std::size_t variables = model.inputs.size() + model.outputs.size();
  if (variables > kMaxVariables) too_many("variables", variables, kMaxVariables);
  const auto check_terms = [&](const std::string& name, std::size_t terms) {
    if (terms > kMaxTermsPerVariable)
      too_many("terms in variable '" + name + "'", terms, kMaxTermsPerVariable);
  };
  for (const auto& in : model.inputs) check_terms(in.name, in.terms.size());
  std::size_t sampled = 0;
  for (const auto& out : model.outputs) {
    check_terms(out.name, out.terms.size());
    if (!out.defuzzifier || out.defuzzifier->kind == fuzzy::DefuzzifierKind::WeightedAverage ||
        out.defuzzifier->kind == fuzzy::DefuzzifierKind::WeightedSum)
      continue;  // only the integral defuzzifiers sample
    const int resolution = out.defuzzifier->resolution;
    if (resolution > kMaxResolution)
      diagnostics.error({}, "output '" + out.name + "': the defuzzifier's resolution " +
                                std::to_string(resolution) + " is more than the limit of " +
                                std::to_string(kMaxResolution) + " (docs/reliability.md)");
    else if (resolution > 0)
      sampled += out.terms.size() * static_cast<std::size_t>(resolution);
  }
  if (sampled > kMaxSampledValues)
    too_many("sampled membership values (terms x resolution over the outputs)", sampled, kMaxSampledValues);
  std::size_t rules = 0;
  for (const auto& block : model.rule_blocks) rules += block.rules.size();
  if (rules > kMaxRules) too_many("rules", rules, kMaxRules);
}
LoadResult failure(std::string file, std::string message) {
  Diagnostic d;
  d.file = std::move(file);
  d.message = std::move(message);
  return {std::nullopt, {std::move(d)}, {}};
}
}  // namespace

LoadResult load_rulebase(const std::filesystem::path& path) {
  const auto format = format_from_extension(path);
  if (!format)
    return failure(path.string(), "unknown rulebase format '" + path.extension().string() +
                                      "' (expected a .fll, .json, .fis or .fcl file)");
  return load_rulebase(path, *format);
}

LoadResult load_rulebase(const std::filesystem::path& path, Format format) {
  common::TextFile read = common::read_text_file(path, kMaxFileBytes, "rulebase");
  if (!read.ok()) return {std::nullopt, {std::move(*read.error)}, {}};
  LoadResult result = parse_rulebase(read.text, format, path.string());
  result.text = std::move(read.text);
  return result;
}

LoadResult parse_rulebase(std::string_view text, Format format, std::string_view file_name) {
  const std::string file(file_name);
  if (text.size() > kMaxFileBytes)
    return failure(file,
                   "file is more than " + std::to_string(kMaxFileBytes) + " bytes, the limit for a rulebase");
  bool byte_order_mark = false;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") {
    text.remove_prefix(3);  // positions are then as an editor shows them
    byte_order_mark = true;
  }
  detail::SourceText source(text, file);
  detail::DiagnosticList diagnostics(source);
  LoadResult result;
  if (detail::is_blank(text)) {
    diagnostics.error({}, text.empty() ? "empty file: expected a rulebase"
                                       : "file has only blank lines: expected a rulebase");
    result.diagnostics = diagnostics.take();
    return result;
  }
  if (byte_order_mark && format == Format::Fll)
    diagnostics.warning(
        {0, {}}, "UTF-8 byte order mark at the start of the file (ignored; fuzzylite does not accept it)");
  const std::size_t line_limit = format == Format::Json ? 0 : kMaxLineBytes;
  if (detail::check_text(source, diagnostics, line_limit)) {
    switch (format) {
      case Format::Fll: {
        const detail::EngineSpec spec = detail::read_fll(source, diagnostics);
        result.model = detail::compile(spec, diagnostics);
        break;
      }
      case Format::Json: {
        if (const auto spec = detail::read_json(source, diagnostics))
          result.model = detail::compile(*spec, diagnostics);
        break;
      }
      case Format::Fis:
        result.model = detail::read_fis(source, diagnostics);
        break;
      case Format::Fcl:
        result.model = detail::read_fcl(source, diagnostics);
        break;
    }
  }
  if (result.model && !diagnostics.has_errors()) check_limits(*result.model, diagnostics);
  if (diagnostics.has_errors()) result.model.reset();
  result.diagnostics = diagnostics.take();
  return result;
}

WriteResult write_rulebase(const fuzzy::EngineModel& model, Format format) {
  switch (format) {
    case Format::Fll:
      return detail::write_fll(model);
    case Format::Json:
      return detail::write_json(model);
    case Format::Fis:
      return detail::write_fis(model);
    case Format::Fcl:
      return detail::write_fcl(model);
  }
  return {};
}

RuleResult parse_rule(std::string_view text, const fuzzy::EngineModel& variables_so_far,
                      std::string_view file_name) {
  const detail::SourceText source(text, std::string(file_name));
  detail::DiagnosticList diagnostics(source);
  detail::CompiledRule compiled = detail::compile_rule(text, variables_so_far);
  for (const detail::RuleMessage& m : compiled.messages)
    diagnostics.add(source.diagnostic({m.offset, {}}, m.severity, m.message));
  RuleResult result;
  result.uses_and = compiled.first_and != detail::kNoOffset;
  result.uses_or = compiled.first_or != detail::kNoOffset;
  if (!diagnostics.has_errors()) result.rule = std::move(compiled.rule);
  result.diagnostics = diagnostics.take();
  return result;
}

}  // namespace fuzzynav::dsl
