// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the `fuzzynav eval --csv IN.csv` input reader.
//
// The reader is not a library function yet: it lives in apps/cmd_eval.cpp's anonymous
// namespace (run_csv, split_csv_line, parse_number). Until it is factored out, this target
// compiles that very file into itself and calls run_csv on the fuzzed bytes written to a
// temporary file, with the paper's rulebase; stdout is discarded. Only InputError (a
// diagnostic for the user) may come out of it.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "apps/cmd_eval.cpp"  // NOLINT(bugprone-suspicious-include): see above
#include "fuzz/fuzz_support.hpp"

#ifndef FUZZYNAV_SOURCE_DIR
#error "FUZZYNAV_SOURCE_DIR must name the source tree (for rulebases/rodic_mester.fll)"
#endif

namespace {

const fuzzynav::app::LoadedRulebase& rulebase() {
  static const fuzzynav::app::LoadedRulebase loaded = [] {
    std::ostringstream err;
    auto r = fuzzynav::app::load_rulebase_or_report(
        std::string(FUZZYNAV_SOURCE_DIR) + "/rulebases/rodic_mester.fll", err);
    if (!r) {
      std::fputs(err.str().c_str(), stderr);
      std::abort();
    }
    return *r;
  }();
  return loaded;
}

// The file run_csv reads: one per process, removed at exit.
struct TemporaryCsv {
  std::string path =
      (std::filesystem::temp_directory_path() / ("fuzzynav-fuzz-csv-" + std::to_string(::getpid()) + ".csv"))
          .string();
  ~TemporaryCsv() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

const std::string& csv_path() {
  static const TemporaryCsv file;
  return file.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fuzzynav::app;
  {
    std::ofstream out(csv_path(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    FUZZ_CHECK(static_cast<bool>(out));
  }
  EvalOptions options;
  options.rulebase = "rodic_mester.fll";
  options.csv = csv_path();
  std::ostringstream discarded;
  std::streambuf* const stdout_buffer = std::cout.rdbuf(discarded.rdbuf());
  try {
    const int status = run_csv(rulebase(), options);
    FUZZ_CHECK(status == kSuccess);
    // One header line, then one line per non-blank input row.
    FUZZ_CHECK(!discarded.str().empty() && discarded.str().back() == '\n');
  } catch (const InputError& e) {
    FUZZ_CHECK(!e.message.empty());
  }
  std::cout.rdbuf(stdout_buffer);
  return 0;
}
