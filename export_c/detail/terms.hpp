// SPDX-License-Identifier: GPL-3.0-or-later
// Membership functions of single terms as C functions with every parameter folded into a
// constant: fuzzylite 6's definitions (fuzzy_engine/detail/term_membership.hpp), fuzzylite's
// Tsukamoto values (fuzzy_engine/membership.cpp), and the Octave toolkit's MF formulas
// (fuzzy_engine/matlab.cpp) for MATLAB semantics. Each function performs the same floating-point
// operations in the same order as the engine, so it returns the same value. Private to export_c/.
#pragma once

#include <string>
#include <vector>

#include "export_c/detail/c_code.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::export_c::detail {

// The term as FLL writes it ("Gaussian 0.000 0.350" with every parameter exact), for comments.
std::string term_text(const fuzzy::TermShape& shape);

// `static T NAME(T x)`: fuzzylite's membership of x in `shape` (any type but Constant and
// Linear, which are values: see term_value). `comment` heads the function.
std::string membership_function(const fuzzy::TermShape& shape, const std::string& name,
                                const std::string& comment, const Scalar& scalar, Helpers& helpers);

// The value of a Constant term, or of a Linear term over the C variables `inputs` (the
// engine's input values in model order, after lock-range): an expression.
std::string term_value(const fuzzy::TermShape& shape, const std::vector<std::string>& inputs,
                       const Scalar& scalar);

// Whether fuzzylite treats the type as monotonic (its Tsukamoto value is not the membership).
bool has_tsukamoto_formula(const fuzzy::TermShape& shape);

// `static T NAME(T w)`: fuzzylite's Tsukamoto value of a monotonic term activated to w
// (`membership` names the term's membership function, which SShape, ZShape and Concave call;
// minimum and maximum are the output's range).
std::string tsukamoto_function(const fuzzy::TermShape& shape, const std::string& name,
                               const std::string& membership, double minimum, double maximum,
                               const std::string& comment, const Scalar& scalar, Helpers& helpers);

// `static T NAME(T x)`: the Octave toolkit's MF formula for the type the shape stands for
// (trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, smf, zmf, pimf);
// fuzzylite's definition for the types a .fis cannot express. Not Constant and Linear.
std::string matlab_membership_function(const fuzzy::TermShape& shape, const std::string& name,
                                       const std::string& comment, const Scalar& scalar, Helpers& helpers);

}  // namespace fuzzynav::export_c::detail
