// SPDX-License-Identifier: GPL-3.0-or-later
// JSON rulebase -> Spec. The shared JSON front end (common/detail/json.hpp) refuses deep nesting
// and parses (syntax errors and 1e400 at their line and column); its index of the same text maps
// every JSON pointer to the offset of its value, so that type and key errors, and errors inside
// rule strings, get a line and column as well as a path.
#include "dsl/detail/json_reader.hpp"

#include <charconv>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/limits.hpp"
#include "dsl/detail/numbers.hpp"
#include "dsl/rulebase.hpp"

namespace fuzzynav::dsl::detail {
namespace {

// One set of limits (docs/architecture.md): a rulebase is read within the shared text-file size.
static_assert(kMaxFileBytes == common::kMaxTextFileBytes);
using Json = nlohmann::ordered_json;

std::string pointer_token(std::string_view key) { return common::json_pointer_token(key); }

// For a string literal at `offset` in the source: the source offset of each decoded byte (and
// one past the end). Escapes map all their bytes to the backslash.
std::vector<std::size_t> decoded_offsets(std::string_view text, std::size_t offset) {
  std::vector<std::size_t> offsets;
  std::size_t i = offset + 1;
  const auto utf8_length = [](unsigned code) {
    return code < 0x80 ? 1 : code < 0x800 ? 2 : code < 0x10000 ? 3 : 4;
  };
  while (i < text.size() && text[i] != '"') {
    if (text[i] != '\\') {
      offsets.push_back(i++);
      continue;
    }
    const std::size_t escape = i;
    if (i + 1 < text.size() && text[i + 1] == 'u') {
      unsigned code = 0;
      std::from_chars(text.data() + i + 2, text.data() + std::min(text.size(), i + 6), code, 16);
      i += 6;
      if (code >= 0xD800 && code <= 0xDBFF && i + 1 < text.size() && text[i] == '\\' && text[i + 1] == 'u') {
        i += 6;  // a surrogate pair: one 4-byte character
        code = 0x10000;
      }
      for (int k = 0; k < utf8_length(code); ++k) offsets.push_back(escape);
    } else {
      offsets.push_back(escape);
      i += 2;
    }
  }
  offsets.push_back(i);
  return offsets;
}

// Exact text of a JSON number (the shortest that reads back as the same double).
std::string number_text(const Json& value) {
  if (value.is_number_integer()) return std::to_string(value.get<std::int64_t>());
  if (value.is_number_unsigned()) return std::to_string(value.get<std::uint64_t>());
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value.get<double>());
  (void)error;
  return std::string(buffer, end);
}

class JsonReader {
 public:
  JsonReader(const SourceText& source, DiagnosticList& diagnostics, const common::JsonIndex& positions)
      : source_(source), d_(diagnostics), positions_(positions) {}

  std::optional<EngineSpec> read(const Json& root) {
    if (!root.is_object()) {
      error("",
            "a JSON rulebase is an object ({\"inputs\": [...], \"outputs\": [...], \"rule_blocks\": [...]}), "
            "found " +
                common::detail::describe_json_value(root, false));
      return std::nullopt;
    }
    if (!root.contains("inputs") && !root.contains("outputs") && !root.contains("rule_blocks")) {
      std::string found;
      for (const auto& [key, value] : root.items()) found += (found.empty() ? "" : ", ") + key;
      error("", "not a JSON rulebase: it has no \"inputs\", \"outputs\" or \"rule_blocks\"" +
                    (found.empty() ? std::string(" (an empty object)") : " (its keys: " + found + ")"));
      return std::nullopt;
    }
    EngineSpec spec;
    keys(root, "",
         {"$schema", "version", "name", "description", "semantics", "inputs", "outputs", "rule_blocks",
          "properties"});
    if (const Json* version = member(root, "", "version", Kind::Number))
      if (*version != 1)
        error("/version", "unsupported version " + version->dump() + " (this fuzzynav reads version 1)");
    if (const Json* name = member(root, "", "name", Kind::String)) spec.name = text(*name, "/name");
    if (const Json* description = member(root, "", "description", Kind::String))
      spec.description = text(*description, "/description");
    if (const Json* semantics = member(root, "", "semantics", Kind::String))
      spec.semantics = text(*semantics, "/semantics");
    if (const Json* properties = member(root, "", "properties", Kind::Object))
      spec.properties =
          LocatedText{properties->dump(-1, ' ', false, Json::error_handler_t::replace), where("/properties")};
    for (const bool output : {false, true}) {
      const std::string key = output ? "outputs" : "inputs";
      const Json* list = member(root, "", key, Kind::Array);
      if (!list) {
        if (!root.contains(key))
          error("", "missing \"" + key + "\" (a JSON rulebase has inputs, outputs and rule_blocks)");
        spec.variables_reported = true;
        continue;
      }
      for (std::size_t i = 0; i < list->size(); ++i)
        if (auto variable = read_variable((*list)[i], "/" + key + "/" + std::to_string(i), output))
          spec.sections.emplace_back(std::move(*variable));
    }
    if (const Json* blocks = member(root, "", "rule_blocks", Kind::Array))
      for (std::size_t i = 0; i < blocks->size(); ++i)
        if (auto block = read_block((*blocks)[i], "/rule_blocks/" + std::to_string(i)))
          spec.sections.emplace_back(std::move(*block));
    for (const auto& [pointer, offset] : positions_.duplicate_keys())
      d_.error({offset, pointer}, "duplicate key (a JSON object names each key once)");
    return spec;
  }

 private:
  enum class Kind { String, Number, Boolean, Array, Object, StringOrNull, NumberOrNull, ObjectOrNull };

  Where where(const std::string& pointer) const {
    return {positions_.value_offset(pointer).value_or(kNoOffset), pointer};
  }
  void error(const std::string& pointer, std::string message) {
    d_.error(where(pointer), std::move(message));
  }

  static bool is(const Json& value, Kind kind) {
    switch (kind) {
      case Kind::String:
        return value.is_string();
      case Kind::Number:
        return value.is_number();
      case Kind::Boolean:
        return value.is_boolean();
      case Kind::Array:
        return value.is_array();
      case Kind::Object:
        return value.is_object();
      case Kind::StringOrNull:
        return value.is_string() || value.is_null();
      case Kind::NumberOrNull:
        return value.is_number() || value.is_null();
      case Kind::ObjectOrNull:
        return value.is_object() || value.is_null();
    }
    return false;
  }
  static const char* kind_name(Kind kind) {
    switch (kind) {
      case Kind::String:
        return "a string";
      case Kind::Number:
        return "a number";
      case Kind::Boolean:
        return "true or false";
      case Kind::Array:
        return "an array";
      case Kind::Object:
        return "an object";
      case Kind::StringOrNull:
        return "a string or null";
      case Kind::NumberOrNull:
        return "a number or null";
      case Kind::ObjectOrNull:
        return "an object or null";
    }
    return "a value";
  }

  // The member `key` of `object` if present and of the right kind (else reported).
  const Json* member(const Json& object, const std::string& pointer, const std::string& key, Kind kind,
                     bool required = false) {
    const auto it = object.find(key);
    const std::string child = pointer + "/" + pointer_token(key);
    if (it == object.end()) {
      if (required) error(pointer, "missing \"" + key + "\"");
      return nullptr;
    }
    if (!is(*it, kind)) {
      error(child, "expected " + std::string(kind_name(kind)) + " for \"" + key + "\", found " +
                       common::detail::describe_json_value(*it, false));
      return nullptr;
    }
    return &*it;
  }

  void keys(const Json& object, const std::string& pointer, const std::vector<std::string>& known) {
    for (const auto& [key, value] : object.items()) {
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      const std::string near = closest_name(key, known);
      const std::string child = pointer + "/" + pointer_token(key);
      const Where key_at{positions_.key_offset(child).value_or(kNoOffset), child};
      d_.error(key_at,
               "unknown key \"" + key + "\"" + (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
    }
  }

  LocatedText text(const Json& value, const std::string& pointer) const {
    return {value.get<std::string>(), where(pointer)};
  }
  LocatedText number(const Json& value, const std::string& pointer) const {
    return {value.is_null() ? std::string("nan") : number_text(value), where(pointer)};
  }
  std::optional<Located<bool>> boolean(const Json& object, const std::string& pointer,
                                       const std::string& key) {
    if (const Json* value = member(object, pointer, key, Kind::Boolean))
      return Located<bool>{value->get<bool>(), where(pointer + "/" + key)};
    return std::nullopt;
  }

  std::optional<VariableSpec> read_variable(const Json& object, const std::string& pointer, bool output) {
    if (!object.is_object()) {
      error(pointer, std::string("expected an object for an ") + (output ? "output" : "input") +
                         " variable, found " + common::detail::describe_json_value(object, false));
      return std::nullopt;
    }
    std::vector<std::string> known{"name", "description", "enabled", "range", "lock_range", "terms"};
    if (output) known.insert(known.end(), {"aggregation", "defuzzifier", "default", "lock_previous"});
    keys(object, pointer, known);
    VariableSpec v;
    v.output = output;
    v.where = where(pointer);
    // A missing name is the compile pass's "missing variable name".
    if (const Json* name = member(object, pointer, "name", Kind::String))
      v.name = text(*name, pointer + "/name");
    else
      v.name.where = where(pointer);
    if (const Json* description = member(object, pointer, "description", Kind::String))
      v.description = text(*description, pointer + "/description");
    v.enabled = boolean(object, pointer, "enabled");
    v.lock_range = boolean(object, pointer, "lock_range");
    v.range_given = object.contains("range");
    if (const Json* range = member(object, pointer, "range", Kind::Array)) {
      v.range_where = where(pointer + "/range");
      if (range->size() != 2 || !(*range)[0].is_number() || !(*range)[1].is_number())
        error(pointer + "/range", "expected \"range\": [minimum, maximum], two numbers");
      else
        v.range = std::make_pair(number((*range)[0], pointer + "/range/0"),
                                 number((*range)[1], pointer + "/range/1"));
    }
    if (const Json* terms = member(object, pointer, "terms", Kind::Array))
      for (std::size_t i = 0; i < terms->size(); ++i)
        if (auto term = read_term((*terms)[i], pointer + "/terms/" + std::to_string(i)))
          v.terms.push_back(std::move(*term));
    if (output) {
      if (const Json* aggregation = member(object, pointer, "aggregation", Kind::StringOrNull))
        v.aggregation = aggregation->is_null() ? LocatedText{"none", where(pointer + "/aggregation")}
                                               : text(*aggregation, pointer + "/aggregation");
      else
        v.aggregation_reported = object.contains("aggregation");
      if (const Json* defuzzifier = member(object, pointer, "defuzzifier", Kind::ObjectOrNull)) {
        if (defuzzifier->is_null())
          v.defuzzifier_none = true;
        else
          v.defuzzifier = read_defuzzifier(*defuzzifier, pointer + "/defuzzifier");
        v.defuzzifier_reported = !defuzzifier->is_null() && !v.defuzzifier;
      } else {
        v.defuzzifier_reported = object.contains("defuzzifier");
      }
      if (const Json* value = member(object, pointer, "default", Kind::NumberOrNull))
        v.default_value = number(*value, pointer + "/default");
      v.lock_previous = boolean(object, pointer, "lock_previous");
    }
    return v;
  }

  std::optional<TermSpec> read_term(const Json& object, const std::string& pointer) {
    if (!object.is_object()) {
      error(pointer, "expected an object for a term ({\"name\", \"type\", \"parameters\"}), found " +
                         common::detail::describe_json_value(object, false));
      return std::nullopt;
    }
    keys(object, pointer, {"name", "type", "parameters", "height", "formula"});
    TermSpec t;
    t.where = where(pointer);
    t.height_in_parameters = false;
    if (const Json* name = member(object, pointer, "name", Kind::String)) {
      t.name = text(*name, pointer + "/name");
      t.where = t.name.where;
    } else {
      t.name.where = where(pointer);
    }
    const Json* type = member(object, pointer, "type", Kind::String, true);
    if (type && type->is_string() && type->get<std::string>() == "Function") {
      // {"name": "f", "type": "Function", "formula": "x^2 + 1"}
      t.type = text(*type, pointer + "/type");
      if (object.contains("parameters"))
        error(pointer + "/parameters", "a Function term takes a \"formula\" (a string), not parameters");
      if (const Json* formula = member(object, pointer, "formula", Kind::String, true)) {
        EmbeddedText f;
        f.text = formula->get<std::string>();
        const std::string p = pointer + "/formula";
        const Where at = where(p);
        f.where = {at.offset == kNoOffset ? kNoOffset : at.offset + 1, p};
        if (at.offset != kNoOffset) {
          const std::string_view raw = source_.text().substr(at.offset);
          const std::size_t end = raw.find('"', 1);
          if (raw.substr(0, end).find('\\') != std::string_view::npos)
            f.offsets = decoded_offsets(source_.text(), at.offset);
        }
        t.formula = std::move(f);
      } else {
        t.reported = true;
      }
      if (const Json* height = member(object, pointer, "height", Kind::Number))
        t.height = number(*height, pointer + "/height");
      return t;
    }
    if (object.contains("formula")) error(pointer + "/formula", "only a Function term takes a \"formula\"");
    const Json* parameters = member(object, pointer, "parameters", Kind::Array, true);
    // Declared even when incomplete (reported here), so that rules naming it add no errors.
    if (!type || !parameters) return t;
    t.type = text(*type, pointer + "/type");
    for (std::size_t i = 0; i < parameters->size(); ++i) {
      const std::string p = pointer + "/parameters/" + std::to_string(i);
      if (!(*parameters)[i].is_number()) {
        error(p, "expected a number for a term parameter, found " +
                     common::detail::describe_json_value((*parameters)[i], false));
        t.reported = true;
        continue;
      }
      t.parameters.push_back(number((*parameters)[i], p));
    }
    if (const Json* height = member(object, pointer, "height", Kind::Number))
      t.height = number(*height, pointer + "/height");
    return t;
  }

  std::optional<DefuzzifierSpec> read_defuzzifier(const Json& object, const std::string& pointer) {
    keys(object, pointer, {"type", "resolution", "weighted_type"});
    const Json* type = member(object, pointer, "type", Kind::String, true);
    if (!type) return std::nullopt;
    DefuzzifierSpec d;
    d.name = text(*type, pointer + "/type");
    if (const Json* resolution = member(object, pointer, "resolution", Kind::Number))
      d.resolution = number(*resolution, pointer + "/resolution");
    if (const Json* weighted = member(object, pointer, "weighted_type", Kind::String))
      d.weighted_type = text(*weighted, pointer + "/weighted_type");
    return d;
  }

  std::optional<RuleBlockSpec> read_block(const Json& object, const std::string& pointer) {
    if (!object.is_object()) {
      error(pointer, "expected an object for a rule block, found " +
                         common::detail::describe_json_value(object, false));
      return std::nullopt;
    }
    keys(object, pointer,
         {"name", "description", "enabled", "conjunction", "disjunction", "implication", "activation",
          "rules"});
    RuleBlockSpec b;
    b.where = where(pointer);
    if (const Json* name = member(object, pointer, "name", Kind::String))
      b.name = text(*name, pointer + "/name");
    if (const Json* description = member(object, pointer, "description", Kind::String))
      b.description = text(*description, pointer + "/description");
    b.enabled = boolean(object, pointer, "enabled");
    const auto norm = [&](const char* key, std::optional<LocatedText>& slot) {
      if (const Json* value = member(object, pointer, key, Kind::StringOrNull))
        slot = value->is_null() ? LocatedText{"none", where(pointer + "/" + key)}
                                : text(*value, pointer + "/" + key);
    };
    norm("conjunction", b.conjunction);
    norm("disjunction", b.disjunction);
    norm("implication", b.implication);
    if (const Json* activation = member(object, pointer, "activation", Kind::ObjectOrNull)) {
      const std::string p = pointer + "/activation";
      if (activation->is_null()) {
        b.activation = ActivationSpec{{"none", where(p)}, {}};
      } else {
        keys(*activation, p, {"type", "number_of_rules", "threshold", "comparison"});
        if (const Json* type = member(*activation, p, "type", Kind::String, true)) {
          ActivationSpec a;
          a.name = text(*type, p + "/type");
          // The positional parameters FLL writes: `Highest N`, `First N T`, `Threshold C T`.
          const std::string& kind = a.name.value;
          const Json* rules = member(*activation, p, "number_of_rules", Kind::Number);
          const Json* threshold = member(*activation, p, "threshold", Kind::Number);
          const Json* comparison = member(*activation, p, "comparison", Kind::String);
          const auto misplaced = [&](const Json* value, const char* key) {
            if (value) error(p + "/" + key, "activation " + kind + " takes no \"" + key + "\"");
          };
          if (kind == "Highest" || kind == "Lowest") {
            a.parameters.push_back(rules ? number(*rules, p + "/number_of_rules")
                                         : LocatedText{"1", where(p)});
            misplaced(threshold, "threshold");
            misplaced(comparison, "comparison");
          } else if (kind == "First" || kind == "Last") {
            a.parameters.push_back(rules ? number(*rules, p + "/number_of_rules")
                                         : LocatedText{"1", where(p)});
            a.parameters.push_back(threshold ? number(*threshold, p + "/threshold")
                                             : LocatedText{"0", where(p)});
            misplaced(comparison, "comparison");
          } else if (kind == "Threshold") {
            a.parameters.push_back(comparison ? text(*comparison, p + "/comparison")
                                              : LocatedText{">=", where(p)});
            a.parameters.push_back(threshold ? number(*threshold, p + "/threshold")
                                             : LocatedText{"0", where(p)});
            misplaced(rules, "number_of_rules");
          } else {
            misplaced(rules, "number_of_rules");
            misplaced(threshold, "threshold");
            misplaced(comparison, "comparison");
          }
          b.activation = std::move(a);
        }
      }
    }
    if (const Json* rules = member(object, pointer, "rules", Kind::Array))
      for (std::size_t i = 0; i < rules->size(); ++i) {
        const std::string p = pointer + "/rules/" + std::to_string(i);
        const Json& entry = (*rules)[i];
        const Json* text_value = &entry;
        std::string text_pointer = p;
        RuleSpec rule;
        if (entry.is_object()) {
          keys(entry, p, {"rule", "enabled"});
          text_value = member(entry, p, "rule", Kind::String, true);
          text_pointer = p + "/rule";
          rule.enabled = boolean(entry, p, "enabled");
          if (!text_value) continue;
        } else if (!entry.is_string()) {
          error(p, "expected a rule (a string, or {\"rule\": \"...\", \"enabled\": false}), found " +
                       common::detail::describe_json_value(entry, false));
          continue;
        }
        rule.text = text_value->get<std::string>();
        const Where at = where(text_pointer);
        rule.where = {at.offset == kNoOffset ? kNoOffset : at.offset + 1, text_pointer};
        if (at.offset != kNoOffset) {
          const std::string_view raw = source_.text().substr(at.offset);
          const std::size_t end = raw.find('"', 1);
          if (raw.substr(0, end).find('\\') != std::string_view::npos)
            rule.offsets = decoded_offsets(source_.text(), at.offset);
        }
        b.rules.push_back(std::move(rule));
      }
    return b;
  }

  const SourceText& source_;
  DiagnosticList& d_;
  const common::JsonIndex& positions_;
};

}  // namespace

std::optional<EngineSpec> read_json(const SourceText& source, DiagnosticList& diagnostics) {
  // Duplicate keys are reported below, every one of them (the front end would stop at the first).
  auto parsed = common::detail::parse_json<Json>(source.text(), source.file(), common::kMaxJsonDepth,
                                                 common::detail::DuplicateKeys::Keep);
  if (!parsed.ok()) {
    diagnostics.add(std::move(*parsed.error));
    return std::nullopt;
  }
  const common::JsonIndex positions(source.text());
  return JsonReader(source, diagnostics, positions).read(*parsed.document);
}

}  // namespace fuzzynav::dsl::detail
