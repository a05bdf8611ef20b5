// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the history.jsonl / validation.jsonl reader of `fuzzynav tune --resume`
// (tune::parse_history): every complete line an evaluation numbered in order, or a positioned
// diagnostic; what it accepts writes back as the same lines.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "tune/history.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fuzzynav;
  const std::string_view text = fuzz::as_text(data, size);
  const tune::HistoryFile h = tune::parse_history(text, "fuzz.jsonl");
  fuzz::check_diagnostics(h.diagnostics, "fuzz.jsonl", text, h.diagnostics.empty());
  FUZZ_CHECK(h.complete_bytes <= text.size());
  // What it accepts writes back as the same lines, and those lines read back as the same
  // entries (numbered in order, so the whole prefix is re-read, not line by line).
  std::string written;
  for (std::size_t k = 0; k < h.entries.size(); ++k) {
    FUZZ_CHECK(h.entries[k].evaluation == k);
    written += tune::history_line(h.entries[k]);
    written += '\n';
  }
  const tune::HistoryFile again = tune::parse_history(written, "again.jsonl");
  FUZZ_CHECK_MSG(again.diagnostics.empty() && again.entries.size() == h.entries.size(), written);
  std::string rewritten;
  for (const tune::HistoryEntry& e : again.entries) {
    rewritten += tune::history_line(e);
    rewritten += '\n';
  }
  FUZZ_CHECK_MSG(rewritten == written, written);
  return 0;
}
