// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/sweep_spec.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "experiment/records.hpp"
#include "experiment/usage_error.hpp"

namespace fuzzynav::experiment {

namespace {

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

// A whole-string finite number ("1", "-2.5", "1e-3", "+0.5"); nothing else.
std::optional<double> number_of(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

}  // namespace

std::string SweepPointer::text() const {
  switch (document) {
    case SweepDocument::Vehicle:
      return "vehicle:" + pointer;
    case SweepDocument::Navigator:
      return "navigator:" + pointer;
    case SweepDocument::Scenario:
      break;
  }
  return pointer;
}

std::string value_text(const SweepValue& value) {
  if (const double* number = std::get_if<double>(&value)) return mu_text(*number);
  if (const bool* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  return std::get<std::string>(value);
}

std::string SweepOption::label() const {
  std::string text = mode == SweepMode::Scale ? "x " : "";
  for (std::size_t i = 0; i < pointers.size(); ++i) text += (i ? "+" : "") + pointers[i].text();
  return text;
}

bool SweepOption::numeric() const {
  for (const SweepValue& v : list.values)
    if (!std::holds_alternative<double>(v)) return false;
  return !list.values.empty();
}

SweepList parse_sweep_list(std::string_view text, bool numbers_only, const std::string& context) {
  const auto fail = [&](const std::string& why) -> SweepList { throw UsageError(context + ": " + why); };
  text = trimmed(text);
  if (text.empty()) return fail("the list of values is empty");
  SweepList list;
  if (text.find(',') == std::string_view::npos && text.find(':') != std::string_view::npos) {
    // A:B:N or A:B:N:log
    const std::vector<std::string_view> parts = split(text, ':');
    const bool log = parts.size() == 4 && trimmed(parts[3]) == "log";
    if (parts.size() != 3 && !log) return fail("a range is A:B:N or A:B:N:log, got " + quoted(text));
    const std::optional<double> a = number_of(trimmed(parts[0])), b = number_of(trimmed(parts[1]));
    if (!a || !b) return fail("a range's ends must be numbers, got " + quoted(text));
    const std::string_view count_text = trimmed(parts[2]);
    unsigned long long n = 0;
    const auto [end, error] = std::from_chars(count_text.data(), count_text.data() + count_text.size(), n);
    if (error != std::errc() || end != count_text.data() + count_text.size() || n < 1 || n > kMaxSweepValues)
      return fail("a range's N must be a whole number from 1 to " + std::to_string(kMaxSweepValues) +
                  ", got " + quoted(count_text));
    if (log && !(*a > 0.0 && *b > 0.0)) return fail("a log range needs ends > 0, got " + quoted(text));
    list.log = log;
    for (unsigned long long i = 0; i < n; ++i) {
      // Both ends exactly as given; interior points linear or geometric.
      const double t = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
      double v = i == 0 ? *a : (i + 1 == n ? *b : 0.0);
      if (i != 0 && i + 1 != n)
        v = log ? std::exp(std::log(*a) + t * (std::log(*b) - std::log(*a))) : *a + t * (*b - *a);
      list.values.emplace_back(std::in_place_index<0>, v);
    }
    return list;
  }
  const std::vector<std::string_view> items = split(text, ',');
  if (items.size() > kMaxSweepValues)
    return fail("more than " + std::to_string(kMaxSweepValues) + " values in one list");
  for (const std::string_view raw : items) {
    const std::string_view item = trimmed(raw);
    if (item.empty()) return fail("an empty value in " + quoted(text));
    if (const std::optional<double> number = number_of(item)) {
      list.values.emplace_back(std::in_place_index<0>, *number);
      continue;
    }
    if (numbers_only)
      return fail(
          "values must be numbers, got " + quoted(item) +
          (item.find(':') != std::string_view::npos ? " (a range A:B:N stands alone, without commas)" : ""));
    if (item == "true" || item == "false")
      list.values.emplace_back(std::in_place_index<1>, item == "true");
    else
      list.values.emplace_back(std::in_place_index<2>, item);
  }
  return list;
}

SweepOption parse_sweep_option(std::string_view text, SweepMode mode) {
  SweepOption option;
  option.mode = mode;
  option.text = std::string(text);
  const std::string context = option.flag() + " " + quoted(text);
  const std::size_t equals = text.rfind('=');
  if (equals == std::string_view::npos)
    throw UsageError(
        context + ": expected POINTERS=LIST, e.g. " + option.flag() +
        (mode == SweepMode::Set ? " /ground/mu=0.3,0.5" : " vehicle:/tire/lateral/B/value=1,0.1"));
  const std::vector<std::string_view> pointers = split(text.substr(0, equals), ',');
  if (pointers.size() > kMaxSweepPointers)
    throw UsageError(context + ": more than " + std::to_string(kMaxSweepPointers) +
                     " pointers in one option");
  for (const std::string_view raw : pointers) {
    std::string_view item = trimmed(raw);
    SweepPointer p;
    for (const auto& [prefix, document] :
         {std::pair{std::string_view("vehicle:"), SweepDocument::Vehicle},
          std::pair{std::string_view("navigator:"), SweepDocument::Navigator},
          std::pair{std::string_view("scenario:"), SweepDocument::Scenario}})
      if (item.substr(0, prefix.size()) == prefix) {
        p.document = document;
        item.remove_prefix(prefix.size());
        break;
      }
    if (item.empty() || item.front() != '/')
      throw UsageError(
          context + ": " + quoted(raw) +
          " is not a JSON pointer: it starts with '/' (e.g. /ground/mu, vehicle:/inertia/mass/value)");
    // RFC 6901: '~' only in the escapes ~0 ('~') and ~1 ('/').
    for (std::size_t i = 0; i < item.size(); ++i)
      if (item[i] == '~' && (i + 1 >= item.size() || (item[i + 1] != '0' && item[i + 1] != '1')))
        throw UsageError(context + ": " + quoted(raw) +
                         " is not a JSON pointer: '~' must be followed by 0 or 1");
    p.pointer = std::string(item);
    option.pointers.push_back(std::move(p));
  }
  option.list = parse_sweep_list(text.substr(equals + 1), mode == SweepMode::Scale, context);
  return option;
}

void check_sweep_options(std::span<const SweepOption> options) {
  std::vector<const SweepPointer*> seen;
  for (const SweepOption& option : options)
    for (const SweepPointer& p : option.pointers) {
      for (const SweepPointer* other : seen)
        if (*other == p)
          throw UsageError(option.flag() + ": " + p.text() + " is moved by two options (or twice)");
      seen.push_back(&p);
    }
  std::size_t points = 1;
  for (const SweepOption& option : options) {
    if (option.list.values.empty()) continue;
    if (points > kMaxSweepPoints / option.list.values.size())
      throw UsageError("the options span more than " + std::to_string(kMaxSweepPoints) +
                       " points (the product of their list lengths): sweep fewer values");
    points *= option.list.values.size();
  }
}

std::vector<std::vector<std::size_t>> sweep_grid(std::span<const SweepOption> options) {
  check_sweep_options(options);
  std::vector<std::vector<std::size_t>> grid;
  std::vector<std::size_t> index(options.size(), 0);
  for (const SweepOption& option : options)
    if (option.list.values.empty()) return grid;
  for (;;) {
    grid.push_back(index);
    // An odometer: the last option turns fastest.
    std::size_t k = options.size();
    while (k > 0) {
      --k;
      if (++index[k] < options[k].list.values.size()) break;
      index[k] = 0;
      if (k == 0) return grid;
    }
    if (options.empty()) return grid;
  }
}

}  // namespace fuzzynav::experiment
