// SPDX-License-Identifier: GPL-3.0-or-later
// A rulebase compiled to dependency-free C99 (`fuzzynav export c`, docs/export-c.md).
//
//   export_c::Options options;
//   options.name = "navigator";                        // C identifier: navigator.h, navigator_evaluate
//   options.source_file = "rulebases/rodic_mester.fll";  // recorded in the header
//   const export_c::CFiles files = export_c::generate(model, options);  // throws, see below
//   // files.header ("navigator.h") and files.source ("navigator.c")
//
// The generated code computes what the engine (fuzzy_engine/) computes, under the model's
// semantics (fuzzylite 6, or MATLAB/Octave evalfis for models read from .fis files), with every
// parameter folded into a constant, the rules unrolled and the output terms sampled at
// generation time where the engine samples them. It needs only libm: no allocation, no I/O, no
// mutable globals; it is reentrant. The header declares
//
//   #define NAME_INPUT_COUNT n  /  #define NAME_OUTPUT_COUNT m   (NAME in upper case)
//   int NAME_evaluate(const double inputs[NAME_INPUT_COUNT], double outputs[NAME_OUTPUT_COUNT]);
//   typedef struct NAME_state NAME_state;   void NAME_init(NAME_state *state);
//   int NAME_evaluate_state(NAME_state *state, const double inputs[...], double outputs[...]);
//
// (the _state form keeps fuzzylite's lock-previous values from one call to the next), plus the
// names and ranges of the variables as static const tables.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::export_c {

enum class Precision {
  Double,  // the engine's arithmetic: agrees with it to ~1e-15
  Float    // single precision everywhere (docs/export-c.md: its measured accuracy)
};

struct Options {
  std::string name = "rulebase";  // a C identifier (is_c_identifier); prefixes every symbol
  Precision precision = Precision::Double;
  std::string source_file;  // the rulebase's path, for the header's comments and NAME_source_file
  std::string generator = "fuzzynav export c";  // who wrote the files (a comment in both)
};

struct CFiles {
  std::string header_name;  // NAME.h
  std::string header;
  std::string source_name;  // NAME.c (includes "NAME.h")
  std::string source;
};

// What cannot be exported: a name that is not a usable C identifier, a rulebase without inputs
// or outputs (C has no zero-length arrays). A model the engine itself refuses raises
// fuzzy::CompileError instead (generate() compiles the model first).
struct ExportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

CFiles generate(const fuzzy::EngineModel& model, const Options& options);

// Whether `name` can prefix the generated symbols: [A-Za-z][A-Za-z0-9_]*, at most 48
// characters, not a C keyword, not reserved (no "__", no leading underscore).
bool is_c_identifier(std::string_view name);

// `text` (a file's stem) made such an identifier: every other character becomes '_', a leading
// digit or underscore gets "rb_" before it, a keyword gets "_rb" after it, "rulebase" if empty.
std::string c_identifier(std::string_view text);

}  // namespace fuzzynav::export_c
