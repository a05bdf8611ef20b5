// SPDX-License-Identifier: GPL-3.0-or-later
// Parsing JSON with nlohmann-json behind the shared guard (internal: included by the readers'
// .cpp files only, never by an installed header). Every reader parses through parse_json, so
// every one refuses the same nesting depth before nlohmann recurses, and reports syntax errors
// and out-of-range numbers (1e400) the same way, at their line and column.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "common/diagnostic.hpp"
#include "common/json.hpp"

namespace fuzzynav::common::detail {

// The positioned diagnostic for an exception nlohmann-json threw while parsing `text`:
// "invalid JSON: MESSAGE" at the byte it names (parse errors), or at the number that does not
// fit a double (out_of_range.406, which carries no position).
Diagnostic json_exception_diagnostic(std::string_view text, const std::string& file,
                                     const nlohmann::json::exception& exception);

// Byte offset of the first number token outside strings that overflows a double, or nullopt.
std::optional<std::size_t> find_overflowing_number(std::string_view text);

// What a JSON value is, for "expected X, found Y": "null", "a boolean", "a number" (followed by
// its text when `show_number`: "a number (1e3)"), "a string", "an array", "an object".
template <class Json>
std::string describe_json_value(const Json& value, bool show_number) {
  if (value.is_null()) return "null";
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return show_number ? "a number (" + value.dump() + ")" : "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "a value";
}

template <class Json>
struct JsonParse {
  std::optional<Json> document;     // set when the text parsed
  std::optional<Diagnostic> error;  // else: why, positioned
  bool ok() const { return document.has_value(); }
};

// The error for the first member name that an object of `text` repeats, at the repeated name
// ("duplicate key \"y\" (a JSON object names each key once)", with its JSON path), or nullopt.
// For text that parsed.
std::optional<Diagnostic> duplicate_key_diagnostic(std::string_view text, const std::string& file);

enum class DuplicateKeys { Refuse, Keep };

// Parses `text` (named `file` in the diagnostic) as one JSON document, refusing nesting deeper
// than `max_depth` before nlohmann-json sees it, and (unless `duplicates` is Keep, for a reader
// that reports every duplicate itself) an object that names a key twice: nlohmann-json would
// keep the last one silently, and a setting or a test condition written first would be lost.
template <class Json = nlohmann::ordered_json>
JsonParse<Json> parse_json(std::string_view text, const std::string& file, int max_depth = kMaxJsonDepth,
                           DuplicateKeys duplicates = DuplicateKeys::Refuse) {
  JsonParse<Json> result;
  if (auto deep = check_json_nesting(text, file, max_depth)) {
    result.error = std::move(deep);
    return result;
  }
  try {
    if (duplicates == DuplicateKeys::Keep) {
      result.document = Json::parse(text.begin(), text.end());
    } else {
      // The member names of every open object (depth is at most max_depth: the guard above).
      std::vector<std::unordered_set<std::string>> open_objects;
      bool repeated = false;
      auto callback = [&](int, nlohmann::json::parse_event_t event, Json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        if (event == Event::object_start) {
          open_objects.emplace_back();
        } else if (event == Event::object_end) {
          if (!open_objects.empty()) open_objects.pop_back();
        } else if (event == Event::key && !open_objects.empty() && parsed.is_string()) {
          const auto& name = parsed.template get_ref<const typename Json::string_t&>();
          repeated = !open_objects.back().insert(name).second || repeated;
        }
        return true;
      };
      result.document = Json::parse(text.begin(), text.end(), callback);
      if (repeated) {
        result.document.reset();
        result.error = duplicate_key_diagnostic(text, file);
        if (!result.error) result.error = diagnostic_at(text, file, 0, "duplicate key in a JSON object");
      }
    }
  } catch (const nlohmann::json::exception& e) {
    result.document.reset();
    result.error = json_exception_diagnostic(text, file, e);
  }
  return result;
}

}  // namespace fuzzynav::common::detail
