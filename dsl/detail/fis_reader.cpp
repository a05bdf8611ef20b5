// SPDX-License-Identifier: GPL-3.0-or-later
// .fis text -> syntax tree (fis.cpp's grammar) -> Spec -> the shared compile pass, so a .fis
// model gets the same checks and warnings as FLL and JSON. The membership functions and
// methods map onto fuzzylite's names (docs/rulebase-fis.md); the model keeps MATLAB/Octave
// evaluation semantics (Semantics::Matlab), which the engine implements.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "dsl/detail/compile.hpp"
#include "dsl/detail/config.hpp"
#include "dsl/detail/fis.hpp"
#include "dsl/detail/fis_mapping.hpp"
#include "dsl/detail/numbers.hpp"
#include "dsl/detail/rule_compile.hpp"
#include "dsl/detail/writers.hpp"

namespace fuzzynav::dsl::detail {
namespace {

struct Entry {
  const fis_ast::Value* value = nullptr;
  const fis_ast::KeyValue* line = nullptr;
};

struct SectionData {
  Where where;
  std::string name;
  std::map<std::string, Entry> keys;
  // The MF lines in file order (MATLAB and Octave read them in order; rule indices count them),
  // with the number each one's key says.
  std::vector<std::pair<long long, Entry>> memberships;
};

class FisReader {
 public:
  FisReader(const ErrorHandler& positions, DiagnosticList& diagnostics)
      : positions_(positions), d_(diagnostics) {
    for (const SyntaxError& e : positions.errors()) syntax_errors_.push_back(e.offset);
  }

  std::optional<EngineSpec> read(const fis_ast::File& file) {
    collect(file);
    if (!system_) {
      d_.error({0, {}}, "not a .fis file: no [System] section");
      return std::nullopt;
    }
    EngineSpec spec;
    spec.semantics = LocatedText{"matlab", system_->where};
    const Quoted name = quoted(*system_, "Name", true);
    spec.name = {name.text, name.where};
    const Quoted type = quoted(*system_, "Type", true);
    const bool sugeno = type.text == "sugeno";
    if (!type.missing && type.text != "mamdani" && !sugeno)
      d_.error(type.where, "unknown FIS type " + quote_token(type.text) +
                               " (expected 'mamdani' or 'sugeno')" +
                               suggest(type.text, {"mamdani", "sugeno"}));
    if (const Entry* version = find(*system_, "Version")) {
      const auto* raw = boost::get<fis_ast::Raw>(&version->value->get());
      if (!raw || parse_number(raw->text).error != NumberError::None)
        d_.error(at(*version->line), "Version must be a number (e.g. Version=2.0)");
    }
    const auto inputs = count(*system_, "NumInputs");
    const auto outputs = count(*system_, "NumOutputs");
    const auto rules = count(*system_, "NumRules");
    const Quoted and_method = quoted(*system_, "AndMethod", true);
    const Quoted or_method = quoted(*system_, "OrMethod", true);
    const Quoted imp_method = quoted(*system_, "ImpMethod", true);
    const Quoted agg_method = quoted(*system_, "AggMethod", true);
    const Quoted defuzz_method = quoted(*system_, "DefuzzMethod", true);
    for (const auto& [key, located] : system_->keys)
      if (!known_system_key(key))
        d_.error(at(*located.line), "unknown key '" + key + "' in [System]" + suggest(key, system_keys()));

    // Variables: [Input1..N], [Output1..M], each checked against its declared count.
    if (inputs) variables(*inputs, inputs_, "Input", false, sugeno, spec);
    if (outputs) {
      const std::size_t first_output = spec.sections.size();
      variables(*outputs, outputs_, "Output", true, sugeno, spec);
      for (std::size_t i = first_output; i < spec.sections.size(); ++i) {
        VariableSpec& v = std::get<VariableSpec>(spec.sections[i]);
        if (!agg_method.missing) v.aggregation = method(agg_method, "AggMethod", /*tnorm=*/false);
        if (!defuzz_method.missing) defuzzifier(defuzz_method, sugeno, v);
      }
    }
    RuleBlockSpec block;
    block.where = rules_where_;
    if (!and_method.missing) block.conjunction = method(and_method, "AndMethod", true);
    if (!or_method.missing) block.disjunction = method(or_method, "OrMethod", false);
    if (!imp_method.missing) block.implication = method(imp_method, "ImpMethod", true);
    if (inputs && outputs) rule_lines(*inputs, *outputs, block, spec);
    if (rules && rules_seen_ != *rules)
      d_.warning(at(*find(*system_, "NumRules")->line),
                 "NumRules=" + std::to_string(*rules) + " but [Rules] has " + std::to_string(rules_seen_) +
                     " rule" + (rules_seen_ == 1 ? "" : "s") + ": all " + std::to_string(rules_seen_) +
                     " are read, as MATLAB reads the [Rules] section (Octave's readfis would read " +
                     std::to_string(std::min(*rules, rules_seen_)) + ")");
    spec.sections.emplace_back(std::move(block));
    spec.variables_reported = !inputs || !outputs;
    return spec;
  }

 private:
  struct Quoted {
    std::string text;
    Where where;
    bool missing = true;
  };

  // ---- sections ---------------------------------------------------------------------------------
  void collect(const fis_ast::File& file) {
    enum class Kind { None, System, Input, Output, Rules, Unknown } current = Kind::None;
    SectionData* section = nullptr;
    for (const fis_ast::Statement& statement : file) {
      if (const auto* name = boost::get<fis_ast::SectionName>(&statement.get())) {
        section = nullptr;
        section_starts_.push_back(at(*name).offset);
        const std::string text = name->text;
        if (text == "System") {
          current = Kind::System;
          if (system_) duplicate_section(*name);
          system_.emplace();
          system_->where = at(*name);
          section = &*system_;
        } else if (text == "Rules") {
          current = Kind::Rules;
          if (seen_rules_) duplicate_section(*name);
          seen_rules_ = true;
          rules_where_ = at(*name);
        } else if (auto index = numbered(text, "Input")) {
          current = Kind::Input;
          section = open_variable(inputs_, *index, *name);
        } else if (auto index = numbered(text, "Output")) {
          current = Kind::Output;
          section = open_variable(outputs_, *index, *name);
        } else {
          current = Kind::Unknown;
          d_.error(at(*name), "unknown section [" + text + "]" +
                                  suggest(text, {"System", "Input1", "Output1", "Rules"}) +
                                  " (a .fis file has [System], [Input1]..., [Output1]..., [Rules])");
        }
        continue;
      }
      if (const auto* key_value = boost::get<fis_ast::KeyValue>(&statement.get())) {
        if (current == Kind::Unknown) continue;
        if (!section) {
          d_.error(at(*key_value), current == Kind::Rules
                                       ? "expected a rule line ('1 2, 1 (1) : 1') in [Rules]"
                                       : "'" + key_value->key.text + "' outside of a section");
          continue;
        }
        const std::string& key = key_value->key.text;
        if (key.size() > 2 && key.compare(0, 2, "MF") == 0 && current != Kind::System) {
          const auto number = parse_integer(key.substr(2));
          if (number && *number >= 1) {
            section->memberships.emplace_back(*number, Entry{&key_value->value, key_value});
            continue;
          }
        }
        if (!section->keys.emplace(key, Entry{&key_value->value, key_value}).second)
          d_.error(at(*key_value), "duplicate key '" + key + "' in [" + section->name + "]");
        continue;
      }
      if (const auto* rule = boost::get<fis_ast::RuleLine>(&statement.get())) {
        if (current != Kind::Rules)
          d_.error(at(*rule), "a rule line outside of [Rules]");
        else
          rule_lines_.push_back(rule);
        continue;
      }
      if (const auto* bad = boost::get<fis_ast::BadLine>(&statement.get()))
        d_.error(at(*bad),
                 "expected 'Key=value', a [Section] or a rule line, found " + quote_token(bad->text));
    }
  }

  static std::optional<long long> numbered(const std::string& text, const std::string& prefix) {
    if (text.size() <= prefix.size() || text.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    std::string rest = text.substr(prefix.size());
    while (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);  // readfis also takes "[Input 1]"
    const auto index = parse_integer(rest);
    if (!index || *index < 1) return std::nullopt;
    return index;
  }

  SectionData* open_variable(std::map<long long, SectionData>& sections, long long index,
                             const fis_ast::SectionName& name) {
    auto [it, inserted] = sections.try_emplace(index);
    if (!inserted) duplicate_section(name);
    it->second.where = at(name);
    it->second.name = name.text;
    return &it->second;
  }

  void duplicate_section(const fis_ast::SectionName& name) {
    d_.error(at(name), "duplicate section [" + name.text + "]");
  }

  // ---- values -----------------------------------------------------------------------------------
  const Entry* find(const SectionData& section, const std::string& key) const {
    const auto it = section.keys.find(key);
    return it == section.keys.end() ? nullptr : &it->second;
  }

  // Whether a syntax error (already reported) lies in `section`: then a key it lacks may be on
  // that line, and saying it is missing would be a second error for one mistake.
  bool broken(const SectionData& section) const {
    std::size_t end = std::string_view::npos;
    for (const std::size_t start : section_starts_)
      if (start > section.where.offset && start < end) end = start;
    for (std::size_t offset : syntax_errors_)
      if (offset > section.where.offset && offset < end) return true;
    return false;
  }
  void missing(const SectionData& section, const std::string& key) {
    if (!broken(section)) d_.error(section.where, "[" + section.name + "] has no " + key + "=");
  }

  Quoted quoted(const SectionData& section, const std::string& key, bool required) {
    Quoted out;
    const Entry* located = find(section, key);
    if (!located) {
      if (required) missing(section, key);
      return out;
    }
    if (const auto* q = boost::get<fis_ast::Quoted>(&located->value->get())) {
      out.text = q->text;
      out.where = at(*q);
      out.missing = false;
    } else {
      d_.error(at(*located->line), key + " must be a quoted string (" + key + "='...')");
    }
    return out;
  }

  std::optional<long long> count(const SectionData& section, const std::string& key) {
    const Entry* located = find(section, key);
    if (!located) {
      missing(section, key);
      return std::nullopt;
    }
    const auto* raw = boost::get<fis_ast::Raw>(&located->value->get());
    const auto n = raw ? parse_integer(raw->text) : std::nullopt;
    if (!n || *n < 0) {
      d_.error(at(*located->line), key + " must be a whole number (e.g. " + key + "=2)");
      return std::nullopt;
    }
    // A count beyond every limit of the format (docs/reliability.md: 1000 variables, 1000
    // terms each, 100000 rules) is refused as too large, not as "not a whole number".
    constexpr long long kMaxCount = 100000;
    if (*n > kMaxCount) {
      d_.error(at(*located->line), key + "=" + std::to_string(*n) + " is more than the limit of " +
                                       std::to_string(kMaxCount) + " (docs/reliability.md)");
      return std::nullopt;
    }
    return n;
  }

  // A number of a .fis array. MATLAB's readfis evaluates the text (str2num), so files hold
  // expressions such as -pi/4: those (numbers, pi, + - * / ^, parentheses) are evaluated;
  // anything else is left for the compile pass to report.
  LocatedText number(const fis_ast::Token& token) const {
    if (parse_number(token.text).error == NumberError::None) return {token.text, at(token)};
    if (const auto value = MatlabExpression(token.text).evaluate()) return {format_number(*value), at(token)};
    return {token.text, at(token)};
  }

  class MatlabExpression {
   public:
    explicit MatlabExpression(std::string_view text) : text_(text) {}
    std::optional<double> evaluate() {
      const auto value = sum();
      skip();
      if (!value || at_ != text_.size() || !std::isfinite(*value)) return std::nullopt;
      return value;
    }

   private:
    void skip() {
      while (at_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[at_]))) ++at_;
    }
    bool accept(char c) {
      skip();
      if (at_ < text_.size() && text_[at_] == c) {
        ++at_;
        return true;
      }
      return false;
    }
    std::optional<double> sum() {
      auto value = product();
      while (value) {
        if (accept('+')) {
          const auto rhs = product();
          value = rhs ? std::optional<double>(*value + *rhs) : std::nullopt;
        } else if (accept('-')) {
          const auto rhs = product();
          value = rhs ? std::optional<double>(*value - *rhs) : std::nullopt;
        } else {
          break;
        }
      }
      return value;
    }
    std::optional<double> product() {
      auto value = unary();
      while (value) {
        if (accept('*')) {
          const auto rhs = unary();
          value = rhs ? std::optional<double>(*value * *rhs) : std::nullopt;
        } else if (accept('/')) {
          const auto rhs = unary();
          value = rhs ? std::optional<double>(*value / *rhs) : std::nullopt;
        } else {
          break;
        }
      }
      return value;
    }
    std::optional<double> unary() {
      if (++depth_ > 64) return std::nullopt;
      std::optional<double> value;
      if (accept('-')) {
        value = unary();
        if (value) value = -*value;
      } else if (accept('+')) {
        value = unary();
      } else {
        value = power();
      }
      --depth_;
      return value;
    }
    std::optional<double> power() {
      auto base = primary();
      if (base && accept('^')) {
        const auto exponent = unary();
        return exponent ? std::optional<double>(std::pow(*base, *exponent)) : std::nullopt;
      }
      return base;
    }
    std::optional<double> primary() {
      skip();
      if (accept('(')) {
        const auto value = sum();
        return value && accept(')') ? value : std::nullopt;
      }
      std::size_t end = at_;
      while (end < text_.size() &&
             (std::isalnum(static_cast<unsigned char>(text_[end])) || text_[end] == '.' ||
              ((text_[end] == '-' || text_[end] == '+') && end > at_ &&
               (text_[end - 1] == 'e' || text_[end - 1] == 'E') &&
               std::isdigit(static_cast<unsigned char>(text_[at_])))))
        ++end;
      const std::string word(text_.substr(at_, end - at_));
      at_ = end;
      if (word == "pi") return 3.14159265358979323846;
      const ParsedNumber n = parse_number(word);
      if (n.error == NumberError::None) return n.value;
      return std::nullopt;
    }
    std::string_view text_;
    std::size_t at_ = 0;
    int depth_ = 0;
  };

  // ---- variables --------------------------------------------------------------------------------
  void variables(long long declared, const std::map<long long, SectionData>& sections,
                 const std::string& kind, bool output, bool sugeno, EngineSpec& spec) {
    for (const auto& [index, section] : sections)
      if (index > declared)
        d_.error(section.where, "[" + section.name + "] beyond Num" + kind + "s=" + std::to_string(declared));
    for (long long i = 1; i <= declared; ++i) {
      const auto it = sections.find(i);
      if (it == sections.end()) {
        const Entry* count_line = find(*system_, "Num" + kind + "s");
        d_.error(count_line ? at(*count_line->line) : system_->where,
                 "Num" + kind + "s=" + std::to_string(declared) + " but there is no [" + kind +
                     std::to_string(i) + "] section");
        continue;
      }
      spec.sections.emplace_back(variable(it->second, output, sugeno, static_cast<int>(i), kind));
    }
  }

  VariableSpec variable(const SectionData& section, bool output, bool sugeno, int index,
                        const std::string& kind) {
    VariableSpec v;
    v.output = output;
    v.where = section.where;
    const Quoted name = quoted(section, "Name", true);
    v.name = {fll_name(name.text, name.where, kind + std::to_string(index)),
              name.missing ? section.where : name.where};
    v.range_given = true;  // a missing Range is reported here, in .fis terms
    if (const Entry* range = find(section, "Range")) {
      v.range_where = at(*range->line);
      const auto* array = boost::get<fis_ast::Array>(&range->value->get());
      if (!array || array->items.size() != 2)
        d_.error(at(*range->line), "Range must be two numbers, Range=[minimum maximum]");
      else
        v.range = std::make_pair(number(array->items[0]), number(array->items[1]));
    } else {
      missing(section, "Range");
    }
    fuzzylite_keys(section, output, v);
    const std::vector<std::string> known =
        output ? std::vector<std::string>{"Name",    "Range",   "NumMFs",       "MF1",
                                          "Enabled", "Default", "LockPrevious", "LockRange"}
               : std::vector<std::string>{"Name", "Range", "NumMFs", "MF1", "Enabled"};
    for (const auto& [key, located] : section.keys)
      if (std::find(known.begin(), known.end(), key) == known.end())
        d_.error(at(*located.line),
                 "unknown key '" + key + "' in [" + section.name + "]" + suggest(key, known));
    // The MF lines win over NumMFs, and are read in order: the k-th MF line is MF k whatever its
    // key says (MATLAB's and Octave's readfis read them so; slcp1.fis has two MF2 lines).
    const auto declared = count(section, "NumMFs");
    const auto present = static_cast<long long>(section.memberships.size());
    for (long long m = 1; m <= present; ++m) {
      const auto& [number, entry] = section.memberships[static_cast<std::size_t>(m - 1)];
      if (number != m)
        d_.warning(at(*entry.line), "MF" + std::to_string(number) + " is membership function line " +
                                        std::to_string(m) + " of [" + section.name + "]: read as MF" +
                                        std::to_string(m) + ", as MATLAB and Octave read MF lines in order");
    }
    const bool syntax_error = broken(section);  // an MF line did not parse: reported, counts unknown
    if (declared && !syntax_error && *declared != present)
      d_.warning(at(*find(section, "NumMFs")->line),
                 "NumMFs=" + std::to_string(*declared) + " but [" + section.name + "] has " +
                     std::to_string(present) + " membership function" + (present == 1 ? "" : "s") + ": the " +
                     std::to_string(present) + " MF lines are read, as MATLAB reads them");
    long long position = 0;
    for (const auto& [number, located] : section.memberships) {
      ++position;
      const auto* mf = boost::get<fis_ast::Membership>(&located.value->get());
      if (!mf) {
        d_.error(at(*located.line), "MF" + std::to_string(number) + " must be 'name':'type',[parameters]");
        continue;
      }
      TermSpec t = term(*mf, output, sugeno, static_cast<int>(position));
      // Rule lines name MFs by index: two MFs of one name (MATLAB's juggler.fis has nine
      // 'out1mf') must stay apart in the model, whose rules name terms.
      if (!t.name.value.empty()) {
        std::string unique = t.name.value;
        for (int k = 2; std::any_of(v.terms.begin(), v.terms.end(),
                                    [&](const TermSpec& other) { return other.name.value == unique; });
             ++k)
          unique = t.name.value + "_" + std::to_string(k);
        if (unique != t.name.value) {
          d_.warning(t.name.where, "a second membership function named '" + t.name.value + "' in [" +
                                       section.name + "]: renamed '" + unique +
                                       "' (rule lines refer to MFs by number)");
          t.name.value = unique;
        }
      }
      v.terms.push_back(std::move(t));
    }
    mf_counts_[output].push_back(syntax_error ? declared.value_or(present) : present);
    return v;
  }

  // Keys fuzzylite's FisExporter writes (and its FisImporter reads): Enabled in every variable;
  // Default, LockPrevious and LockRange in outputs, each a number (1 is true, as fuzzylite
  // reads them: Op::isEq(value, 1)).
  void fuzzylite_keys(const SectionData& section, bool output, VariableSpec& v) {
    const auto flag = [&](const std::string& key) -> std::optional<Located<bool>> {
      const Entry* entry = find(section, key);
      if (!entry) return std::nullopt;
      const auto* raw = boost::get<fis_ast::Raw>(&entry->value->get());
      const ParsedNumber n = raw ? parse_number(raw->text) : ParsedNumber{};
      if (!raw || n.error != NumberError::None) {
        d_.error(at(*entry->line),
                 key + " must be a number (1 for true, 0 for false), as fuzzylite writes it");
        return std::nullopt;
      }
      return Located<bool>{std::fabs(n.value - 1.0) < 1e-6, at(*entry->line)};
    };
    v.enabled = flag("Enabled");
    if (!output) return;
    v.lock_range = flag("LockRange");
    v.lock_previous = flag("LockPrevious");
    if (v.lock_previous && v.lock_previous->value)
      d_.warning(v.lock_previous->where,
                 "LockPrevious (written by fuzzylite) is kept in the model, but MATLAB/Octave semantics "
                 "have no previous value: evalfis gives NaN when no rule fires");
    if (const Entry* entry = find(section, "Default")) {
      const auto* raw = boost::get<fis_ast::Raw>(&entry->value->get());
      if (!raw) {
        d_.error(at(*entry->line), "Default must be a number or nan, as fuzzylite writes it");
      } else {
        v.default_value = LocatedText{raw->text, at(*entry->line)};
        d_.warning(at(*entry->line),
                   "Default (written by fuzzylite) is kept in the model, but MATLAB/Octave semantics have no "
                   "default value: evalfis gives NaN when no rule fires");
      }
    }
  }

  TermSpec term(const fis_ast::Membership& mf, bool output, bool sugeno, int mf_number) {
    TermSpec t;
    t.where = at(mf.name);
    t.name = {fll_name(mf.name.text, at(mf.name), "mf" + std::to_string(mf_number)), at(mf.name)};
    t.height_in_parameters = false;  // .fis has no height
    const FisMembership* type = fis_membership(mf.type.text);
    if (!type) {
      std::vector<std::string> names;
      for (const FisMembership& m : fis_memberships()) names.emplace_back(m.fis);
      d_.error(at(mf.type), "unknown membership function type " + quote_token(mf.type.text) +
                                suggest(mf.type.text, names));
      t.reported = true;
      return t;
    }
    const bool takagi_sugeno = type->fis == "constant" || type->fis == "linear";
    if (output && sugeno && !takagi_sugeno) {
      d_.error(at(mf.type), "a sugeno output takes 'constant' or 'linear' membership functions, not '" +
                                std::string(type->fis) + "'");
      t.reported = true;
    } else if (takagi_sugeno && !(output && sugeno)) {
      d_.error(at(mf.type), "'" + std::string(type->fis) + "' is for the outputs of a sugeno FIS");
      t.reported = true;
    }
    t.type = {std::string(type->fll), at(mf.type)};
    const auto& items = mf.parameters.items;
    if (type->fis == "function") {
      // fuzzylite's FisExporter writes a Function term as 'function',[FORMULA].
      d_.error(at(mf.type),
               "'function' (a fuzzylite Function term) cannot be evaluated with MATLAB/Octave "
               "semantics, which a .fis model has; convert the fuzzylite engine to FLL instead");
      t.reported = true;
      return t;
    }
    if (type->fis == "linear" || type->fis == "discretemf") {
      // MATLAB's linear: one coefficient per input, then the constant (fuzzylite's order too);
      // fuzzylite's discretemf: x y pairs.
      for (const auto& item : items) t.parameters.push_back(number(item));
      return t;
    }
    if (items.size() < type->order.size()) {
      d_.error(at(mf.parameters.open), "'" + std::string(type->fis) + "' takes " +
                                           std::to_string(type->order.size()) + " parameters (" +
                                           std::string(type->signature) + "), found " +
                                           std::to_string(items.size()));
      t.reported = true;
      return t;
    }
    if (items.size() > type->order.size()) {
      // Old MATLAB files pad every parameter list to the longest one with zeros
      // ('trimf',[0 5 10 0]); MATLAB's MF functions read only the parameters they take.
      std::string extra;
      for (std::size_t i = type->order.size(); i < items.size(); ++i)
        extra += (extra.empty() ? "" : " ") + items[i].text;
      d_.warning(at(items[type->order.size()]),
                 "'" + std::string(type->fis) + "' takes " + std::to_string(type->order.size()) +
                     " parameters (" + std::string(type->signature) + "): the extra " + extra +
                     (items.size() - type->order.size() == 1 ? " is ignored, as MATLAB ignores it"
                                                             : " are ignored, as MATLAB ignores them") +
                     " (old MATLAB files pad parameter lists with zeros)");
    }
    for (std::size_t fll_index : type->order) t.parameters.push_back(number(items[fll_index]));
    return t;
  }

  // Variable and term names become FLL names: fuzzylite's characters only, and no keyword.
  std::string fll_name(const std::string& name, const Where& where, const std::string& fallback) {
    std::string out;
    for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' ? c : '_';
    if (out.empty()) out = fallback;
    if (is_reserved_word(out)) out += "_";
    if (out != name)
      d_.warning(where, "name " + quote_token(name) +
                            " is not an FLL name (letters, digits, '_' and '.', no rule "
                            "keyword): renamed '" +
                            out + "'");
    return out;
  }

  LocatedText method(const Quoted& name, const std::string& key, bool tnorm) {
    // An empty method (fuzzylite's FisExporter writes AndMethod='' for a rule block without a
    // conjunction): no operator, as fuzzylite's FisImporter reads it.
    if (name.text.empty()) return {"none", name.where};
    const auto mapped = tnorm ? fis_tnorm(name.text) : fis_snorm(name.text);
    if (!mapped) {
      std::vector<std::string> names;
      for (const auto& m : tnorm ? fis_tnorm_names() : fis_snorm_names()) names.emplace_back(m);
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      d_.error(name.where, "unknown " + key + " " + quote_token(name.text) + suggest(name.text, names) +
                               " (" + list + ")");
      return {"none", name.where};  // reported; "none" adds no second error
    }
    return {std::string(*mapped), name.where};
  }

  void defuzzifier(const Quoted& name, bool sugeno, VariableSpec& v) {
    if (name.text.empty()) {  // DefuzzMethod='' (fuzzylite): no defuzzifier
      v.defuzzifier_none = true;
      return;
    }
    const auto mapped = fis_defuzzifier(name.text);
    const bool weighted = name.text == "wtaver" || name.text == "wtsum";
    if (!mapped || weighted != sugeno) {
      d_.error(name.where, "unknown DefuzzMethod " + quote_token(name.text) + " for a " +
                               (sugeno ? "sugeno FIS (wtaver, wtsum)"
                                       : "mamdani FIS (centroid, bisector, mom, som, lom)") +
                               suggest(name.text, sugeno ? std::vector<std::string>{"wtaver", "wtsum"}
                                                         : std::vector<std::string>{"centroid", "bisector",
                                                                                    "mom", "som", "lom"}));
      v.defuzzifier_reported = true;
      return;
    }
    DefuzzifierSpec d;
    d.name = {std::string(*mapped), name.where};
    if (weighted)
      d.weighted_type = LocatedText{"TakagiSugeno", name.where};
    else
      d.resolution = LocatedText{std::to_string(kMatlabPoints), name.where};
    v.defuzzifier = std::move(d);
  }

  // ---- rules ------------------------------------------------------------------------------------
  void rule_lines(long long inputs, long long outputs, RuleBlockSpec& block, const EngineSpec& spec) {
    std::vector<const VariableSpec*> in, out;
    for (const auto& section : spec.sections)
      if (const auto* v = std::get_if<VariableSpec>(&section)) (v->output ? out : in).push_back(v);
    rules_seen_ = static_cast<long long>(rule_lines_.size());
    if (static_cast<long long>(in.size()) != inputs || static_cast<long long>(out.size()) != outputs) return;
    for (const fis_ast::RuleLine* line : rule_lines_) {
      const Where where = at(*line);
      if (static_cast<long long>(line->antecedent.size()) != inputs) {
        d_.error(where, "a rule has one index per input: expected " + std::to_string(inputs) +
                            " before ',', found " + std::to_string(line->antecedent.size()));
        continue;
      }
      if (static_cast<long long>(line->consequent.size()) != outputs) {
        d_.error(at(line->consequent.front()), "a rule has one index per output: expected " +
                                                   std::to_string(outputs) + " after ',', found " +
                                                   std::to_string(line->consequent.size()));
        continue;
      }
      std::vector<std::string> antecedent, consequent;
      bool ok = true;
      const auto proposition = [&](const fis_ast::Token& token, const VariableSpec& v, std::size_t mf_count,
                                   std::vector<std::string>& into) {
        const ParsedNumber n = parse_number(token.text);
        if (n.error != NumberError::None || !std::isfinite(n.value)) {
          d_.error(at(token), "expected a membership function index, found " + quote_token(token.text));
          ok = false;
          return;
        }
        // Octave's hedges: the fraction of an index (get_mf_index_and_hedge.m: the power is
        // round(100 * fraction) / 10), the sign NOT.
        const double magnitude = std::abs(n.value);
        std::string hedges;
        if (magnitude != std::trunc(magnitude) && magnitude < 1e9) {
          const auto hedge = octave_hedge(magnitude - std::trunc(magnitude));
          if (!hedge) {
            d_.error(at(token), "index " + token.text + ": Octave's custom hedge (the power " +
                                    format_power(magnitude - std::trunc(magnitude)) +
                                    ") has no hedge to stand for it; the toolkit's hedges are .05 "
                                    "(somewhat), .2 (very), .3 (extremely) and .4 (very very)");
            ok = false;
            return;
          }
          if (std::trunc(magnitude) == 0)
            d_.warning(at(token), "index " + token.text +
                                      " has no membership function (its whole part is 0: don't care); Octave "
                                      "ignores its hedge, and so does this reader");
          else if (hedge->empty())
            d_.warning(at(token),
                       "index " + token.text + ": the hedge .1 is the power 1 (no change), read as no hedge");
          hedges = *hedge;
        }
        // Out of range before the cast: a double beyond long long's range makes it undefined.
        if (std::trunc(magnitude) > static_cast<double>(mf_count)) {
          if (v.terms.size() == mf_count)
            d_.error(at(token), "index " + token.text + " of '" + v.name.value +
                                    "' is out of range (it has " + std::to_string(mf_count) +
                                    " membership functions)");
          ok = false;
          return;
        }
        const long long index = static_cast<long long>(n.value);
        if (index == 0) return;            // "don't care"
        if (v.terms.size() != mf_count) {  // a membership function of `v` is missing: reported
          ok = false;
          return;
        }
        if (static_cast<std::size_t>(std::llabs(index)) > mf_count) {
          d_.error(at(token), "index " + token.text + " of '" + v.name.value + "' is out of range (it has " +
                                  std::to_string(mf_count) + " membership functions)");
          ok = false;
          return;
        }
        into.push_back(v.name.value + " is " + (index < 0 ? "not " : "") + hedges +
                       v.terms[static_cast<std::size_t>(std::llabs(index)) - 1].name.value);
      };
      for (std::size_t i = 0; i < in.size(); ++i)
        proposition(line->antecedent[i], *in[i], static_cast<std::size_t>(mf_counts_[false][i]), antecedent);
      for (std::size_t i = 0; i < out.size(); ++i)
        proposition(line->consequent[i], *out[i], static_cast<std::size_t>(mf_counts_[true][i]), consequent);
      const auto connective = parse_integer(line->connective.text);
      if (!connective || (*connective != 1 && *connective != 2)) {
        d_.error(at(line->connective),
                 "the connective is 1 (and) or 2 (or), found " + quote_token(line->connective.text));
        ok = false;
      }
      if (!ok) continue;
      if (antecedent.empty()) {
        d_.error(where,
                 "a rule with every input index 0 has no antecedent (MATLAB's 'don't care' for all inputs)");
        continue;
      }
      if (consequent.empty()) {
        d_.error(at(line->consequent.front()), "a rule with every output index 0 concludes nothing");
        continue;
      }
      std::string text = "if ";
      for (std::size_t i = 0; i < antecedent.size(); ++i)
        text += (i ? (*connective == 1 ? " and " : " or ") : "") + antecedent[i];
      text += " then ";
      for (std::size_t i = 0; i < consequent.size(); ++i) text += (i ? " and " : "") + consequent[i];
      text += " with " + line->weight.text;
      RuleSpec rule;
      rule.text = std::move(text);
      rule.where = where;
      // Every byte of the generated text points at the rule line.
      rule.offsets.assign(rule.text.size() + 1, where.offset);
      // The weight is where the message about it should point.
      const std::size_t weight_at = rule.text.rfind(line->weight.text);
      for (std::size_t k = weight_at; k <= rule.text.size(); ++k) rule.offsets[k] = at(line->weight).offset;
      block.rules.push_back(std::move(rule));
    }
  }

  // The hedges (as rule-language words, each followed by a blank) of an Octave index's
  // fraction: the toolkit raises the membership to the power round(100 * fraction) / 10. The
  // built-in ones (showrule.m) and the powers their combinations make exactly; nullopt for
  // another power.
  static std::optional<std::string> octave_hedge(double fraction) {
    const long hundredths = std::lround(100.0 * fraction);
    switch (hundredths) {
      case 0:
      case 10:  // the power 1
        return std::string();
      case 5:
        return std::string("somewhat ");
      case 20:
        return std::string("very ");
      case 30:
        return std::string("extremely ");
      case 40:
        return std::string("very very ");
      case 15:  // (mu^3)^0.5
        return std::string("somewhat extremely ");
      case 45:  // ((mu^3)^3)^0.5
        return std::string("somewhat extremely extremely ");
      case 60:
        return std::string("very extremely ");
      case 80:
        return std::string("very very very ");
      case 90:
        return std::string("extremely extremely ");
      default:
        return std::nullopt;
    }
  }
  static std::string format_power(double fraction) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f", static_cast<double>(std::lround(100.0 * fraction)) / 10.0);
    return buffer;
  }

  // ---- helpers ----------------------------------------------------------------------------------
  Where at(const x3::position_tagged& node) const { return {positions_.begin_of(node), {}}; }
  static std::string suggest(const std::string& name, const std::vector<std::string>& candidates) {
    const std::string near = closest_name(name, candidates);
    return near.empty() ? std::string() : "; did you mean '" + near + "'?";
  }
  static const std::vector<std::string>& system_keys() {
    static const std::vector<std::string> keys{"Name",       "Type",      "Version",     "NumInputs",
                                               "NumOutputs", "NumRules",  "AndMethod",   "OrMethod",
                                               "ImpMethod",  "AggMethod", "DefuzzMethod"};
    return keys;
  }
  static bool known_system_key(const std::string& key) {
    const auto& keys = system_keys();
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  }

  const ErrorHandler& positions_;
  DiagnosticList& d_;
  std::optional<SectionData> system_;
  std::map<long long, SectionData> inputs_, outputs_;
  std::map<bool, std::vector<long long>> mf_counts_;  // declared NumMFs per input (false) / output (true)
  std::vector<const fis_ast::RuleLine*> rule_lines_;
  std::vector<std::size_t> syntax_errors_, section_starts_;
  bool seen_rules_ = false;
  Where rules_where_;
  long long rules_seen_ = 0;
};
}  // namespace

std::optional<fuzzy::EngineModel> read_fis(const SourceText& source, DiagnosticList& diagnostics) {
  const std::string_view text = source.text();
  const Iterator begin = text.data(), end = text.data() + text.size();
  ErrorHandler handler(begin, end);
  fis_ast::File file;
  Iterator iterator = begin;
  try {
    x3::phrase_parse(iterator, end, x3::with<x3::error_handler_tag>(std::ref(handler))[fis_grammar()],
                     fis_parser::skipper, file);
  } catch (const x3::expectation_failure<Iterator>& failure) {
    handler.expected(failure.where(), failure.which());
  }
  for (const SyntaxError& error : handler.errors()) diagnostics.error({error.offset, {}}, error.message);
  const auto spec = FisReader(handler, diagnostics).read(file);
  if (!spec) return std::nullopt;
  return compile(*spec, diagnostics);
}

}  // namespace fuzzynav::dsl::detail
