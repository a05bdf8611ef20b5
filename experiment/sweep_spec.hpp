// SPDX-License-Identifier: GPL-3.0-or-later
// What `fuzzynav sweep` varies (docs/benchmarks.md, "Sweeps"): `--set POINTERS=LIST` and
// `--scale POINTERS=LIST` options, their JSON pointers into the scenario, vehicle or navigator
// file, their value lists, and the grid the options span. Only the syntax lives here; whether a
// pointer exists in a file is checked when the sweep is planned (experiment/sweep.hpp).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace fuzzynav::experiment {

enum class SweepMode { Set, Scale };  // absolute values; factors of each pointer's own value

// The file a pointer points into: the resolved scenario (what `run --dump-scenario` prints), the
// vehicle file (`vehicle:`), or the navigator file (`navigator:`).
enum class SweepDocument { Scenario, Vehicle, Navigator };

struct SweepPointer {
  SweepDocument document = SweepDocument::Scenario;
  std::string pointer;  // RFC 6901, e.g. "/tire/longitudinal/B/value"
  // As written in records and reports: "/ground/mu", "vehicle:/tire/lateral/B/value".
  std::string text() const;
  friend bool operator==(const SweepPointer&, const SweepPointer&) = default;
};

// One value of a list: a number, or (with --set) true/false or a string.
using SweepValue = std::variant<double, bool, std::string>;
std::string value_text(const SweepValue& value);  // 0.1 -> "0.1" (shortest round trip), "rk4"

struct SweepList {
  std::vector<SweepValue> values;
  bool log = false;  // given as A:B:N:log: reports draw a log axis
};

struct SweepOption {
  SweepMode mode = SweepMode::Set;
  std::vector<SweepPointer> pointers;  // moved together
  SweepList list;
  std::string text;  // the option's value as given: "vehicle:/a,vehicle:/b=1,0.1"

  std::string flag() const { return mode == SweepMode::Set ? "--set" : "--scale"; }
  // A short name for column headers and axes: the pointers joined by '+', with "x " in front for
  // --scale (the values are factors): "x vehicle:/tire/longitudinal/B/value+vehicle:/...".
  std::string label() const;
  bool numeric() const;  // every value is a number
};

inline constexpr std::size_t kMaxSweepValues = 10'000;  // values in one list
inline constexpr std::size_t kMaxSweepPoints = 10'000;  // points of the grid
inline constexpr std::size_t kMaxSweepPointers = 100;   // pointers in one option

// LIST: `v1,v2,...`, `A:B:N` (N points from A to B, linear, both ends included) or `A:B:N:log`
// (geometric: A and B > 0). With `numbers_only` (--scale, and --mu) every value is a number;
// otherwise a value that is not a number is `true`, `false` or a string. Throws UsageError whose
// message starts with `context` (e.g. "--scale /ground/mu=...").
SweepList parse_sweep_list(std::string_view text, bool numbers_only, const std::string& context);

// `POINTERS=LIST` of --set or --scale: one or more comma-separated pointers, each optionally
// prefixed by `vehicle:` or `navigator:` (or `scenario:`), then '=' and the list. Throws
// UsageError naming the option and what is wrong.
SweepOption parse_sweep_option(std::string_view text, SweepMode mode);

// Refuses options that move the same pointer twice (UsageError naming it), and a grid of more
// than kMaxSweepPoints points.
void check_sweep_options(std::span<const SweepOption> options);

// The grid: every combination of the options' values, as indices into each option's list; the
// first option varies slowest, the last fastest (so runs.jsonl reads like nested loops).
std::vector<std::vector<std::size_t>> sweep_grid(std::span<const SweepOption> options);

}  // namespace fuzzynav::experiment
