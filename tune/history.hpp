// SPDX-License-Identifier: GPL-3.0-or-later
// history.jsonl and validation.jsonl of a tuning run (docs/tuning.md, schema
// docs/tune-history.schema.json): one JSON object per line, one line per objective evaluation
// (validation.jsonl: per validation check), appended as the search goes, each line one write(2)
// so that a kill leaves at most a truncated last line.
//
//   {"evaluation":0,"inputs":"9f2c...","parameters":{"speed.HIGH.mean":1.3,...},
//    "objectives":{"trip_time_s":31.2},"metrics":{"score":0.23,"success":0.475,...}}
//
// `parameters` are the free parameters' values, `objectives` the objective values (natural
// units, null for an undefined one), `metrics` other values measured with them, `inputs` a hash
// of everything the search depends on (rulebase, space, objectives, method, seed, budget, data
// or suite): --resume refuses lines made from other inputs. validation.jsonl lines carry
// `validates`: the training evaluation whose candidate was checked.
//
// --resume replays the (deterministic) search and takes each evaluation it has already made from
// the file instead of making it again, so the result is what an uninterrupted run gives.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/diagnostic.hpp"

namespace fuzzynav::tune {

using NamedValues = std::vector<std::pair<std::string, double>>;  // NaN: null

struct HistoryEntry {
  std::size_t evaluation = 0;
  std::string inputs;
  NamedValues parameters;
  NamedValues objectives;
  NamedValues metrics;
  std::optional<std::size_t> validates;  // validation.jsonl only
};

// The line (no newline). Numbers in the shortest form that reads back as the same double.
std::string history_line(const HistoryEntry& entry);

struct HistoryFile {
  std::vector<HistoryEntry> entries;
  std::vector<common::Diagnostic> diagnostics;  // FILE:LINE:COL for a line that is not an entry
  bool truncated_tail = false;                  // a last line without its newline (ignored)
  std::uintmax_t complete_bytes = 0;            // where that line starts
};

// A missing file is an empty history. Each complete line must be an entry, numbered from 0 in
// order ("evaluation" of line k is k - 1); validation files number their checks the same way.
HistoryFile read_history(const std::filesystem::path& file);
HistoryFile parse_history(std::string_view text, const std::string& file_name);

}  // namespace fuzzynav::tune
