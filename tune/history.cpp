// SPDX-License-Identifier: GPL-3.0-or-later
#include "tune/history.hpp"

#include <cmath>

#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"

namespace fuzzynav::tune {

namespace {

using Json = nlohmann::ordered_json;

Json values_json(const NamedValues& values) {
  Json object = Json::object();
  for (const auto& [name, value] : values) object[name] = std::isfinite(value) ? Json(value) : Json(nullptr);
  return object;
}

}  // namespace

std::string history_line(const HistoryEntry& e) {
  Json line = Json::object();
  line["evaluation"] = e.evaluation;
  if (e.validates) line["validates"] = *e.validates;
  line["inputs"] = e.inputs;
  line["parameters"] = values_json(e.parameters);
  line["objectives"] = values_json(e.objectives);
  if (!e.metrics.empty()) line["metrics"] = values_json(e.metrics);
  return line.dump(-1, ' ', false, Json::error_handler_t::replace);
}

HistoryFile read_history(const std::filesystem::path& file) {
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return {};
  const common::TextFile read = common::read_text_file(file, common::kMaxRunsFileBytes, "tuning history");
  if (!read.ok()) {
    HistoryFile h;
    h.diagnostics.push_back(*read.error);
    return h;
  }
  return parse_history(read.text, file.string());
}

HistoryFile parse_history(std::string_view text, const std::string& file_name) {
  HistoryFile h;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) {  // cut short by a kill
      h.truncated_tail = true;
      break;
    }
    const std::string_view line = text.substr(start, end - start);
    const std::size_t line_start = start;
    h.complete_bytes = end + 1;
    start = end + 1;
    // A positioned error at `pointer` of this line (its member name, or the value).
    const common::JsonIndex index(line);
    const auto fail = [&](const std::string& pointer, const std::string& message, bool member = false) {
      const std::size_t offset = line_start + index.nearest_offset(pointer, member);
      h.diagnostics.push_back(common::diagnostic_at(text, file_name, offset, message, pointer));
    };
    auto parsed = common::detail::parse_json<Json>(line, file_name);
    if (!parsed.ok()) {
      common::Diagnostic d = *parsed.error;
      // Positions of the line's own document -> positions in the file.
      const common::SourcePosition at = common::position_of(text, line_start);
      if (d.line > 0) d.line += at.line - 1;
      d.source_line = std::string(at.line_text);
      h.diagnostics.push_back(std::move(d));
      break;
    }
    const Json& j = *parsed.document;
    if (!j.is_object()) {
      fail("",
           "expected a JSON object (an evaluation), found " + common::detail::describe_json_value(j, true));
      break;
    }
    HistoryEntry e;
    bool ok = true;
    for (const auto& [key, value] : j.items()) {
      const std::string pointer = common::json_pointer_join("", key);
      if (key == "evaluation" || key == "validates") {
        if (!value.is_number_unsigned()) {
          fail(pointer, "'" + key + "' must be a whole number >= 0, found " +
                            common::detail::describe_json_value(value, true));
          ok = false;
          break;
        }
        (key == "evaluation" ? e.evaluation : e.validates.emplace()) = value.get<std::size_t>();
      } else if (key == "inputs") {
        if (!value.is_string()) {
          fail(pointer, "'inputs' must be a string (the hash of the run's inputs)");
          ok = false;
          break;
        }
        e.inputs = value.get<std::string>();
      } else if (key == "parameters" || key == "objectives" || key == "metrics") {
        if (!value.is_object()) {
          fail(pointer, "'" + key + "' must be an object {\"name\": number, ...}, found " +
                            common::detail::describe_json_value(value, false));
          ok = false;
          break;
        }
        NamedValues& out = key == "parameters"   ? e.parameters
                           : key == "objectives" ? e.objectives
                                                 : e.metrics;
        for (const auto& [name, number] : value.items()) {
          if (number.is_number())
            out.emplace_back(name, number.get<double>());
          else if (number.is_null() && key != "parameters")
            out.emplace_back(name, std::nan(""));
          else {
            fail(common::json_pointer_join(pointer, name),
                 "'" + name + "' must be a number" + (key == "parameters" ? "" : " or null") + ", found " +
                     common::detail::describe_json_value(number, false));
            ok = false;
            break;
          }
        }
        if (!ok) break;
      } else {
        fail(pointer,
             "unknown key '" + key +
                 "' (an evaluation has evaluation, validates, inputs, parameters, "
                 "objectives, metrics)",
             true);
        ok = false;
        break;
      }
    }
    if (!ok) break;
    for (const char* required : {"evaluation", "inputs", "parameters", "objectives"})
      if (!j.contains(required)) {
        fail("", std::string("missing '") + required + "'");
        ok = false;
        break;
      }
    if (!ok) break;
    if (e.evaluation != h.entries.size()) {
      fail("/evaluation", "evaluation " + std::to_string(e.evaluation) + " where " +
                              std::to_string(h.entries.size()) +
                              " comes next (lines are numbered from 0 in order)");
      break;
    }
    h.entries.push_back(std::move(e));
  }
  return h;
}

}  // namespace fuzzynav::tune
