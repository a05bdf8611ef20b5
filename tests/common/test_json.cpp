// SPDX-License-Identifier: GPL-3.0-or-later
// The shared JSON front end: the nesting guard, pointer -> offset/line:col, positioned errors.
#include <catch2/catch.hpp>

#include <string>

#include "common/detail/json.hpp"
#include "common/json.hpp"
#include "common/limits.hpp"

using fuzzynav::common::check_json_nesting;
using fuzzynav::common::find_excess_nesting;
using fuzzynav::common::JsonIndex;
using fuzzynav::common::kMaxJsonDepth;
using fuzzynav::common::detail::parse_json;

namespace {
std::string nested(int depth) { return std::string(depth, '[') + std::string(depth, ']'); }
std::string nested_objects(int depth) {
  std::string text;
  for (int i = 0; i < depth; ++i) text += "{\"a\":";
  text += "1";
  return text + std::string(depth, '}');
}
}  // namespace

TEST_CASE("json: the nesting limit is exact: the limit is accepted, one more level refused",
          "[common][json]") {
  REQUIRE(kMaxJsonDepth == 64);
  CHECK_FALSE(find_excess_nesting(nested(kMaxJsonDepth)));
  CHECK(find_excess_nesting(nested(kMaxJsonDepth + 1)) == static_cast<std::size_t>(kMaxJsonDepth));
  CHECK_FALSE(find_excess_nesting(nested_objects(kMaxJsonDepth)));
  // Objects and arrays count alike; "{"a":" is 5 bytes, the 65th '{' is at 5 * 64.
  CHECK(find_excess_nesting(nested_objects(kMaxJsonDepth + 1)) == 5u * 64u);
  CHECK(find_excess_nesting(nested(3), 2) == 2u);
  // Brackets in strings, escaped quotes included, do not count.
  CHECK_FALSE(find_excess_nesting("[\"" + std::string(1000, '[') + "\\\"" + std::string(1000, '{') + "\"]"));
  // Siblings do not add up: depth is nesting, not the number of brackets.
  std::string wide = "[";
  for (int i = 0; i < 1000; ++i) wide += nested(kMaxJsonDepth - 1) + ",";
  wide += "0]";
  CHECK_FALSE(find_excess_nesting(wide));

  // Through the parser: the limit parses, limit + 1 is one positioned error naming the limit.
  auto ok = parse_json<nlohmann::json>(nested(kMaxJsonDepth), "f.json");
  CHECK(ok.ok());
  auto deep = parse_json<nlohmann::json>("\n  " + nested(kMaxJsonDepth + 1), "f.json");
  REQUIRE_FALSE(deep.ok());
  CHECK(deep.error->file == "f.json");
  CHECK(deep.error->message == "JSON nested deeper than 64 levels (the limit)");
  CHECK(deep.error->line == 2);
  CHECK(deep.error->column == 3 + 64);
}

TEST_CASE("json: 100 000 levels are refused in linear time and constant memory", "[common][json]") {
  // nlohmann's dump() and the readers' walks recurse: this input used to overflow the stack.
  const std::string text = "{\"x\": " + nested(100'000) + "}";
  const auto d = check_json_nesting(text, "deep.json");
  REQUIRE(d);
  CHECK(d->column == 6 + 64);  // the document is level 1; the 64th '[' opens level 65
  CHECK_FALSE(parse_json<nlohmann::ordered_json>(text, "deep.json").ok());
  // The index alone (used only on text that parsed) stays iterative and linear on it too.
  const JsonIndex index(text);
  CHECK(index.size() == 100'001);  // the object and 100 000 arrays (no scalar inside)
  CHECK(index.value_offset("/x/0/0") == 8u);
}

TEST_CASE("json: a pointer maps to the line and column of its value on multi-line text", "[common][json]") {
  const std::string text =
      "{\n"
      "  \"a\": {\"b~c\": [10, {\"d/e\": \"x\"}],\n"
      "        \"f\": 1},\n"
      "  \"g\": \"\\\"}\",\n"
      "  \"h\\u00e9\": [true, null, -2.5e3]\n"
      "}\n";
  const JsonIndex index(text);
  const auto at = [&](const char* pointer) {
    const auto offset = index.value_offset(pointer);
    REQUIRE(offset);
    const auto p = fuzzynav::common::position_of(text, *offset);
    return std::to_string(p.line) + ":" + std::to_string(p.column);
  };
  CHECK(at("") == "1:1");
  CHECK(at("/a") == "2:8");
  CHECK(at("/a/b~0c") == "2:16");
  CHECK(at("/a/b~0c/0") == "2:17");
  CHECK(at("/a/b~0c/1/d~1e") == "2:29");
  CHECK(at("/a/f") == "3:14");
  CHECK(at("/g") == "4:8");
  CHECK(at("/h\xC3\xA9/2") == "5:27");  // a \u escape in a name matches its UTF-8 spelling
  const auto key = index.key_offset("/a/f");
  REQUIRE(key);
  CHECK(*key == text.find("\"f\""));
  CHECK_FALSE(index.key_offset(""));
  CHECK_FALSE(index.key_offset("/a/b~0c/0"));  // an array element has no name
  // Paths that are not there.
  CHECK_FALSE(index.value_offset("/zzz"));
  CHECK_FALSE(index.value_offset("/a/b~0c/7"));
  CHECK_FALSE(index.value_offset("/a/b~0c/01x"));
  CHECK_FALSE(index.value_offset("/g/0"));
  CHECK_FALSE(index.value_offset("a"));
  // The nearest existing prefix: a missing member is reported at its object.
  CHECK(index.nearest_offset("/a/missing/deeper") == *index.value_offset("/a"));
  CHECK(index.nearest_offset("/a/f", true) == *key);
  CHECK(index.nearest_offset("/nothing") == 0u);
}

TEST_CASE("json: repeated names: the last wins, every later use is listed", "[common][json]") {
  const std::string text = R"({"a": 1, "b": {"x": 1, "x": 2, "x": 3}, "a": 5})";
  const JsonIndex index(text);
  CHECK(index.value_offset("/a") == text.find("5"));
  CHECK(index.key_offset("/a") == text.rfind("\"a\""));
  CHECK(index.value_offset("/b/x") == text.find("3"));
  const auto duplicates = index.duplicate_keys();
  REQUIRE(duplicates.size() == 3);
  CHECK(duplicates[0] == std::pair<std::string, std::size_t>{"/b/x", text.find("\"x\": 2")});
  CHECK(duplicates[1] == std::pair<std::string, std::size_t>{"/b/x", text.find("\"x\": 3")});
  CHECK(duplicates[2] == std::pair<std::string, std::size_t>{"/a", text.rfind("\"a\"")});
}

TEST_CASE("json: malformed text never breaks the index", "[common][json]") {
  for (const std::string text :
       {"", "{", "[1,", "{\"a\"", "{\"a\":", "}}]]", "[1 2]", "{\"a\" 1}", "\"open"}) {
    const JsonIndex index(text);
    CHECK(index.nearest_offset("/a/0") <= text.size());
  }
}

TEST_CASE("json: syntax errors and numbers beyond a double are positioned diagnostics", "[common][json]") {
  const auto syntax = parse_json<nlohmann::json>("{\n  \"a\": [1,, 2]\n}", "s.json");
  REQUIRE_FALSE(syntax.ok());
  CHECK(syntax.error->line == 2);
  CHECK(syntax.error->column == 11);
  CHECK(syntax.error->message.rfind("invalid JSON: syntax error while parsing value", 0) == 0);
  CHECK(syntax.error->message.find("json.exception") == std::string::npos);
  CHECK(syntax.error->source_line == "  \"a\": [1,, 2]");

  // nlohmann says only "number overflow parsing '1e400'": the front end finds the number; the
  // same digits inside a string before it do not count.
  const std::string text = "{\"note\": \"1e400\",\n \"x\": [1, -1e400]}";
  const auto overflow = parse_json<nlohmann::ordered_json>(text, "o.json");
  REQUIRE_FALSE(overflow.ok());
  CHECK(overflow.error->line == 2);
  CHECK(overflow.error->column == 11);
  CHECK(overflow.error->message ==
        "invalid JSON: number overflow parsing '-1e400' (beyond the range of a double)");
  // Underflow is not an error (it reads as 0, as nlohmann reads it).
  const auto tiny = parse_json<nlohmann::json>("[1e-400]", "t.json");
  REQUIRE(tiny.ok());
  CHECK((*tiny.document)[0].get<double>() == 0.0);

  const auto empty = parse_json<nlohmann::json>("", "e.json");
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.error->line == 1);
  CHECK(empty.error->message.find("invalid JSON") == 0);
}

TEST_CASE("json: a key named twice in one object is an error at the second, in every reader",
          "[common][json]") {
  // nlohmann-json keeps the last of repeated names: a test condition or a setting written first
  // would be dropped without a word.
  const std::string text = "{\"expect\": {\"y\": \"<= 0\",\n  \"y\": \">= 0\"}, \"y\": 1}";
  const auto twice = parse_json<nlohmann::ordered_json>(text, "d.json");
  REQUIRE_FALSE(twice.ok());
  CHECK(twice.error->line == 2);
  CHECK(twice.error->column == 3);
  CHECK(twice.error->json_path == "/expect/y");
  CHECK(twice.error->message == "duplicate key \"y\" (a JSON object names each key once)");
  // The same name in different objects, or at different levels, is fine; so is a name that
  // differs only after decoding its escapes ("\u0061" is "a": a duplicate).
  CHECK(parse_json<nlohmann::json>("{\"a\": {\"a\": 1}, \"b\": [{\"a\": 1}, {\"a\": 2}]}", "ok.json").ok());
  const auto escaped = parse_json<nlohmann::json>("{\"a\": 1, \"\\u0061\": 2}", "e.json");
  REQUIRE_FALSE(escaped.ok());
  CHECK(escaped.error->column == 10);
  CHECK(escaped.error->json_path == "/a");
  // A reader that reports every duplicate itself (JSON rulebases) may keep them.
  CHECK(parse_json<nlohmann::json>(text, "d.json", fuzzynav::common::kMaxJsonDepth,
                                   fuzzynav::common::detail::DuplicateKeys::Keep)
            .ok());
  // Many members: the check is a hash set per open object, not a quadratic scan.
  std::string wide = "{";
  for (int i = 0; i < 200000; ++i) wide += (i ? ",\"k" : "\"k") + std::to_string(i) + "\":0";
  CHECK(parse_json<nlohmann::json>(wide + "}", "w.json").ok());
  const auto late = parse_json<nlohmann::json>(wide + ",\"k7\":1}", "w.json");
  REQUIRE_FALSE(late.ok());
  CHECK(late.error->json_path == "/k7");
}
