// SPDX-License-Identifier: GPL-3.0-or-later
// FLL text -> syntax tree (fll.cpp's grammar) -> Spec. Section structure, keys and value
// counts are checked here, with fuzzylite 6's FllImporter as the reference for what each key
// means; names and values are checked by the compile pass.
#include "dsl/detail/fll_reader.hpp"

#include <array>
#include <cctype>
#include <map>
#include <string_view>

#include "dsl/detail/config.hpp"
#include "dsl/detail/fll.hpp"
#include "dsl/detail/numbers.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {
using fll_ast::Key;
using fll_ast::SectionKind;

std::string_view key_name(Key key) {
  switch (key) {
    case Key::Description:
      return "description";
    case Key::Rule:
      return "rule";
    case Key::Range:
      return "range";
    case Key::Enabled:
      return "enabled";
    case Key::LockRange:
      return "lock-range";
    case Key::LockPrevious:
      return "lock-previous";
    case Key::LockValid:
      return "lock-valid";
    case Key::Aggregation:
      return "aggregation";
    case Key::Accumulation:
      return "accumulation";
    case Key::Conjunction:
      return "conjunction";
    case Key::Disjunction:
      return "disjunction";
    case Key::Implication:
      return "implication";
    case Key::Defuzzifier:
      return "defuzzifier";
    case Key::Activation:
      return "activation";
    case Key::Default:
      return "default";
  }
  return "?";
}

enum class Section { None, Engine, Input, Output, RuleBlock };

std::string_view section_name(Section section) {
  switch (section) {
    case Section::None:
      return "no section";
    case Section::Engine:
      return "the Engine section";
    case Section::Input:
      return "an InputVariable";
    case Section::Output:
      return "an OutputVariable";
    case Section::RuleBlock:
      return "a RuleBlock";
  }
  return "?";
}

// The keys each section accepts (fuzzylite 6 names; fuzzylite 5's are accepted with a warning).
const std::vector<std::string_view>& keys_of(Section section) {
  static const std::vector<std::string_view> engine{"description"};
  static const std::vector<std::string_view> input{"description", "enabled", "range", "lock-range", "term"};
  static const std::vector<std::string_view> output{"description", "enabled",       "range",
                                                    "lock-range",  "aggregation",   "defuzzifier",
                                                    "default",     "lock-previous", "term"};
  static const std::vector<std::string_view> rule_block{
      "description", "enabled", "conjunction", "disjunction", "implication", "activation", "rule"};
  static const std::vector<std::string_view> none{"description"};
  switch (section) {
    case Section::Engine:
      return engine;
    case Section::Input:
      return input;
    case Section::Output:
      return output;
    case Section::RuleBlock:
      return rule_block;
    default:
      return none;
  }
}

// The sections a key belongs to, for "'aggregation' belongs to an OutputVariable".
std::string owners_of(std::string_view key) {
  std::string owners;
  for (Section s : {Section::Input, Section::Output, Section::RuleBlock}) {
    const auto& keys = keys_of(s);
    if (std::find(keys.begin(), keys.end(), key) != keys.end())
      owners += std::string(owners.empty() ? "" : " or ") + std::string(section_name(s));
  }
  return owners;
}

class Reader {
 public:
  using result_type = void;
  Reader(const ErrorHandler& positions, DiagnosticList& diagnostics)
      : positions_(positions), d_(diagnostics) {}

  EngineSpec read(const fll_ast::File& file) {
    for (const fll_ast::Statement& statement : file) boost::apply_visitor(*this, statement);
    close_section();
    return std::move(spec_);
  }

  void operator()(const fll_ast::Nothing&) {}

  void operator()(const fll_ast::Directive& node) {
    const std::string& key = node.key.text;
    std::optional<LocatedText>* target = nullptr;
    if (key == "semantics")
      target = &spec_.semantics;
    else if (key == "properties")
      target = &spec_.properties;
    if (!target) {
      d_.error(at(node.key), "unknown directive '#@" + key + "'" + suggest(key, {"semantics", "properties"}) +
                                 " (fuzzynav directives: #@semantics, #@properties)");
      return;
    }
    if (*target) {
      d_.error(at(node.key),
               "duplicate directive '#@" + key + "' (first at " + line_of((*target)->where) + ")");
      return;
    }
    *target = text(node.value);
  }

  void operator()(const fll_ast::SectionHeader& node) { open_section(node.kind, text(node.name), at(node)); }

  void operator()(const fll_ast::TextProperty& node) {
    const std::string_view key = key_name(node.key);
    if (node.key == Key::Description) {
      if (section_ == Section::None || section_ == Section::Engine) {
        if (seen_section_) {
          misplaced(node, key);
          return;
        }
        set_once(spec_.description, text(node.value), key, at(node));
      } else if (variable_) {
        set_once(variable_->description, text(node.value), key, at(node));
      } else if (block_) {
        set_once(block_->description, text(node.value), key, at(node));
      }
      return;
    }
    // rule:
    if (!block_) {
      misplaced(node, key);
      return;
    }
    RuleSpec rule;
    rule.text = node.value.text;
    rule.where = at(node.value);
    if (rule.text.empty()) rule.where = at(node);
    block_->rules.push_back(std::move(rule));
  }

  void operator()(const fll_ast::TermProperty& node) {
    if (!variable_) {
      misplaced(node, "term");
      return;
    }
    TermSpec term;
    term.where = at(node.name);
    term.name = token(node.name);
    if (node.values.empty()) {
      // Declared all the same, so that rules naming it do not add errors of their own.
      d_.error(after(node.name), "term '" + node.name.text +
                                     "' needs a type and its parameters "
                                     "('term: NAME TYPE PARAMETERS...', e.g. 'term: NEAR Triangle 0 0 1')");
      term.type.where = after(node.name);
    } else {
      term.type = token(node.values[0]);
      for (std::size_t i = 1; i < node.values.size(); ++i) term.parameters.push_back(token(node.values[i]));
      if (term.type.value == "Function" && node.values.size() > 1) {
        // The formula is the rest of the line (fuzzylite joins the words with single blanks;
        // blanks mean nothing in a formula, so the source text is kept as written).
        const std::size_t begin = positions_.begin_of(node.values[1]);
        const std::size_t end = positions_.end_of(node.values.back());
        EmbeddedText formula;
        formula.where = {begin, {}};
        formula.text = std::string(d_.source().text().substr(begin, end - begin));
        term.formula = std::move(formula);
      }
    }
    variable_->terms.push_back(std::move(term));
  }

  void operator()(const fll_ast::TokensProperty& node) {
    const std::string key(key_name(node.key));
    const auto& allowed = keys_of(section_);
    const bool legacy = node.key == Key::Accumulation || node.key == Key::LockValid;
    const std::string modern = node.key == Key::Accumulation ? "aggregation" : "lock-previous";
    if (std::find(allowed.begin(), allowed.end(), legacy ? modern : key) == allowed.end()) {
      misplaced(node, key);
      return;
    }
    if (legacy)
      d_.warning(at(node), "'" + key + "' is fuzzylite 5's name for '" + modern + "' (accepted; write '" +
                               modern + "')");
    const auto& values = node.values;
    switch (node.key) {
      case Key::Range:
        if (variable_->range_given) {
          duplicate(key, at(node), variable_->range_where);
          return;
        }
        variable_->range_given = true;
        variable_->range_where = at(node);
        if (values.size() != 2) {
          d_.error(values.size() > 2 ? at(values[2]) : after(node),
                   "'range:' takes two numbers (minimum maximum), found " + std::to_string(values.size()));
          return;
        }
        variable_->range = std::make_pair(token(values[0]), token(values[1]));
        return;
      case Key::Enabled:
        if (auto value = boolean(node, key)) {
          if (variable_)
            set_once(variable_->enabled, *value, key, at(node));
          else
            set_once(block_->enabled, *value, key, at(node));
        }
        return;
      case Key::LockRange:
        if (auto value = boolean(node, key)) set_once(variable_->lock_range, *value, key, at(node));
        return;
      case Key::LockPrevious:
      case Key::LockValid:
        if (auto value = boolean(node, key))
          set_once(variable_->lock_previous, *value, "lock-previous", at(node));
        return;
      case Key::Aggregation:
      case Key::Accumulation:
        if (auto name = single(node, key, "an S-norm name (e.g. Maximum) or none"))
          set_once(variable_->aggregation, *name, "aggregation", at(node));
        return;
      case Key::Default:
        if (auto value = single(node, key, "a number, or nan"))
          set_once(variable_->default_value, *value, key, at(node));
        return;
      case Key::Conjunction:
        if (auto name = single(node, key, "a T-norm name (e.g. Minimum) or none"))
          set_once(block_->conjunction, *name, key, at(node));
        return;
      case Key::Disjunction:
        if (auto name = single(node, key, "an S-norm name (e.g. Maximum) or none"))
          set_once(block_->disjunction, *name, key, at(node));
        return;
      case Key::Implication:
        if (auto name = single(node, key, "a T-norm name (e.g. Minimum) or none"))
          set_once(block_->implication, *name, key, at(node));
        return;
      case Key::Defuzzifier: {
        if (values.empty()) {
          d_.error(after(node),
                   "'defuzzifier:' needs a value: a defuzzifier name (e.g. Centroid 100) or none");
          return;
        }
        if (values.size() > 2) {
          d_.error(at(values[2]), "'defuzzifier:' takes a name and at most one parameter, found " +
                                      std::to_string(values.size()) + " values");
          return;
        }
        if (seen_keys_.count(key)) {
          duplicate(key, at(node), seen_keys_.at(key));
          return;
        }
        seen_keys_.emplace(key, at(node));
        if (values[0].text == "none") {
          if (values.size() > 1) d_.error(at(values[1]), "'defuzzifier: none' takes no parameter");
          variable_->defuzzifier_none = true;
          return;
        }
        DefuzzifierSpec defuzzifier;
        defuzzifier.name = token(values[0]);
        if (values.size() == 2) {
          if (parse_number(values[1].text).error == NumberError::None)
            defuzzifier.resolution = token(values[1]);
          else
            defuzzifier.weighted_type = token(values[1]);
        }
        variable_->defuzzifier = std::move(defuzzifier);
        return;
      }
      case Key::Activation: {
        if (values.empty()) {
          d_.error(after(node), "'activation:' needs a value: an activation method (e.g. General) or none");
          return;
        }
        // fuzzylite 5 wrote the implication T-norm as `activation:`; fuzzylite 6 still reads it so.
        if (values.size() == 1 && fuzzy::find_name(fuzzy::tnorm_names(), values[0].text)) {
          d_.warning(at(node), "'activation: " + values[0].text +
                                   "' is fuzzylite 5's way to write 'implication: " + values[0].text +
                                   "' (accepted as such)");
          set_once(block_->implication, token(values[0]), "implication", at(node));
          return;
        }
        ActivationSpec activation;
        activation.name = token(values[0]);
        for (std::size_t i = 1; i < values.size(); ++i) activation.parameters.push_back(token(values[i]));
        set_once(block_->activation, std::move(activation), key, at(node));
        return;
      }
      default:
        return;
    }
  }

  void operator()(const fll_ast::UnknownProperty& node) {
    const std::string& key = node.key.text;
    std::vector<std::string> candidates{"Engine", "InputVariable", "OutputVariable", "RuleBlock"};
    for (std::string_view k : keys_of(section_)) candidates.emplace_back(k);
    std::string message = "unknown keyword '" + key + "'";
    const std::string near = closest_name(key, candidates);
    if (!near.empty()) {
      message += "; did you mean '" + near + "'?";
      // A misspelled section header: read what follows as that section, so that its lines do
      // not each add an error of their own.
      if (const auto kind = section_kind(near)) {
        d_.error(at(node.key), message);
        open_section(*kind, text(node.value), at(node.key));
        return;
      }
    } else {
      // A key of another section, or of another case.
      static const std::array<std::string_view, 16> kAll{
          "description", "enabled", "range",         "lock-range",  "term",        "aggregation",
          "defuzzifier", "default", "lock-previous", "conjunction", "disjunction", "implication",
          "activation",  "rule",    "lock-valid",    "accumulation"};
      std::string lowered = key;
      for (char& c : lowered) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (std::find(kAll.begin(), kAll.end(), lowered) != kAll.end() && lowered != key)
        message += "; keys are lower case: '" + lowered + "'";
      else
        message += " in " + std::string(section_name(section_)) +
                   " (expected one of: " + join(keys_of(section_)) + ", or a section header)";
    }
    d_.error(at(node.key), message);
  }

  void operator()(const fll_ast::BadLine& node) {
    const std::string& line = node.text.text;
    std::size_t word_end = 0;
    while (word_end < line.size() &&
           (std::isalnum(static_cast<unsigned char>(line[word_end])) || line[word_end] == '-' ||
            line[word_end] == '_' || line[word_end] == '.'))
      ++word_end;
    const Where where = at(node.text);
    if (word_end > 0) {
      Where after_word = where;
      after_word.offset += word_end;
      d_.error(after_word,
               "expected ':' after " + quote_token(line.substr(0, word_end)) +
                   " (FLL lines are 'key: value' or a section header such as 'InputVariable: name')");
      // `InputVariable x`: read it as the header it was meant to be.
      if (const auto kind = section_kind(line.substr(0, word_end))) {
        std::size_t name_begin = word_end;
        while (name_begin < line.size() && (line[name_begin] == ' ' || line[name_begin] == '\t'))
          ++name_begin;
        Where name_where = where;
        name_where.offset += name_begin;
        open_section(*kind, {line.substr(name_begin), name_where}, where);
      }
    } else {
      d_.error(where, "expected 'key: value' or a section header, found " + quote_token(line));
    }
  }

 private:
  static std::optional<SectionKind> section_kind(std::string_view word) {
    if (word == "Engine") return SectionKind::Engine;
    if (word == "InputVariable") return SectionKind::InputVariable;
    if (word == "OutputVariable") return SectionKind::OutputVariable;
    if (word == "RuleBlock") return SectionKind::RuleBlock;
    return std::nullopt;
  }

  void open_section(SectionKind kind, LocatedText name, const Where& header) {
    close_section();
    switch (kind) {
      case SectionKind::Engine:
        if (seen_engine_ || seen_section_) {
          d_.error(header, seen_engine_
                               ? "duplicate 'Engine:' section (first at " + line_of(engine_where_) + ")"
                               : std::string("'Engine:' must come first, before the variables and rule "
                                             "blocks"));
        }
        seen_engine_ = true;
        engine_where_ = header;
        spec_.name = std::move(name);
        section_ = Section::Engine;
        break;
      case SectionKind::InputVariable:
      case SectionKind::OutputVariable:
        variable_ = VariableSpec{};
        variable_->output = kind == SectionKind::OutputVariable;
        variable_->where = header;
        if (name.value.empty()) name.where = header;
        variable_->name = std::move(name);
        section_ = variable_->output ? Section::Output : Section::Input;
        seen_section_ = true;
        break;
      case SectionKind::RuleBlock:
        block_ = RuleBlockSpec{};
        block_->where = header;
        block_->name = std::move(name);
        section_ = Section::RuleBlock;
        seen_section_ = true;
        break;
    }
  }

  // ---- helpers ----------------------------------------------------------------------------------
  Where at(const x3::position_tagged& node) const { return {positions_.begin_of(node), {}}; }
  Where after(const x3::position_tagged& node) const { return {positions_.end_of(node), {}}; }
  LocatedText token(const fll_ast::Token& t) const { return {t.text, at(t)}; }
  LocatedText text(const fll_ast::Text& t) const { return {t.text, at(t)}; }
  std::string line_of(const Where& where) const {
    return "line " + std::to_string(d_.source().position(where.offset).line);
  }
  static std::string join(const std::vector<std::string_view>& words) {
    std::string out;
    for (std::string_view w : words) out += (out.empty() ? "" : ", ") + std::string(w);
    return out;
  }
  static std::string suggest(std::string_view name, const std::vector<std::string>& candidates) {
    const std::string near = closest_name(name, candidates);
    return near.empty() ? std::string() : "; did you mean '" + near + "'?";
  }

  void misplaced(const x3::position_tagged& node, std::string_view key) {
    const std::string owners = owners_of(key);
    if (section_ == Section::None || section_ == Section::Engine)
      d_.error(at(node),
               "'" + std::string(key) + "' outside of a section: it belongs to " + owners +
                   " (start one with 'InputVariable: NAME', 'OutputVariable: NAME' or 'RuleBlock: NAME')");
    else if (std::string(key) == "description")
      d_.error(at(node), "the engine's 'description' must come before the first section");
    else
      d_.error(at(node), "'" + std::string(key) + "' belongs to " + owners + ", not to " +
                             std::string(section_name(section_)));
  }

  void duplicate(std::string_view key, const Where& where, const Where& first) {
    d_.error(where, "duplicate '" + std::string(key) + "' in " + std::string(section_name(section_)) +
                        " (first at " + line_of(first) + "; fuzzylite would silently use the last one)");
  }

  template <typename T>
  void set_once(std::optional<T>& slot, T value, std::string_view key, const Where& where) {
    const std::string name(key);
    if (slot) {
      const auto first = seen_keys_.find(name);
      duplicate(key, where, first != seen_keys_.end() ? first->second : where);
      return;
    }
    seen_keys_.emplace(name, where);
    slot = std::move(value);
  }
  void set_once(std::optional<Located<bool>>& slot, bool value, std::string_view key, const Where& where) {
    set_once(slot, Located<bool>{value, where}, key, where);
  }

  std::optional<bool> boolean(const fll_ast::TokensProperty& node, const std::string& key) {
    if (node.values.size() != 1) {
      if (node.values.empty())
        d_.error(after(node), "'" + key + ":' needs a value: true or false");
      else
        d_.error(at(node.values[1]), "'" + key + ":' takes one value (true or false), found " +
                                         std::to_string(node.values.size()));
      return std::nullopt;
    }
    const std::string& value = node.values[0].text;
    if (value == "true") return true;
    if (value == "false") return false;
    std::string lowered = value;
    for (char& c : lowered) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::string hint;
    if (lowered == "true" || lowered == "false")
      hint = " (booleans are lower case)";
    else
      hint = suggest(value, {"true", "false"});
    d_.error(at(node.values[0]), "expected true or false, found " + quote_token(value) + hint);
    return std::nullopt;
  }

  std::optional<LocatedText> single(const fll_ast::TokensProperty& node, const std::string& key,
                                    const std::string& expected) {
    if (node.values.empty()) {
      d_.error(after(node), "'" + key + ":' needs a value: " + expected);
      return std::nullopt;
    }
    if (node.values.size() > 1) {
      d_.error(at(node.values[1]), "'" + key + ":' takes one value (" + expected + "), found " +
                                       std::to_string(node.values.size()));
      return std::nullopt;
    }
    return token(node.values[0]);
  }

  void close_section() {
    if (variable_) spec_.sections.emplace_back(std::move(*variable_));
    if (block_) spec_.sections.emplace_back(std::move(*block_));
    variable_.reset();
    block_.reset();
    seen_keys_.clear();
    section_ = Section::None;
  }

  const ErrorHandler& positions_;
  DiagnosticList& d_;
  EngineSpec spec_;
  Section section_ = Section::None;
  std::optional<VariableSpec> variable_;
  std::optional<RuleBlockSpec> block_;
  std::map<std::string, Where> seen_keys_;  // keys set in the current section
  bool seen_engine_ = false;
  bool seen_section_ = false;
  Where engine_where_;
};
}  // namespace

EngineSpec read_fll(const SourceText& source, DiagnosticList& diagnostics) {
  const std::string_view text = source.text();
  const Iterator begin = text.data(), end = text.data() + text.size();
  ErrorHandler handler(begin, end);
  fll_ast::File file;
  Iterator iterator = begin;
  try {
    x3::phrase_parse(iterator, end, x3::with<x3::error_handler_tag>(std::ref(handler))[fll_grammar()],
                     fll_parser::skipper, file);
  } catch (const x3::expectation_failure<Iterator>& failure) {
    handler.expected(failure.where(), failure.which());  // not reached: statements recover
  }
  for (const SyntaxError& error : handler.errors()) diagnostics.error({error.offset, {}}, error.message);
  return Reader(handler, diagnostics).read(file);
}

}  // namespace fuzzynav::dsl::detail
