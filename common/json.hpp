// SPDX-License-Identifier: GPL-3.0-or-later
// The JSON front end every reader shares, without nlohmann-json in this header: the nesting
// guard that runs before parsing, and the index that maps a JSON pointer to where its value is
// written (line and column for diagnostics about an already-parsed document). Parsing itself
// (nlohmann-json, with this guard and positioned errors) is common/detail/json.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/diagnostic.hpp"
#include "common/limits.hpp"

namespace fuzzynav::common {

// Byte offset of the first '[' or '{' that opens a level deeper than `max_depth` (the document's
// own brackets are level 1; brackets inside strings do not count), or nullopt. One pass, no
// allocation: safe on any text, valid JSON or not.
std::optional<std::size_t> find_excess_nesting(std::string_view text, int max_depth = kMaxJsonDepth);

// The error for text nested deeper than `max_depth`, at the first bracket beyond it, or nullopt.
// "JSON nested deeper than 64 levels (the limit)".
std::optional<Diagnostic> check_json_nesting(std::string_view text, const std::string& file,
                                             int max_depth = kMaxJsonDepth);

// "a/b" -> "a~1b", "~" -> "~0" (RFC 6901), and pointer + "/" + that token.
std::string json_pointer_token(std::string_view key);
std::string json_pointer_join(std::string_view pointer, std::string_view key);
std::string json_pointer_join(std::string_view pointer, std::size_t index);

// Where every value of a JSON text starts. Built in one iterative pass (no recursion, memory
// linear in the number of values: 28 bytes per value plus 4 per array element or member), for
// text that parsed; on malformed text it indexes what it could read and never fails. Keeps a
// view of `text`: the text must outlive the index.
class JsonIndex {
 public:
  JsonIndex() = default;
  explicit JsonIndex(std::string_view text);

  // Byte offset of the value at `pointer` (RFC 6901; "" is the whole document), nullopt when
  // the path does not exist. Where an object repeats a name, the last one wins (as in the
  // parser).
  std::optional<std::size_t> value_offset(std::string_view pointer) const;
  // Byte offset of the member name (its opening quote) of the object member at `pointer`.
  std::optional<std::size_t> key_offset(std::string_view pointer) const;
  // The offset of `pointer`, or of its longest prefix that exists (a missing member is
  // reported at its parent object): the member name when `member_name` and the whole pointer
  // exists, else the value. 0 for an empty index.
  std::size_t nearest_offset(std::string_view pointer, bool member_name = false) const;

  // Every repeated member name after its first use in the same object: its pointer and the
  // offset of the repeated name, in document order (at most kMaxDuplicates).
  static constexpr std::size_t kMaxDuplicates = 1000;
  std::vector<std::pair<std::string, std::size_t>> duplicate_keys() const;

  std::size_t size() const { return nodes_.size(); }

 private:
  enum class Kind : std::uint8_t { Scalar, Array, Object };
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  struct Node {
    std::uint32_t offset = 0;
    std::uint32_t key_offset = kNone;  // opening quote of the member name (object members)
    std::uint32_t key_length = 0;      // of the name token, quotes included
    std::uint32_t parent = kNone;
    std::uint32_t first_child = 0;  // into children_
    std::uint32_t child_count = 0;
    Kind kind = Kind::Scalar;
  };
  std::optional<std::uint32_t> find(std::string_view pointer) const;
  std::string key_of(const Node& node) const;
  bool key_equals(const Node& node, std::string_view key) const;
  std::string pointer_of(std::uint32_t node) const;

  std::string_view text_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> children_;
};

}  // namespace fuzzynav::common
