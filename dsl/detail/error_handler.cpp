// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/error_handler.hpp"

#include "dsl/diagnostic.hpp"

namespace fuzzynav::dsl::detail {

void ErrorHandler::expected(Iterator where, const std::string& what) {
  Iterator at = where;
  while (at != last_ && (*at == ' ' || *at == '\t' || *at == '\r')) ++at;
  std::string found;
  if (at == last_ || *at == '\n' || *at == '#') {
    found = end_name_;
  } else {
    Iterator end = at;
    while (end != last_ && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n') ++end;
    found = quote_token(std::string_view(at, static_cast<std::size_t>(end - at)));
  }
  // X3 names a literal by quoting it ('x'); our named rules already read as prose.
  std::string message = "expected " + what + ", found " + found;
  std::size_t offset = static_cast<std::size_t>(at - first_);
  // A misspelt 'and'/'or' between two propositions ("x is FAR adn y is NEAR") is read as the term
  // after a hedge ("FAR" taken for a hedge, "adn" for the term), so the parse fails one word
  // later, at 'y'. Point at the word before instead when it looks like a misspelt keyword.
  if (what.find("'then'") != std::string::npos) {
    Iterator end = where;
    while (end != first_ && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r')) --end;
    Iterator begin = end;
    while (begin != first_ && begin[-1] != ' ' && begin[-1] != '\t' && begin[-1] != '\n' && begin[-1] != '(')
      --begin;
    const std::string_view previous(begin, static_cast<std::size_t>(end - begin));
    static constexpr std::string_view kKeywords[] = {"and", "or", "then", "with"};
    const std::string near = previous.size() >= 2 ? closest_name(previous, kKeywords) : std::string();
    if (!near.empty() && near != previous) {
      message += "; is " + quote_token(previous) + " a misspelt '" + near + "'?";
      offset = static_cast<std::size_t>(begin - first_);
    }
  }
  errors_.push_back({offset, message});
}

}  // namespace fuzzynav::dsl::detail
