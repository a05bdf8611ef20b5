// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: what `fuzzynav sweep` reads from its command line (experiment/sweep_spec.hpp):
// --set / --scale POINTERS=LIST options, LIST on its own (--mu), and the grid of two options;
// and one runs.jsonl line as --resume, bench-merge and bench-diff read it. A bad text must be a
// UsageError (a message) or a refused record, never a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "experiment/records.hpp"
#include "experiment/sweep_spec.hpp"
#include "experiment/usage_error.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fuzzynav::experiment;
  const std::string_view text = fuzzynav::fuzz::as_text(data, size);
  std::vector<SweepOption> options;
  for (const SweepMode mode : {SweepMode::Set, SweepMode::Scale}) {
    try {
      SweepOption option = parse_sweep_option(text, mode);
      FUZZ_CHECK(!option.pointers.empty() && option.pointers.size() <= kMaxSweepPointers);
      FUZZ_CHECK(!option.list.values.empty() && option.list.values.size() <= kMaxSweepValues);
      for (const SweepPointer& p : option.pointers)
        FUZZ_CHECK(!p.pointer.empty() && p.pointer.front() == '/');
      if (mode == SweepMode::Scale) FUZZ_CHECK(option.numeric());
      for (const SweepValue& v : option.list.values) FUZZ_CHECK(!value_text(v).empty());
      options.push_back(std::move(option));
    } catch (const UsageError& e) {
      FUZZ_CHECK(std::string(e.what()).rfind(mode == SweepMode::Set ? "--set " : "--scale ", 0) == 0);
    }
  }
  try {
    const SweepList list = parse_sweep_list(text, true, "--mu");
    FUZZ_CHECK(!list.values.empty() && list.values.size() <= kMaxSweepValues);
  } catch (const UsageError&) {}
  // Two options moving the same pointers are refused; a single one spans its list.
  if (options.size() == 2) {
    try {
      check_sweep_options(options);
      FUZZ_CHECK(false);  // the same pointers twice
    } catch (const UsageError&) {}
    // One option may list the same pointer twice ("P,P=..."): refused with a message that names
    // its flag, as `fuzzynav sweep` refuses it (exit 2). (Only the message's start is checked: a
    // pointer with a NUL byte ends e.what() early.)
    try {
      const std::vector<std::vector<std::size_t>> grid =
          sweep_grid(std::vector<SweepOption>{options.front()});
      FUZZ_CHECK(grid.size() == options.front().list.values.size());
    } catch (const UsageError& e) {
      FUZZ_CHECK(std::string(e.what()).rfind(options.front().flag() + ": ", 0) == 0);
    }
  }
  std::string reason;
  if (const auto record = parse_run_record(text, reason)) {
    FUZZ_CHECK(!record->world.empty());
    FUZZ_CHECK(!comparable_record(text).empty());
  } else {
    FUZZ_CHECK(!reason.empty());
  }
  return 0;
}
