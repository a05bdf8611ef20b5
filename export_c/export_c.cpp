// SPDX-License-Identifier: GPL-3.0-or-later
#include "export_c/export_c.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <variant>

#include "export_c/detail/c_code.hpp"
#include "export_c/detail/generator.hpp"
#include "fuzzy_engine/engine.hpp"

namespace fuzzynav::export_c {
namespace {

using detail::comment_text;
using detail::string_literal;

// C99's keywords, and the C11/C23 ones a newer compiler also refuses as names.
constexpr std::array<std::string_view, 44> kKeywords = {
    "auto",   "break",    "case",     "char",     "const",  "continue", "default",   "do",           "double",
    "else",   "enum",     "extern",   "float",    "for",    "goto",     "if",        "inline",       "int",
    "long",   "register", "restrict", "return",   "short",  "signed",   "sizeof",    "static",       "struct",
    "switch", "typedef",  "union",    "unsigned", "void",   "volatile", "while",     "bool",         "true",
    "false",  "alignas",  "alignof",  "nullptr",  "typeof", "noreturn", "constexpr", "static_assert"};

constexpr std::size_t kMaxNameLength = 48;

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string shortest(double v) {
  char buffer[64];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, written.ptr);
}

// A list in a comment: "  i: name [min, max]  description".
std::vector<std::string> variable_lines(const std::vector<std::string>& names,
                                        const std::vector<double>& minimum,
                                        const std::vector<double>& maximum,
                                        const std::vector<std::string>& notes) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string range = "[" + shortest(minimum[i]) + ", " + shortest(maximum[i]) + "]";
    lines.push_back("   " + std::to_string(i) + ": " + comment_text(names[i]) + " " + range +
                    (notes[i].empty() ? "" : "  " + comment_text(notes[i])));
  }
  return lines;
}

std::string semantics_text(fuzzy::Semantics semantics) {
  return semantics == fuzzy::Semantics::Matlab ? "MATLAB/Octave evalfis (fuzzy-logic-toolkit 0.4.6)"
                                               : "fuzzylite 6";
}

}  // namespace

bool is_c_identifier(std::string_view name) {
  if (name.empty() || name.size() > kMaxNameLength) return false;
  if (!std::isalpha(static_cast<unsigned char>(name[0]))) return false;  // no leading digit or '_'
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_') || static_cast<unsigned char>(c) > 0x7f)
      return false;
  if (name.find("__") != std::string_view::npos) return false;
  return std::find(kKeywords.begin(), kKeywords.end(), name) == kKeywords.end();
}

std::string c_identifier(std::string_view text) {
  std::string name;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    name += u < 0x80 && std::isalnum(u) ? c : '_';
  }
  // No "__" (reserved): collapse runs of underscores.
  std::string collapsed;
  for (char c : name)
    if (!(c == '_' && !collapsed.empty() && collapsed.back() == '_')) collapsed += c;
  name = collapsed;
  if (name.empty() || name == "_") return "rulebase";
  if (!std::isalpha(static_cast<unsigned char>(name[0]))) name = (name[0] == '_' ? "rb" : "rb_") + name;
  if (name.size() > kMaxNameLength) name.resize(kMaxNameLength);
  while (name.size() > 1 && name.back() == '_' && name[name.size() - 2] == '_') name.pop_back();
  if (std::find(kKeywords.begin(), kKeywords.end(), name) != kKeywords.end()) name += "_rb";
  return name;
}

CFiles generate(const fuzzy::EngineModel& model, const Options& options) {
  if (!is_c_identifier(options.name))
    throw ExportError(
        "'" + options.name +
        "' is not a usable C name: letters, digits and single underscores, starting with a letter, "
        "at most 48 characters, not a C keyword");
  if (model.inputs.empty() || model.outputs.empty())
    throw ExportError(std::string("the rulebase has no ") + (model.inputs.empty() ? "input" : "output") +
                      " variables: its C function would need an array of length 0, which C does not have");
  (void)fuzzy::compile(model);  // what the engine refuses (CompileError) is not exported either

  const detail::Scalar scalar{options.precision == Precision::Float};
  detail::Helpers helpers(options.name);
  const detail::Evaluation evaluation = model.semantics == fuzzy::Semantics::Matlab
                                            ? detail::matlab_evaluation(model, scalar, helpers)
                                            : detail::fuzzylite_evaluation(model, scalar, helpers);

  const std::string& name = options.name;
  const std::string NAME = upper(name);
  const std::string in_count = NAME + "_INPUT_COUNT", out_count = NAME + "_OUTPUT_COUNT";
  const std::string T = scalar.type();
  std::vector<std::string> input_names, output_names, input_notes, output_notes;
  std::vector<double> input_min, input_max, output_min, output_max;
  for (const fuzzy::InputVariable& in : model.inputs) {
    input_names.push_back(in.name);
    input_min.push_back(in.minimum);
    input_max.push_back(in.maximum);
    std::string note = in.description;
    if (in.lock_range) note = "(clamped into its range) " + note;
    if (!in.enabled) note = "(disabled) " + note;
    input_notes.push_back(note);
  }
  for (const fuzzy::OutputVariable& out : model.outputs) {
    output_names.push_back(out.name);
    output_min.push_back(out.minimum);
    output_max.push_back(out.maximum);
    std::string note = out.description;
    if (!out.enabled) note = "(disabled: always NaN) " + note;
    output_notes.push_back(note);
  }
  const detail::Scalar exact{false};
  const auto names_table = [&](const std::vector<std::string>& names) {
    std::string text = "{";
    for (std::size_t i = 0; i < names.size(); ++i) text += (i ? ", " : "") + string_literal(names[i]);
    return text + "}";
  };
  const std::string source = options.source_file.empty() ? "(a rulebase in memory)" : options.source_file;

  // ---- the header --------------------------------------------------------------------------
  std::string h;
  h += "/* " + comment_text(name) + ".h: the fuzzy controller '" + comment_text(model.name) +
       "' as C99 code.\n";
  h += " *\n";
  h += " * Written by " + comment_text(options.generator) + " from " + comment_text(source) + "\n";
  h += " * (" + semantics_text(model.semantics) + " semantics, " +
       (scalar.single ? "single precision" : "double precision") + "). Regenerate it rather than edit it.\n";
  h += " * Code written by fuzzynav export is yours: it is not covered by fuzzynav's licence\n";
  h += " * (see the exception in fuzzynav's LICENSE), use it under any terms you like.\n";
  if (!model.description.empty()) h += " *\n * " + comment_text(model.description) + "\n";
  h += " *\n * Needs only the C99 standard library's <math.h> (link with -lm): no allocation, no I/O, no\n";
  h += " * mutable global state. Every function is reentrant and thread-safe.\n";
  h += " *\n * Inputs, in this order (index: name [minimum, maximum]):\n";
  h += detail::indent_lines(variable_lines(input_names, input_min, input_max, input_notes), " *");
  h += " * Outputs, in this order:\n";
  h += detail::indent_lines(variable_lines(output_names, output_min, output_max, output_notes), " *");
  h += " */\n";
  h += "#ifndef " + NAME + "_H\n#define " + NAME + "_H\n\n";
  h += "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";
  h += "#define " + in_count + " " + std::to_string(model.inputs.size()) + "\n";
  h += "#define " + out_count + " " + std::to_string(model.outputs.size()) + "\n\n";
  h += "/* The variables' names and ranges, in the order of the inputs[] and outputs[] arrays. */\n";
  h += "static const char *const " + name + "_input_names[" + in_count + "] = " + names_table(input_names) +
       ";\n";
  h += "static const double " + name + "_input_minimum[" + in_count +
       "] = " + detail::array_initializer(exact, input_min, 4, "    ") + ";\n";
  h += "static const double " + name + "_input_maximum[" + in_count +
       "] = " + detail::array_initializer(exact, input_max, 4, "    ") + ";\n";
  h += "static const char *const " + name + "_output_names[" + out_count +
       "] = " + names_table(output_names) + ";\n";
  h += "static const double " + name + "_output_minimum[" + out_count +
       "] = " + detail::array_initializer(exact, output_min, 4, "    ") + ";\n";
  h += "static const double " + name + "_output_maximum[" + out_count +
       "] = " + detail::array_initializer(exact, output_max, 4, "    ") + ";\n";
  h += "/* The rulebase file this code was generated from. */\n";
  h += "static const char " + name + "_source_file[] = " + string_literal(source) + ";\n\n";
  h += "/* What one controller keeps from one evaluation to the next: the last finite value of each\n";
  h += " * output, for fuzzylite's lock-previous (an output that no rule activates keeps its previous\n";
  h += " * value instead of taking its default). One per controller instance; set it up with\n";
  h += " * " + name + "_init(). */\n";
  if (evaluation.keeps_outputs) {
    h += "/* And, because a Function term reads output variables, each output's value from the last\n";
    h += " * evaluation (`last`: NaN before the first), which those terms read as fuzzylite does. */\n";
  }
  h += "typedef struct " + name + "_state {\n  " + T + " previous[" + out_count + "];\n" +
       (evaluation.keeps_outputs ? "  " + T + " last[" + out_count + "];\n" : std::string()) + "} " + name +
       "_state;\n\n";
  h += "/* A fresh state, as a newly loaded engine's. */\n";
  h += "void " + name + "_init(" + name + "_state *state);\n\n";
  h += "/* Evaluates the controller: inputs[] in the order above, outputs[] receives one value per\n";
  h += " * output (NaN where the engine gives NaN). Returns 0, or 1 when an input is NaN (the outputs\n";
  h += " * are then what the engine computes for it). Each call starts from a fresh state (no\n";
  h += " * history, as `fuzzynav eval` from a freshly loaded engine: no lock-previous value" +
       std::string(evaluation.keeps_outputs
                       ? ", and NaN\n * for the outputs' previous values that Function terms read"
                       : "") +
       ";\n * use " + name + "_evaluate_state for a time series). */\n";
  h += "int " + name + "_evaluate(const double inputs[" + in_count + "], double outputs[" + out_count +
       "]);\n\n";
  h += "/* The same, with the history kept in *state (updated by the call). */\n";
  h += "int " + name + "_evaluate_state(" + name + "_state *state, const double inputs[" + in_count +
       "], double outputs[" + out_count + "]);\n\n";
  h += "#ifdef __cplusplus\n}\n#endif\n\n#endif /* " + NAME + "_H */\n";

  // ---- the source --------------------------------------------------------------------------
  std::string c;
  c += "/* " + comment_text(name) + ".c: the fuzzy controller '" + comment_text(model.name) +
       "' as C99 code.\n";
  c += " * Written by " + comment_text(options.generator) + " from " + comment_text(source) + " (" +
       semantics_text(model.semantics) + " semantics).\n";
  c += " * This file is yours (see " + comment_text(name) +
       ".h). Compile it as C99 or later and link with -lm;\n";
  c += " * keep the compiler's default IEEE floating point (no -ffast-math), for the engine's results.\n";
  for (const std::string& note : evaluation.notes) c += " * " + comment_text(note) + "\n";
  c += " */\n";
  c += "#include \"" + name + ".h\"\n\n#include <math.h>\n\n";
  c += evaluation.preamble;
  c += helpers.definitions(scalar);
  c += evaluation.definitions;
  c += "void " + name + "_init(" + name + "_state *state)\n{\n  int o;\n";
  c += "  for (o = 0; o < " + out_count + "; ++o) state->previous[o] = NAN;\n";
  if (evaluation.keeps_outputs) c += "  for (o = 0; o < " + out_count + "; ++o) state->last[o] = NAN;\n";
  c += "}\n\n";
  c += "int " + name + "_evaluate_state(" + name + "_state *state, const double inputs[" + in_count +
       "], double outputs[" + out_count + "])\n{\n";
  c += "  int status = 0;\n";
  c += detail::indent_lines(evaluation.body, "  ");
  c += "  return status;\n}\n\n";
  c += "int " + name + "_evaluate(const double inputs[" + in_count + "], double outputs[" + out_count +
       "])\n{\n";
  c += "  " + name + "_state state;\n";
  c += "  " + name + "_init(&state);\n";
  c += "  return " + name + "_evaluate_state(&state, inputs, outputs);\n}\n";

  return CFiles{name + ".h", h, name + ".c", c};
}

}  // namespace fuzzynav::export_c
