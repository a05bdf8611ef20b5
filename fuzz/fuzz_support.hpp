// SPDX-License-Identifier: GPL-3.0-or-later
// What every fuzz target shares: the bytes as text, invariant checks that abort (so libFuzzer
// keeps the input as a crash), and the checks every reader's diagnostics must pass.
//
// Each target defines LLVMFuzzerTestOneInput. The same source is linked either with libFuzzer
// (the `fuzz` preset, clang, -fsanitize=fuzzer,address,undefined) or with fuzz/replay_main.cpp
// (the normal builds: ctest replays the seed corpus and tests/regressions/<target>/).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Prints which invariant failed and aborts (a crash for libFuzzer and for the replay driver).
[[noreturn]] void invariant_failed(const char* condition, const char* file, int line,
                                   std::string_view detail);

#define FUZZ_CHECK(condition)         \
  ((condition) ? static_cast<void>(0) \
               : ::fuzzynav::fuzz::invariant_failed(#condition, __FILE__, __LINE__, {}))
#define FUZZ_CHECK_MSG(condition, detail) \
  ((condition) ? static_cast<void>(0)     \
               : ::fuzzynav::fuzz::invariant_failed(#condition, __FILE__, __LINE__, (detail)))

// What every reader promises about its diagnostics on any input: each names `file`, has a
// message, a line within the text (or 0) and a column >= 0; formatting them works; and a
// result is either a value with no error or no value with at least one error.
void check_diagnostics(std::span<const dsl::Diagnostic> diagnostics, std::string_view file,
                       std::string_view text, bool has_value);

// Compiles `model` with the native engine (a CompileError is an accepted outcome: commands
// report it) and evaluates it at a few inputs per variable (range ends, midpoint, outside,
// NaN), with and without the trace. Nothing may crash, hang or throw anything else.
void exercise_engine(const fuzzy::EngineModel& model);

}  // namespace fuzzynav::fuzz
