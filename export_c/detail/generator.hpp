// SPDX-License-Identifier: GPL-3.0-or-later
// The two evaluation generators (fuzzylite 6 semantics, MATLAB/Octave semantics) and what they
// share. Each writes the definitions a .c file needs before its evaluate function (term
// functions, sample tables) and the statements of `NAME_evaluate_state`, which has the
// parameters `state`, `inputs`, `outputs` and returns `status`. Private to export_c/.
#pragma once

#include <string>
#include <vector>

#include "export_c/detail/c_code.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::export_c::detail {

struct Evaluation {
  std::string preamble;            // preprocessor lines after #include <math.h> (SIMD headers)
  std::string definitions;         // static functions and tables, before the evaluate function
  std::vector<std::string> body;   // the statements of NAME_evaluate_state, unindented
  std::size_t stack_doubles = 0;   // an estimate of the locals (doubles) evaluate keeps on the stack
  std::vector<std::string> notes;  // what the generated code does differently from the plain loop
  bool keeps_outputs = false;      // a Function term reads output values: NAME_state keeps `last`
};

Evaluation fuzzylite_evaluation(const fuzzy::EngineModel& model, const Scalar& scalar, Helpers& helpers);
Evaluation matlab_evaluation(const fuzzy::EngineModel& model, const Scalar& scalar, Helpers& helpers);

// Shared pieces: the inputs' NaN check and lock-range (declaring x<i> for the used inputs).
std::vector<std::string> input_statements(const fuzzy::EngineModel& model, const std::vector<bool>& used,
                                          const Scalar& scalar, Helpers& helpers);
// "x<i>": the C variable of input i.
std::string input_variable(std::size_t i);
// Lines of a C comment block, each " * text", for a multi-line comment.
std::string indent_lines(const std::vector<std::string>& lines, const std::string& indent);

}  // namespace fuzzynav::export_c::detail
