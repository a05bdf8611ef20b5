// SPDX-License-Identifier: GPL-3.0-or-later
// The input limits every reader shares (issue 10; the table is in docs/architecture.md). One
// place, so a rulebase, a vehicle file, a suite and a test-mf expectations file are refused at
// the same size and the same JSON depth, with the same message.
#pragma once

#include <cstddef>

namespace fuzzynav::common {

// Text files a user writes by hand: rulebases (dsl::kMaxFileBytes is this), vehicle
// files, test-mf expectations, suites, bench manifests (bench.json). A few kilobytes in practice.
inline constexpr std::size_t kMaxTextFileBytes = 16u << 20;  // 16 MiB

// runs.jsonl, written by `fuzzynav bench`: one line of about 500 bytes per run; the largest suite
// (sim::kMaxSuiteWorlds = 100 000 worlds) times 2 controllers times a few mu values stays below.
inline constexpr std::size_t kMaxRunsFileBytes = 1u << 30;  // 1 GiB

// Nesting of JSON arrays and objects, in every JSON reader (rulebases, scenarios, vehicles,
// suites, expectations, bench.json, each runs.jsonl line). The formats need at most 6 levels;
// the free "metadata"/"properties" objects get the rest. Checked before nlohmann-json parses:
// its writers (dump) and the readers' own walks recurse on nesting.
inline constexpr int kMaxJsonDepth = 64;

}  // namespace fuzzynav::common
