// SPDX-License-Identifier: GPL-3.0-or-later
// The body of the rulebase targets (FLL, JSON, .fis, FCL): parse, check the diagnostics, run
// the compiled engine, and convert to every format and back (what `fuzzynav convert` does).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "dsl/rulebase.hpp"
#include "fuzz/fuzz_support.hpp"

namespace fuzzynav::fuzz {

inline void fuzz_rulebase(const std::uint8_t* data, std::size_t size, dsl::Format format) {
  const std::string file = std::string("fuzz") + std::string(dsl::extension_of(format));
  const std::string_view text = as_text(data, size);
  const dsl::LoadResult loaded = dsl::parse_rulebase(text, format, file);
  check_diagnostics(loaded.diagnostics, file, text, loaded.model.has_value());
  if (!loaded.model) return;
  exercise_engine(*loaded.model);
  // A conversion is either refused with a reason or gives text the reader accepts again.
  for (const dsl::Format target : {dsl::Format::Fll, dsl::Format::Json, dsl::Format::Fis, dsl::Format::Fcl}) {
    const dsl::WriteResult written = dsl::write_rulebase(*loaded.model, target);
    if (!written.text) {
      FUZZ_CHECK(dsl::has_errors(written.diagnostics));
      continue;
    }
    const std::string again_file = std::string("again") + std::string(dsl::extension_of(target));
    const dsl::LoadResult again = dsl::parse_rulebase(*written.text, target, again_file);
    FUZZ_CHECK_MSG(again.model.has_value(),
                   "written:\n" + *written.text + "\nread back:\n" + dsl::format(again.diagnostics));
  }
}

}  // namespace fuzzynav::fuzz
