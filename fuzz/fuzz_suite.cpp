// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the benchmark suite reader (sim::parse_suite, scenarios/suites/*.json), and what
// `fuzzynav bench` does first with an accepted suite: count its worlds and list their ids.
// (Worlds are not generated here: a generator may legitimately take longer than the fuzzer's
// 1 s per input; the generators are exercised by the soak test.)
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "sim/suite.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fuzzynav;
  const std::string_view text = fuzz::as_text(data, size);
  const sim::SuiteLoad loaded = sim::parse_suite(text, "fuzz.json", "/fuzz-base");
  fuzz::check_diagnostics(loaded.diagnostics, "fuzz.json", text, loaded.suite.has_value());
  if (!loaded.suite) return 0;
  const sim::Suite& suite = *loaded.suite;
  FUZZ_CHECK(suite.world_count() <= sim::kMaxSuiteWorlds);
  const auto ids = sim::suite_world_ids(suite);
  FUZZ_CHECK(ids.size() == suite.world_count());
  // Ids name runs in runs.jsonl (--resume, bench-merge): they must be unique.
  FUZZ_CHECK(std::set<std::string>(ids.begin(), ids.end()).size() == ids.size());
  return 0;
}
