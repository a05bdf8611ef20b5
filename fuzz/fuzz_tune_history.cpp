// Fuzz target: the history.jsonl / validation.jsonl reader of `fuzzynav tune --resume`
// (tune::parse_history): every complete line an evaluation numbered in order, or a positioned
// diagnostic; what it accepts writes back as the same line.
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
  for (std::size_t k = 0; k < h.entries.size(); ++k) {
    FUZZ_CHECK(h.entries[k].evaluation == k);
    // A line written from an accepted entry reads back as the same entry.
    const std::string line = tune::history_line(h.entries[k]);
    const tune::HistoryFile again = tune::parse_history(line + "\n", "again.jsonl");
    FUZZ_CHECK_MSG(again.diagnostics.empty() && again.entries.size() == 1, line);
    if (k == 0) FUZZ_CHECK_MSG(tune::history_line(again.entries[0]) == line, line);
  }
  return 0;
}
