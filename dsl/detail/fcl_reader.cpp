// SPDX-License-Identifier: GPL-3.0-or-later
// FCL text -> syntax tree (fcl.cpp's grammar) -> Spec -> the shared compile pass, so an FCL
// model gets the same checks and warnings as FLL, JSON and .fis (docs/rulebase-fcl.md).
//
// IEC 61131-7 as fuzzylite's FclImporter and jFuzzyLogic read it: FUNCTION_BLOCK, VAR_INPUT /
// VAR_OUTPUT declarations, FUZZIFY and DEFUZZIFY blocks (TERM, RANGE, METHOD, ACCU, DEFAULT,
// LOCK, ENABLED), RULEBLOCKs (AND, OR, ACT, ACCU, ENABLED, RULE). Terms are IEC point lists and
// singletons, fuzzylite's named terms (`Triangle 0 1 2`, `Function x^2`) and jFuzzyLogic's
// (`TRIAN 0 1 2`, `GAUSS 5 2`, ...); rules are translated word by word into the rule language
// (IEC keywords in any case, `x IS NOT a`, `NOT x IS a`, `,` between conclusions) with every
// byte mapped back to the file, so diagnostics point into the FCL text.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <map>
#include <set>

#include "dsl/detail/compile.hpp"
#include "dsl/detail/config.hpp"
#include "dsl/detail/fcl.hpp"
#include "dsl/detail/numbers.hpp"
#include "dsl/detail/rule_compile.hpp"
#include "dsl/detail/writers.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::dsl::detail {
namespace {

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// A piece of a statement's text with its source offset.
struct Piece {
  std::string text;
  std::size_t offset = 0;
};

// Blanks out comments (`//`, `#`, `(* *)`, `/* */`) inside a statement's text, keeping offsets.
std::string strip_comments(std::string text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto blank_to = [&](std::size_t end) {
      for (std::size_t k = i; k < end && k < text.size(); ++k)
        if (text[k] != '\n') text[k] = ' ';
      i = end;
    };
    if (text.compare(i, 2, "//") == 0 || text[i] == '#') {
      blank_to(text.find('\n', i) == std::string::npos ? text.size() : text.find('\n', i));
    } else if (text.compare(i, 2, "(*") == 0) {
      const std::size_t end = text.find("*)", i + 2);
      blank_to(end == std::string::npos ? text.size() : end + 2);
    } else if (text.compare(i, 2, "/*") == 0) {
      const std::size_t end = text.find("*/", i + 2);
      blank_to(end == std::string::npos ? text.size() : end + 2);
    }
  }
  return text;
}

// Splits text into words ([A-Za-z0-9_.+-]+ runs, numbers included) and the punctuation
// `( ) , | :=` `:` `..`, each with its source offset (`base` + position).
std::vector<Piece> tokens(const std::string& text, std::size_t base) {
  std::vector<Piece> out;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (text.compare(i, 2, ":=") == 0 || text.compare(i, 2, "..") == 0) {
      out.push_back({text.substr(i, 2), base + i});
      i += 2;
      continue;
    }
    if (c == '(' || c == ')' || c == ',' || c == '|' || c == ':' || c == ';') {
      out.push_back({std::string(1, c), base + i});
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end])) &&
           std::string_view("(),|:;").find(text[end]) == std::string_view::npos &&
           text.compare(end, 2, "..") != 0)
      ++end;
    if (end == i) ++end;
    out.push_back({text.substr(i, end - i), base + i});
    i = end;
  }
  return out;
}

enum class Block { None, Top, VarInput, VarOutput, Fuzzify, Defuzzify, RuleBlock, Done, Ignore };

struct PendingVariable {
  VariableSpec spec;
  bool declared = false;  // in VAR_INPUT / VAR_OUTPUT
  bool defined = false;   // a FUZZIFY / DEFUZZIFY block was read
  Where defined_at;
  std::optional<LocatedText> accu_from_block;  // ACCU given in a RULEBLOCK that concludes it
};

class FclReader {
 public:
  FclReader(const ErrorHandler& positions, DiagnosticList& diagnostics, std::string_view source)
      : positions_(positions), d_(diagnostics), source_(source) {}

  std::optional<EngineSpec> read(const fcl_ast::File& file) {
    for (const fcl_ast::Item& item : file) {
      if (const auto* s = boost::get<fcl_ast::Statement>(&item.get()))
        statement(*s);
      else if (const auto* directive = boost::get<fcl_ast::Directive>(&item.get()))
        this->directive(*directive);
      else if (const auto* bad = boost::get<fcl_ast::BadLine>(&item.get()))
        d_.error(at(*bad), "expected a statement (a keyword such as FUZZIFY, TERM, RULE), found " +
                               quote_token(bad->text));
    }
    if (!seen_function_block_) {
      d_.error({0, {}}, "not an FCL file: no FUNCTION_BLOCK");
      return std::nullopt;
    }
    if (block_ != Block::Top && block_ != Block::Done && block_ != Block::None && block_ != Block::Ignore)
      d_.error(block_where_,
               "the " + block_name_ + " block is not closed (expected " + closing(block_) + ")");
    finish_variables();
    return std::move(spec_);
  }

 private:
  // ---- statements -------------------------------------------------------------------------------
  void statement(const fcl_ast::Statement& s) {
    const std::string key = upper(s.keyword.text);
    const Where where = at(s.keyword);
    if (block_ == Block::Done) {
      if (key == "FUNCTION_BLOCK")
        d_.warning(where,
                   "a second FUNCTION_BLOCK is not read: the first function block of a file is the "
                   "rulebase (as fuzzylite reads it)");
      else
        d_.error(where, "'" + s.keyword.text + "' after END_FUNCTION_BLOCK");
      block_ = Block::Ignore;
      return;
    }
    if (block_ == Block::Ignore) return;
    if (key == "FUNCTION_BLOCK") {
      if (seen_function_block_) {
        d_.error(where, "FUNCTION_BLOCK inside a function block");
        return;
      }
      seen_function_block_ = true;
      spec_.name = {strip_comments(s.rest.text), s.rest.text.empty() ? where : at(s.rest)};
      trim(spec_.name.value);
      block_ = Block::Top;
      return;
    }
    if (!seen_function_block_) {
      d_.error(where, "expected FUNCTION_BLOCK before '" + s.keyword.text + "'");
      seen_function_block_ = true;  // report once, then read the rest as if it were there
      block_ = Block::Top;
    }
    switch (block_) {
      case Block::Top:
        top(s, key, where);
        return;
      case Block::VarInput:
      case Block::VarOutput:
        declaration(s, key, where);
        return;
      case Block::Fuzzify:
      case Block::Defuzzify:
        variable_statement(s, key, where);
        return;
      case Block::RuleBlock:
        rule_block_statement(s, key, where);
        return;
      default:
        return;
    }
  }

  void top(const fcl_ast::Statement& s, const std::string& key, const Where& where) {
    if (key == "END_FUNCTION_BLOCK") {
      block_ = Block::Done;
      return;
    }
    if (key == "VAR_INPUT" || key == "VAR_OUTPUT") {
      open(key == "VAR_INPUT" ? Block::VarInput : Block::VarOutput, key, where);
      no_rest(s);
      return;
    }
    if (key == "FUZZIFY" || key == "DEFUZZIFY") {
      const bool output = key == "DEFUZZIFY";
      const std::string name = clean(s.rest.text);
      open(output ? Block::Defuzzify : Block::Fuzzify, key, where);
      current_ = nullptr;
      if (name.empty()) {
        d_.error(after(s.keyword),
                 key + " needs the name of " + (output ? "an output" : "an input") + " variable");
        return;
      }
      auto& variables = output ? outputs_ : inputs_;
      auto& others = output ? inputs_ : outputs_;
      const auto it = std::find_if(variables.begin(), variables.end(),
                                   [&](const PendingVariable& v) { return v.spec.name.value == name; });
      if (it == variables.end()) {
        const bool other = std::any_of(others.begin(), others.end(),
                                       [&](const PendingVariable& v) { return v.spec.name.value == name; });
        d_.error(at(s.rest), other
                                 ? "'" + name + "' is declared in " + (output ? "VAR_INPUT" : "VAR_OUTPUT") +
                                       ": " + key + " is for " + (output ? "outputs" : "inputs")
                                 : "'" + name + "' is not declared in " +
                                       std::string(output ? "VAR_OUTPUT" : "VAR_INPUT") +
                                       suggest_variable(name, variables));
        return;
      }
      if (it->defined) {
        d_.error(at(s.rest), "a second " + key + " block for '" + name + "' (the first is at " +
                                 place_of(it->defined_at, d_.source()) + ")");
        return;
      }
      it->defined = true;
      it->defined_at = where;
      it->spec.where = where;
      current_ = &*it;
      return;
    }
    if (key == "RULEBLOCK") {
      open(Block::RuleBlock, key, where);
      RuleBlockSpec block;
      block.where = where;
      block.name = {clean(s.rest.text), s.rest.text.empty() ? where : at(s.rest)};
      // fuzzylite's FclImporter gives every rule block General activation (//@activation
      // replaces it).
      ActivationSpec general;
      general.name = {"General", where};
      block.activation = std::move(general);
      blocks_.push_back(std::move(block));
      block_uses_.emplace_back();
      return;
    }
    if (key.rfind("END_", 0) == 0)
      d_.error(where, "'" + s.keyword.text + "' without an open block");
    else
      d_.error(where,
               "unknown statement '" + s.keyword.text + "' in the function block" +
                   suggest(key, {"VAR_INPUT", "VAR_OUTPUT", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK",
                                 "END_FUNCTION_BLOCK"}) +
                   " (FUNCTION_BLOCK holds VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY and RULEBLOCK blocks)");
  }

  // `name : REAL` in VAR_INPUT / VAR_OUTPUT.
  void declaration(const fcl_ast::Statement& s, const std::string& key, const Where& where) {
    if (key == "END_VAR") {
      block_ = Block::Top;
      no_rest(s);
      return;
    }
    const bool output = block_ == Block::VarOutput;
    auto& declared = output ? outputs_ : inputs_;
    if (key == "RANGE" && !declared.empty()) {
      // `x : REAL; RANGE := (0 .. 10);` (jFuzzyLogic): the range of the variable just declared.
      range(where, tokens(strip_comments(s.rest.text), at(s.rest).offset), declared.back().spec);
      return;
    }
    const auto parts = tokens(strip_comments(s.rest.text), at(s.rest).offset);
    if (parts.empty() || parts[0].text != ":" || parts.size() < 2) {
      d_.error(where, "expected a declaration 'NAME : REAL' in " +
                          std::string(output ? "VAR_OUTPUT" : "VAR_INPUT") + " (or END_VAR)");
      return;
    }
    if (upper(parts[1].text) != "REAL")
      d_.warning({parts[1].offset, {}}, "variable '" + s.keyword.text + "' has type '" + parts[1].text +
                                            "': fuzzy variables are REAL (read as REAL)");
    for (const auto* list : {&inputs_, &outputs_})
      for (const PendingVariable& v : *list)
        if (v.spec.name.value == s.keyword.text) {
          d_.error(where, "duplicate variable name '" + s.keyword.text + "' (first declared at " +
                              place_of(v.spec.name.where, d_.source()) + ")");
          return;
        }
    PendingVariable v;
    v.declared = true;
    v.spec.output = output;
    v.spec.where = where;
    v.spec.name = {s.keyword.text, where};
    (output ? outputs_ : inputs_).push_back(std::move(v));
  }

  void variable_statement(const fcl_ast::Statement& s, const std::string& key, const Where& where) {
    const bool output = block_ == Block::Defuzzify;
    const std::string end = output ? "END_DEFUZZIFY" : "END_FUZZIFY";
    if (key == end) {
      block_ = Block::Top;
      current_ = nullptr;
      return;
    }
    if (!current_) return;  // the block's header was reported
    VariableSpec& v = current_->spec;
    const std::string text = strip_comments(s.rest.text);
    const std::size_t base = at(s.rest).offset;
    const auto parts = tokens(text, base);
    if (key == "TERM") {
      term(s, text, base, parts, v);
    } else if (key == "RANGE") {
      range(where, parts, v);
    } else if (key == "ENABLED") {
      if (const auto value = flag(where, parts, "ENABLED")) v.enabled = Located<bool>{*value, where};
    } else if (output && key == "METHOD") {
      method(where, parts, v);
    } else if (output && key == "ACCU") {
      if (const auto name = setting(where, parts, "ACCU"))
        v.aggregation = snorm(*name);
      else
        v.aggregation_reported = true;
    } else if (output && key == "DEFAULT") {
      default_value(where, parts, v);
    } else if (output && key == "LOCK") {
      locks(where, parts, v);
    } else {
      const std::vector<std::string> known =
          output
              ? std::vector<std::string>{"TERM", "RANGE", "METHOD", "ACCU", "DEFAULT", "LOCK", "ENABLED", end}
              : std::vector<std::string>{"TERM", "RANGE", "ENABLED", end};
      std::string what =
          "unknown statement '" + s.keyword.text + "' in " + (output ? "DEFUZZIFY" : "FUZZIFY");
      if (!output && (key == "METHOD" || key == "ACCU" || key == "DEFAULT" || key == "LOCK"))
        what = key + " belongs to a DEFUZZIFY block (an output), not to FUZZIFY";
      d_.error(where, what + suggest(key, known));
    }
  }

  void rule_block_statement(const fcl_ast::Statement& s, const std::string& key, const Where& where) {
    if (key == "END_RULEBLOCK") {
      block_ = Block::Top;
      return;
    }
    RuleBlockSpec& block = blocks_.back();
    BlockUse& use = block_uses_.back();
    const std::string text = strip_comments(s.rest.text);
    const std::size_t base = at(s.rest).offset;
    if (key == "RULE") {
      rule(s, text, base, block, use);
      return;
    }
    const auto parts = tokens(text, base);
    if (key == "AND" || key == "ACT") {
      if (const auto name = setting(where, parts, key)) {
        const LocatedText norm = tnorm(*name);
        (key == "AND" ? block.conjunction : block.implication) = norm;
      }
    } else if (key == "OR") {
      if (const auto name = setting(where, parts, key)) block.disjunction = snorm(*name);
    } else if (key == "ACCU") {
      // IEC 61131-7 and jFuzzyLogic put ACCU in the rule block: it aggregates the outputs
      // the block concludes (fuzzylite puts it in DEFUZZIFY).
      if (const auto name = setting(where, parts, key)) use.accu = snorm(*name);
    } else if (key == "ENABLED") {
      if (const auto value = flag(where, parts, "ENABLED")) block.enabled = Located<bool>{*value, where};
    } else {
      d_.error(where, "unknown statement '" + s.keyword.text + "' in RULEBLOCK" +
                          suggest(key, {"AND", "OR", "ACT", "ACCU", "ENABLED", "RULE", "END_RULEBLOCK"}));
    }
  }

  // ---- directives --------------------------------------------------------------------------------
  void directive(const fcl_ast::Directive& d) {
    const std::string& key = d.key.text;
    const LocatedText value{d.value.text, at(d.value)};
    if (key == "semantics") {
      spec_.semantics = value;
    } else if (key == "properties") {
      spec_.properties = value;
    } else if (key == "description") {
      if (block_ == Block::RuleBlock && !blocks_.empty())
        blocks_.back().description = value;
      else if (current_ && (block_ == Block::Fuzzify || block_ == Block::Defuzzify))
        current_->spec.description = value;
      else
        spec_.description = value;
    } else if (key == "resolution" || key == "weighted") {
      if (block_ != Block::Defuzzify || !current_) {
        d_.error(at(d.key), "//@" + key + " belongs in a DEFUZZIFY block");
        return;
      }
      pending_defuzzifier_[current_][key] = value;
    } else if (key == "lock-range") {
      if (block_ != Block::Fuzzify || !current_) {
        d_.error(at(d.key), "//@lock-range belongs in a FUZZIFY block (outputs have LOCK : RANGE)");
        return;
      }
      if (value.value == "true" || value.value == "false")
        current_->spec.lock_range = Located<bool>{value.value == "true", value.where};
      else
        d_.error(value.where, "//@lock-range takes true or false");
    } else if (key == "activation") {
      if (block_ != Block::RuleBlock) {
        d_.error(at(d.key), "//@activation belongs in a RULEBLOCK");
        return;
      }
      ActivationSpec a;
      const auto parts = tokens(value.value, value.where.offset);
      if (parts.empty()) {
        d_.error(value.where, "//@activation needs a method, e.g. //@activation: Highest 2");
        return;
      }
      a.name = {parts[0].text, {parts[0].offset, {}}};
      for (std::size_t i = 1; i < parts.size(); ++i)
        a.parameters.push_back({parts[i].text, {parts[i].offset, {}}});
      blocks_.back().activation = std::move(a);
    } else {
      d_.error(at(d.key), "unknown directive //@" + key +
                              suggest(key, {"semantics", "properties", "description", "resolution",
                                            "weighted", "lock-range", "activation"}));
    }
  }

  // ---- terms --------------------------------------------------------------------------------------
  // `TERM name := value`: a point list `(x, y) ...`, a number (a singleton), fuzzylite's
  // `Type parameters...` (`Function formula`) or jFuzzyLogic's `TRIAN a b c`, ...
  void term(const fcl_ast::Statement& s, const std::string& text, std::size_t base,
            const std::vector<Piece>& parts, VariableSpec& v) {
    TermSpec t;
    t.where = at(s.keyword);
    t.height_in_parameters = true;  // fuzzylite's `Triangle 0 1 2 0.5`
    if (parts.size() < 2 || parts[1].text != ":=") {
      d_.error(parts.empty() ? after(s.keyword) : Where{parts.empty() ? 0 : parts[0].offset, {}},
               "expected 'TERM NAME := VALUE' (a point list, a number or a term type and its parameters)");
      return;
    }
    t.name = {parts[0].text, {parts[0].offset, {}}};
    t.where = t.name.where;
    if (parts.size() == 2) {
      d_.error({parts[1].offset + 2, {}}, "term '" + parts[0].text + "' needs a value after ':='");
      t.type.where = {parts[1].offset, {}};
      t.reported = true;
      v.terms.push_back(std::move(t));
      return;
    }
    const Piece& first = parts[2];
    if (first.text == "(") {
      point_list(parts, t);
    } else if (parse_number(first.text).error == NumberError::None) {
      t.type = {"Constant", {first.offset, {}}};
      for (std::size_t i = 2; i < parts.size(); ++i)
        t.parameters.push_back({parts[i].text, {parts[i].offset, {}}});
    } else {
      named_term(text, base, parts, t);
    }
    v.terms.push_back(std::move(t));
  }

  void point_list(const std::vector<Piece>& parts, TermSpec& t) {
    t.type = {"Discrete", {parts[2].offset, {}}};
    t.height_in_parameters = false;
    std::size_t i = 2;
    while (i < parts.size()) {
      // ( x , y )  -- the comma may be left out, as some files do
      if (parts[i].text != "(") {
        d_.error({parts[i].offset, {}},
                 "expected '(' of a point '(x, y)', found " + quote_token(parts[i].text));
        t.reported = true;
        return;
      }
      std::vector<const Piece*> numbers;
      ++i;
      while (i < parts.size() && parts[i].text != ")") {
        if (parts[i].text != ",") numbers.push_back(&parts[i]);
        ++i;
      }
      if (i == parts.size()) {
        d_.error({parts.back().offset, {}}, "a point '(x, y)' is not closed with ')'");
        t.reported = true;
        return;
      }
      if (numbers.size() != 2) {
        d_.error({parts[i].offset, {}},
                 "a point is '(x, y)': two numbers, found " + std::to_string(numbers.size()));
        t.reported = true;
        return;
      }
      for (const Piece* n : numbers) t.parameters.push_back({n->text, {n->offset, {}}});
      ++i;
    }
  }

  // jFuzzyLogic's membership functions that are fuzzylite's terms: name, fuzzylite type, and
  // the jFuzzyLogic parameter that is each fuzzylite parameter (its MembershipFunction classes).
  struct JflTerm {
    std::string_view jfl, fll;
    std::vector<std::size_t> order;
  };
  static const std::vector<JflTerm>& jfl_terms() {
    static const std::vector<JflTerm> terms{
        {"TRIAN", "Triangle", {0, 1, 2}}, {"TRAPE", "Trapezoid", {0, 1, 2, 3}},
        {"GAUSS", "Gaussian", {0, 1}},    {"GBELL", "Bell", {2, 0, 1}},  // GBELL a b mean
        {"SIGM", "Sigmoid", {1, 0}},                                     // SIGM gain center
        {"SINGLETON", "Constant", {0}},
    };
    return terms;
  }

  void named_term(const std::string& text, std::size_t base, const std::vector<Piece>& parts, TermSpec& t) {
    const Piece& type = parts[2];
    t.type = {type.text, {type.offset, {}}};
    if (type.text == "Function") {
      // The formula: the rest of the statement after the word, as written.
      EmbeddedText formula;
      const std::size_t begin = type.offset - base + type.text.size();
      std::string rest = text.substr(std::min(begin, text.size()));
      std::size_t skip = 0;
      while (skip < rest.size() && std::isspace(static_cast<unsigned char>(rest[skip]))) ++skip;
      formula.text = rest.substr(skip);
      while (!formula.text.empty() && std::isspace(static_cast<unsigned char>(formula.text.back())))
        formula.text.pop_back();
      formula.where = {base + begin + skip, {}};
      t.formula = std::move(formula);
      return;
    }
    // fuzzylite's term types (exact case, as fuzzylite's factory names them) come first.
    const auto fll_types = fuzzy::term_type_names();
    const bool fuzzylite_type = std::find(fll_types.begin(), fll_types.end(), type.text) != fll_types.end();
    const std::string key = fuzzylite_type ? std::string() : upper(type.text);
    for (const JflTerm& jfl : jfl_terms()) {
      if (key != jfl.jfl) continue;
      const std::size_t given = parts.size() - 3;
      if (given != jfl.order.size()) {
        d_.error({type.offset, {}}, "jFuzzyLogic's " + type.text + " takes " +
                                        std::to_string(jfl.order.size()) + " parameters, found " +
                                        std::to_string(given));
        t.reported = true;
        return;
      }
      t.type = {std::string(jfl.fll), {type.offset, {}}};
      t.height_in_parameters = false;
      for (std::size_t k : jfl.order) t.parameters.push_back({parts[3 + k].text, {parts[3 + k].offset, {}}});
      return;
    }
    static const std::set<std::string> unmapped{
        "GAUSS2", "DSIGM", "COSINE", "FUNCTION", "PIECE_WISE_LINEAR", "TRAPETZOIDAL", "FREEFORM"};
    if (unmapped.count(key)) {
      d_.error({type.offset, {}}, "jFuzzyLogic's " + type.text +
                                      " membership function does not map onto fuzzylite's terms (use a point "
                                      "list, TRIAN, TRAPE, GAUSS, GBELL, SIGM, or a fuzzylite term type)");
      t.reported = true;
      return;
    }
    for (std::size_t i = 3; i < parts.size(); ++i) {
      if (parts[i].text == "(" || parts[i].text == ")" || parts[i].text == ",")
        continue;  // as fuzzylite skips them
      t.parameters.push_back({parts[i].text, {parts[i].offset, {}}});
    }
  }

  // ---- settings -----------------------------------------------------------------------------------
  // `KEY : value` -> value (the word after ':').
  std::optional<LocatedText> setting(const Where& where, const std::vector<Piece>& parts,
                                     const std::string& key) {
    if (parts.size() != 2 || parts[0].text != ":") {
      d_.error(where, "expected '" + key + " : VALUE'");
      return std::nullopt;
    }
    return LocatedText{parts[1].text, {parts[1].offset, {}}};
  }

  std::optional<bool> flag(const Where& where, const std::vector<Piece>& parts, const std::string& key) {
    const auto value = setting(where, parts, key);
    if (!value) return std::nullopt;
    const std::string v = upper(value->value);
    if (v == "TRUE") return true;
    if (v == "FALSE") return false;
    d_.error(value->where, key + " takes TRUE or FALSE, found " + quote_token(value->value));
    return std::nullopt;
  }

  // IEC's (and fuzzylite's, jFuzzyLogic's) names of the norms -> fuzzylite's; a fuzzylite class
  // name passes through (fuzzylite's FclImporter accepts it too); NONE is none.
  static LocatedText tnorm(const LocatedText& name) {
    static const std::map<std::string, std::string> names{{"MIN", "Minimum"},
                                                          {"PROD", "AlgebraicProduct"},
                                                          {"BDIF", "BoundedDifference"},
                                                          {"DPROD", "DrasticProduct"},
                                                          {"DMIN", "DrasticProduct"},
                                                          {"EPROD", "EinsteinProduct"},
                                                          {"HPROD", "HamacherProduct"},
                                                          {"NMIN", "NilpotentMinimum"},
                                                          {"NIPMIN", "NilpotentMinimum"},
                                                          {"NONE", "none"}};
    const auto it = names.find(upper(name.value));
    return it == names.end() ? name : LocatedText{it->second, name.where};
  }
  static LocatedText snorm(const LocatedText& name) {
    static const std::map<std::string, std::string> names{
        {"MAX", "Maximum"},      {"ASUM", "AlgebraicSum"},  {"PROBOR", "AlgebraicSum"},
        {"BSUM", "BoundedSum"},  {"NSUM", "NormalizedSum"}, {"DSUM", "DrasticSum"},
        {"ESUM", "EinsteinSum"}, {"HSUM", "HamacherSum"},   {"NMAX", "NilpotentMaximum"},
        {"SUM", "UnboundedSum"}, {"NONE", "none"}};
    const auto it = names.find(upper(name.value));
    return it == names.end() ? name : LocatedText{it->second, name.where};
  }

  // METHOD : COG | COGS | COGSS | COA | LM | RM | MM (or a fuzzylite class name, or NONE).
  void method(const Where& where, const std::vector<Piece>& parts, VariableSpec& v) {
    const auto name = setting(where, parts, "METHOD");
    if (!name) {
      v.defuzzifier_reported = true;
      return;
    }
    static const std::map<std::string, std::string> names{
        {"COG", "Centroid"},        {"COA", "Bisector"},     {"LM", "SmallestOfMaximum"},
        {"RM", "LargestOfMaximum"}, {"MM", "MeanOfMaximum"}, {"COGS", "WeightedAverage"},
        {"COGSS", "WeightedSum"}};
    const std::string key = upper(name->value);
    if (key == "NONE") {
      v.defuzzifier_none = true;
      return;
    }
    if (key == "COGF") {
      d_.error(name->where,
               "jFuzzyLogic's COGF (centre of gravity of its FUNCTION terms) does not map onto "
               "fuzzylite's defuzzifiers (COG, COGS, COGSS, COA, LM, RM, MM)");
      v.defuzzifier_reported = true;
      return;
    }
    const auto it = names.find(key);
    DefuzzifierSpec d;
    d.name = it == names.end() ? *name : LocatedText{it->second, name->where};
    v.defuzzifier = std::move(d);
  }

  // DEFAULT := value [| NC]  (NC: "no change", keep the previous value: fuzzylite's lock-previous).
  void default_value(const Where& where, const std::vector<Piece>& parts, VariableSpec& v) {
    std::size_t i = 0;
    if (i < parts.size() && (parts[i].text == ":=" || parts[i].text == "=")) ++i;  // jFuzzyLogic writes '='
    if (i != 1 || i >= parts.size()) {
      d_.error(where, "expected 'DEFAULT := VALUE' (a number or nan, optionally '| NC')");
      return;
    }
    if (upper(parts[i].text) == "NC" && i + 1 == parts.size()) {
      // `DEFAULT := NC` (jFuzzyLogic): no default value, keep the previous one.
      v.default_value = LocatedText{"nan", {parts[i].offset, {}}};
      v.lock_previous = Located<bool>{true, {parts[i].offset, {}}};
      return;
    }
    v.default_value = LocatedText{parts[i].text, {parts[i].offset, {}}};
    ++i;
    if (i < parts.size()) {
      if (parts[i].text == "|" && i + 1 < parts.size() && upper(parts[i + 1].text) == "NC" &&
          i + 2 == parts.size()) {
        v.lock_previous = Located<bool>{true, {parts[i + 1].offset, {}}};
      } else {
        const Piece& wrong = parts[i].text == "|" && i + 1 < parts.size() ? parts[i + 1] : parts[i];
        d_.error({wrong.offset, {}},
                 "expected '| NC' or the end of DEFAULT, found " + quote_token(wrong.text));
      }
    }
  }

  // LOCK : PREVIOUS | RANGE (either or both).
  void locks(const Where& where, const std::vector<Piece>& parts, VariableSpec& v) {
    if (parts.size() < 2 || parts[0].text != ":") {
      d_.error(where, "expected 'LOCK : PREVIOUS', 'LOCK : RANGE' or 'LOCK : PREVIOUS | RANGE'");
      return;
    }
    bool previous = false, range = false;
    for (std::size_t i = 1; i < parts.size(); ++i) {
      const std::string word = upper(parts[i].text);
      if (word == "|") continue;
      if (word == "PREVIOUS")
        previous = true;
      else if (word == "RANGE")
        range = true;
      else {
        d_.error({parts[i].offset, {}},
                 "LOCK takes PREVIOUS and/or RANGE, found " + quote_token(parts[i].text));
        return;
      }
    }
    v.lock_previous = Located<bool>{previous, where};
    v.lock_range = Located<bool>{range, where};
  }

  // RANGE := (min .. max)
  void range(const Where& where, const std::vector<Piece>& parts, VariableSpec& v) {
    v.range_given = true;
    v.range_where = where;
    std::vector<const Piece*> numbers;
    bool dots = false;
    for (std::size_t i = 1; i < parts.size(); ++i) {
      if (parts[i].text == "(" || parts[i].text == ")") continue;
      if (parts[i].text == "..") {
        dots = true;
        continue;
      }
      numbers.push_back(&parts[i]);
    }
    if (parts.empty() || parts[0].text != ":=" || !dots || numbers.size() != 2) {
      d_.error(where, "expected 'RANGE := (MIN .. MAX)'");
      return;
    }
    v.range = std::make_pair(LocatedText{numbers[0]->text, {numbers[0]->offset, {}}},
                             LocatedText{numbers[1]->text, {numbers[1]->offset, {}}});
  }

  // ---- rules --------------------------------------------------------------------------------------
  struct BlockUse {
    std::optional<LocatedText> accu;
    bool uses_or = false, uses_and = false;
    std::set<std::string> concluded;
    Where first_or, first_and;
  };

  // `RULE n : IF ... THEN ... [WITH w]`, translated into the rule language with every byte
  // of the translation mapped to where it came from.
  void rule(const fcl_ast::Statement& s, const std::string& text, std::size_t base, RuleBlockSpec& block,
            BlockUse& use) {
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos) {
      d_.error(at(s.keyword), "expected 'RULE NUMBER : IF ... THEN ...'");
      return;
    }
    const std::string body = text.substr(colon + 1);
    const std::size_t body_base = base + colon + 1;
    std::vector<Piece> words;
    for (std::size_t i = 0; i < body.size();) {
      const char c = body[i];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      if (c == '(' || c == ')' || c == ',') {
        words.push_back({std::string(1, c), body_base + i});
        ++i;
        continue;
      }
      std::size_t end = i;
      while (end < body.size() && !std::isspace(static_cast<unsigned char>(body[end])) && body[end] != '(' &&
             body[end] != ')' && body[end] != ',')
        ++end;
      words.push_back({body.substr(i, end - i), body_base + i});
      i = end;
    }
    RuleSpec rule;
    rule.where = {body_base, {}};
    std::string& out = rule.text;
    std::vector<std::size_t>& offsets = rule.offsets;
    const auto emit = [&](const std::string& word, std::size_t offset) {
      // Blanks between words, none inside parentheses: "(a is b)" as the rule language writes it.
      if (!out.empty() && out.back() != '(' && word != ")") {
        out += ' ';
        offsets.push_back(offset);
      }
      for (std::size_t k = 0; k < word.size(); ++k) {
        out += word[k];
        offsets.push_back(offset + std::min(k, word.size() - 1));
      }
    };
    static const std::set<std::string> keywords{"IF", "THEN", "IS", "AND", "OR", "WITH", "NOT"};
    bool consequent = false;
    for (std::size_t i = 0; i < words.size(); ++i) {
      const Piece& w = words[i];
      const std::string key = upper(w.text);
      if (key == "THEN") consequent = true;
      if (key == "NOT" && i + 2 < words.size() && upper(words[i + 2].text) == "IS" &&
          words[i + 1].text != "(") {
        // IEC's `NOT x IS a` is `x IS NOT a`.
        emit(words[i + 1].text, words[i + 1].offset);
        emit("is", words[i + 2].offset);
        emit("not", w.offset);
        i += 2;
        continue;
      }
      if (key == "NOT" && i + 1 < words.size() && words[i + 1].text == "(") {
        d_.error({w.offset, {}},
                 "NOT before a parenthesized condition does not map onto fuzzylite's rules "
                 "(hedges apply to one proposition: write 'x IS NOT a')");
        return;
      }
      if (w.text == "," && consequent) {
        emit("and", w.offset);  // IEC: conclusions separated by commas
        continue;
      }
      if (keywords.count(key)) {
        if (key == "OR" && !consequent && !use.uses_or) {
          use.uses_or = true;
          use.first_or = {w.offset, {}};
        }
        if (key == "AND" && !consequent && !use.uses_and) {
          use.uses_and = true;
          use.first_and = {w.offset, {}};
        }
        std::string lower = w.text;
        for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        emit(lower, w.offset);
        continue;
      }
      if (const auto hedge = fuzzy::find_name(fuzzy::hedge_names(), lower_copy(w.text))) {
        emit(std::string(fuzzy::name_of(*hedge)), w.offset);
        continue;
      }
      if (consequent && i > 0 && upper(words[i - 1].text) == "THEN") use.concluded.insert(w.text);
      if (consequent && i > 0 && (upper(words[i - 1].text) == "AND" || words[i - 1].text == ","))
        use.concluded.insert(w.text);
      emit(w.text, w.offset);
    }
    offsets.push_back(out.empty() ? body_base : offsets.back() + 1);
    if (out.empty()) {
      d_.error(at(s.keyword), "empty rule: expected 'RULE NUMBER : IF ... THEN ...'");
      return;
    }
    block.rules.push_back(std::move(rule));
  }

  static std::string lower_copy(std::string text) {
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return text;
  }

  // ---- the variables, once the file is read ------------------------------------------------------
  void finish_variables() {
    // ACCU of a rule block: the outputs it concludes (unless their DEFUZZIFY has its own).
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      BlockUse& use = block_uses_[b];
      RuleBlockSpec& block = blocks_[b];
      // IEC 61131-7: OR is the dual of AND (and AND of OR) when only one is given.
      if (use.uses_or && !block.disjunction && block.conjunction) {
        const std::string dual = dual_of(block.conjunction->value, true);
        if (!dual.empty()) {
          d_.warning(use.first_or, "this rule uses OR but the rule block sets only AND : the dual S-norm " +
                                       dual +
                                       " is used (IEC 61131-7's De Morgan pairs; fuzzylite would fail)");
          block.disjunction = LocatedText{dual, use.first_or};
        }
      }
      if (use.uses_and && !block.conjunction && block.disjunction) {
        const std::string dual = dual_of(block.disjunction->value, false);
        if (!dual.empty()) {
          d_.warning(use.first_and, "this rule uses AND but the rule block sets only OR : the dual T-norm " +
                                        dual +
                                        " is used (IEC 61131-7's De Morgan pairs; fuzzylite would fail)");
          block.conjunction = LocatedText{dual, use.first_and};
        }
      }
      // jFuzzyLogic's RuleBlock activates with MIN when ACT is not given; an integral output
      // needs an implication (fuzzylite would fail): MIN, with a warning.
      if (!block.implication) {
        for (const PendingVariable& out : outputs_)
          if (use.concluded.count(out.spec.name.value) && integral(out.spec)) {
            d_.warning(block.where, "the rule block has no ACT but concludes '" + out.spec.name.value +
                                        "' (an integral METHOD): MIN is used, as jFuzzyLogic does");
            block.implication = LocatedText{"Minimum", block.where};
            break;
          }
      }
      if (!use.accu) continue;
      for (PendingVariable& out : outputs_) {
        if (!use.concluded.count(out.spec.name.value)) continue;
        if (!out.spec.aggregation) {
          out.spec.aggregation = use.accu;
          out.accu_from_block = use.accu;
        } else if (out.spec.aggregation->value != use.accu->value) {
          d_.error(use.accu->where, "ACCU " + use.accu->value + " of this rule block differs from the " +
                                        out.spec.aggregation->value + " that '" + out.spec.name.value +
                                        "' already has (fuzzylite's model has one aggregation per output)");
        }
      }
    }
    for (PendingVariable& out : outputs_)
      if (integral(out.spec) && !out.spec.aggregation && !out.spec.aggregation_reported) {
        d_.warning(out.spec.where,
                   "output '" + out.spec.name.value +
                       "' has an integral METHOD but no ACCU (in its DEFUZZIFY or a RULEBLOCK): MAX "
                       "is used, IEC 61131-7's usual choice (fuzzylite would fail)");
        out.spec.aggregation = LocatedText{"Maximum", out.spec.where};
      }
    for (auto* list : {&inputs_, &outputs_})
      for (PendingVariable& v : *list) {
        if (!v.defined)
          d_.warning(v.spec.name.where, "variable '" + v.spec.name.value + "' has no " +
                                            (v.spec.output ? "DEFUZZIFY" : "FUZZIFY") +
                                            " block: it has no terms");
        if (!v.spec.range && !v.spec.range_given) infer_range(v);
        if (v.spec.output) apply_defuzzifier_directives(v);
        spec_.sections.emplace_back(v.spec);
      }
    for (RuleBlockSpec& block : blocks_) spec_.sections.emplace_back(std::move(block));
    spec_.variables_reported = inputs_.empty() || outputs_.empty();
    if (inputs_.empty()) d_.error({0, {}}, "no input variable (declare them in VAR_INPUT)");
    if (outputs_.empty()) d_.error({0, {}}, "no output variable (declare them in VAR_OUTPUT)");
  }

  static bool integral(const VariableSpec& v) {
    if (!v.defuzzifier) return false;
    const std::string& name = v.defuzzifier->name.value;
    return name == "Centroid" || name == "Bisector" || name == "SmallestOfMaximum" ||
           name == "LargestOfMaximum" || name == "MeanOfMaximum";
  }

  static std::string dual_of(const std::string& norm, bool to_snorm) {
    static const std::vector<std::pair<std::string, std::string>> pairs{
        {"Minimum", "Maximum"},
        {"AlgebraicProduct", "AlgebraicSum"},
        {"BoundedDifference", "BoundedSum"},
        {"DrasticProduct", "DrasticSum"},
        {"EinsteinProduct", "EinsteinSum"},
        {"HamacherProduct", "HamacherSum"},
        {"NilpotentMinimum", "NilpotentMaximum"}};
    for (const auto& [t, s] : pairs) {
      if (to_snorm && t == norm) return s;
      if (!to_snorm && s == norm) return t;
    }
    return {};
  }

  // jFuzzyLogic needs no RANGE: it takes the universe from the terms. Do the same for the
  // terms whose extent is known (point lists, singletons, triangles, trapezoids; a Gaussian's
  // mean +- 4 standard deviations), with a warning.
  void infer_range(PendingVariable& v) {
    double lo = INFINITY, hi = -INFINITY;
    bool known = !v.spec.terms.empty();
    for (const TermSpec& t : v.spec.terms) {
      std::vector<double> p;
      for (const LocatedText& text : t.parameters) {
        const ParsedNumber n = parse_number(text.value);
        if (n.error != NumberError::None || !std::isfinite(n.value)) known = false;
        p.push_back(n.value);
      }
      const std::string& type = t.type.value;
      if (!known) break;
      if (type == "Discrete") {
        for (std::size_t i = 0; i + 1 < p.size(); i += 2) lo = std::min(lo, p[i]), hi = std::max(hi, p[i]);
      } else if ((type == "Constant" && p.size() == 1) ||
                 ((type == "Triangle" || type == "Trapezoid") && p.size() >= 3)) {
        const std::size_t n = type == "Constant"   ? 1
                              : type == "Triangle" ? 3
                                                   : std::min<std::size_t>(4, p.size());
        for (std::size_t i = 0; i < n; ++i) lo = std::min(lo, p[i]), hi = std::max(hi, p[i]);
      } else if (type == "Gaussian" && p.size() >= 2) {
        lo = std::min(lo, p[0] - 4 * std::fabs(p[1])), hi = std::max(hi, p[0] + 4 * std::fabs(p[1]));
      } else {
        known = false;
      }
    }
    const Where where = v.defined ? v.spec.where : v.spec.name.where;
    if (!known || !(lo <= hi)) {
      if (!v.spec.terms.empty())
        d_.error(where, "variable '" + v.spec.name.value +
                            "' has no RANGE and its terms do not bound one: add 'RANGE := (MIN .. MAX);'");
      else
        v.spec.range_given = true;  // reported above (no terms); no second error
      v.spec.range_given = true;
      return;
    }
    v.spec.range =
        std::make_pair(LocatedText{format_number(lo), where}, LocatedText{format_number(hi), where});
    d_.warning(where, "variable '" + v.spec.name.value + "' has no RANGE: [" + format_number(lo) + ", " +
                          format_number(hi) +
                          "] is taken from its terms, as jFuzzyLogic does (fuzzylite would use -inf .. inf)");
  }

  void apply_defuzzifier_directives(PendingVariable& v) {
    const auto it = pending_defuzzifier_.find(&v);
    if (it == pending_defuzzifier_.end()) return;
    for (const auto& [key, value] : it->second) {
      if (!v.spec.defuzzifier) {
        d_.error(value.where, "//@" + key + " needs a METHOD in its DEFUZZIFY block");
        continue;
      }
      (key == "resolution" ? v.spec.defuzzifier->resolution : v.spec.defuzzifier->weighted_type) = value;
    }
  }

  // ---- helpers ------------------------------------------------------------------------------------
  void open(Block block, const std::string& name, const Where& where) {
    block_ = block;
    block_name_ = name;
    block_where_ = where;
  }
  static std::string closing(Block block) {
    switch (block) {
      case Block::VarInput:
      case Block::VarOutput:
        return "END_VAR";
      case Block::Fuzzify:
        return "END_FUZZIFY";
      case Block::Defuzzify:
        return "END_DEFUZZIFY";
      case Block::RuleBlock:
        return "END_RULEBLOCK";
      default:
        return "END_FUNCTION_BLOCK";
    }
  }
  void no_rest(const fcl_ast::Statement& s) {
    if (!clean(s.rest.text).empty())
      d_.error(at(s.rest), "unexpected " + quote_token(clean(s.rest.text)) + " after " + s.keyword.text);
  }
  static std::string clean(const std::string& text) {
    std::string out = strip_comments(text);
    trim(out);
    return out;
  }
  static void trim(std::string& text) {
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    std::size_t first = 0;
    while (first < text.size() && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
    text.erase(0, first);
  }
  static std::string suggest(const std::string& name, const std::vector<std::string>& candidates) {
    const std::string near = closest_name(name, candidates);
    return near.empty() || near == name ? std::string() : "; did you mean '" + near + "'?";
  }
  static std::string suggest_variable(const std::string& name, const std::deque<PendingVariable>& variables) {
    std::vector<std::string> names;
    for (const auto& v : variables) names.push_back(v.spec.name.value);
    return suggest(name, names);
  }
  Where at(const x3::position_tagged& node) const { return {positions_.begin_of(node), {}}; }
  Where after(const x3::position_tagged& node) const { return {positions_.end_of(node), {}}; }

  const ErrorHandler& positions_;
  DiagnosticList& d_;
  std::string_view source_;
  EngineSpec spec_;
  Block block_ = Block::None;
  std::string block_name_;
  Where block_where_;
  bool seen_function_block_ = false;
  std::deque<PendingVariable> inputs_, outputs_;  // deque: pointers to them stay valid
  PendingVariable* current_ = nullptr;
  std::vector<RuleBlockSpec> blocks_;
  std::vector<BlockUse> block_uses_;
  std::map<const PendingVariable*, std::map<std::string, LocatedText>> pending_defuzzifier_;
};

}  // namespace

std::optional<fuzzy::EngineModel> read_fcl(const SourceText& source, DiagnosticList& diagnostics) {
  const std::string_view text = source.text();
  const Iterator begin = text.data(), end = text.data() + text.size();
  ErrorHandler handler(begin, end);
  fcl_ast::File file;
  Iterator iterator = begin;
  try {
    x3::phrase_parse(iterator, end, x3::with<x3::error_handler_tag>(std::ref(handler))[fcl_grammar()],
                     fcl_parser::skipper, file);
  } catch (const x3::expectation_failure<Iterator>& failure) {
    handler.expected(failure.where(), failure.which());
  }
  for (const SyntaxError& error : handler.errors()) diagnostics.error({error.offset, {}}, error.message);
  auto spec = FclReader(handler, diagnostics, text).read(file);
  if (!spec) return std::nullopt;
  return compile(*spec, diagnostics);
}

}  // namespace fuzzynav::dsl::detail
