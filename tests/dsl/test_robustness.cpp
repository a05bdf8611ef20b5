// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input never crashes a reader: every valid test file, truncated at many places and with
// random bytes changed (a fixed seed), in each format, gives a model or errors, never an
// exception, and never a model next to an error. (Run under the asan preset for memory errors.)
#include <catch2/catch.hpp>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "dsl/rulebase.hpp"
#include "model_compare.hpp"

namespace {
using namespace fuzzynav;
namespace fs = std::filesystem;

std::vector<fs::path> inputs() {
  std::vector<fs::path> files;
  for (const char* directory : {"/rulebases", "/tests/dsl/data/valid", "/tests/dsl/data/fis"})
    for (const auto& entry : fs::directory_iterator(std::string(FUZZYNAV_SOURCE_DIR) + directory))
      if (dsl::format_from_extension(entry.path()) &&
          entry.path().string().find(".expect") == std::string::npos)
        files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

void check(const std::string& text, dsl::Format format) {
  dsl::LoadResult result;
  REQUIRE_NOTHROW(result = dsl::parse_rulebase(text, format, "mutated"));
  CHECK(result.model.has_value() != dsl::has_errors(result.diagnostics));
  for (const auto& d : result.diagnostics) CHECK_NOTHROW(dsl::format(d));
  if (result.model)
    for (dsl::Format to : {dsl::Format::Fll, dsl::Format::Json, dsl::Format::Fis})
      CHECK_NOTHROW(dsl::write_rulebase(*result.model, to));
}
}  // namespace

TEST_CASE("robustness: truncated and mutated files give diagnostics, not crashes", "[robustness]") {
  std::mt19937 random(20240611);
  static constexpr char kBytes[] = "\0\x01\t\n\r #%:=[](),'\"{}.-0123456789aznEe\xC3\xA9\xFF";
  const std::string bytes(kBytes, sizeof kBytes - 1);  // with its NUL
  for (const fs::path& path : inputs()) {
    const std::string original = test::read_file(path.string());
    // The same text read as every format, too: a JSON reader fed FLL must cope.
    for (dsl::Format format : {dsl::Format::Fll, dsl::Format::Json, dsl::Format::Fis}) {
      INFO(path.filename().string() << " as " << dsl::name_of(format));
      for (int cut = 0; cut < 40; ++cut) check(original.substr(0, original.size() * cut / 40), format);
      for (int trial = 0; trial < 60; ++trial) {
        std::string text = original;
        const int changes = 1 + static_cast<int>(random() % 4);
        for (int c = 0; c < changes && !text.empty(); ++c) {
          const std::size_t at = random() % text.size();
          const char b = bytes[random() % (bytes.size())];
          switch (random() % 3) {
            case 0:
              text[at] = b;
              break;
            case 1:
              text.insert(text.begin() + static_cast<std::ptrdiff_t>(at), b);
              break;
            default:
              text.erase(at, 1 + random() % 8);
              break;
          }
        }
        check(text, format);
      }
    }
  }
}
