// SPDX-License-Identifier: GPL-3.0-or-later
#include "export_c/detail/c_code.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace fuzzynav::export_c::detail {

std::string Scalar::literal(double value) const {
  if (std::isnan(value)) return "NAN";
  if (single && std::isfinite(value) && std::isinf(static_cast<float>(value)))
    value = static_cast<double>(static_cast<float>(value));  // beyond float's range: +-inf
  if (std::isinf(value)) return value > 0 ? "INFINITY" : "(-INFINITY)";
  char buffer[64];
  const std::to_chars_result written =
      single ? std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(value))
             : std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, written.ptr);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  if (single) text += 'f';
  if (text[0] == '-') text = "(" + text + ")";
  return text;
}

std::string Scalar::fn(std::string_view name) const { return std::string(name) + (single ? "f" : ""); }

namespace {

struct HelperSpec {
  std::vector<std::string> dependencies;
  // The definition, with "T" standing for the scalar type and "L(x)" for the literal x:
  // expanded by expand().
  std::string text;
};

// Helper definitions. Every formula is fuzzylite 6's (fuzzy_engine/operators.hpp,
// fl_compare.hpp) or the Octave toolkit's (fuzzy_engine/matlab.cpp), written with the same
// operations in the same order, so that the C code computes the same values as the engine.
const std::map<std::string, HelperSpec>& helper_table() {
  static const std::map<std::string, HelperSpec> table = {
      // fuzzylite's comparisons with a tolerance of 1e-6 (fuzzylite::macheps).
      {"fz_eq",
       {{},
        "static int fz_eq(T a, T b)\n{\n  return a == b || FABS(a - b) < L(1e-6) || (a != a && b != "
        "b);\n}\n"}},
      {"fz_lt", {{"fz_eq"}, "static int fz_lt(T a, T b)\n{\n  return !fz_eq(a, b) && a < b;\n}\n"}},
      {"fz_gt", {{"fz_eq"}, "static int fz_gt(T a, T b)\n{\n  return !fz_eq(a, b) && a > b;\n}\n"}},
      {"fz_le", {{"fz_eq"}, "static int fz_le(T a, T b)\n{\n  return fz_eq(a, b) || a < b;\n}\n"}},
      {"fz_ge", {{"fz_eq"}, "static int fz_ge(T a, T b)\n{\n  return fz_eq(a, b) || a > b;\n}\n"}},
      // min and max that ignore a NaN operand (return the other one).
      {"fz_min", {{}, "static T fz_min(T a, T b)\n{\n  T m = a < b ? a : b;\n  return b != b ? a : m;\n}\n"}},
      {"fz_max", {{}, "static T fz_max(T a, T b)\n{\n  T m = a > b ? a : b;\n  return b != b ? a : m;\n}\n"}},
      // Clamping into a range (lock-range): exact comparisons, NaN stays NaN.
      {"fz_bound",
       {{},
        "static T fz_bound(T x, T minimum, T maximum)\n{\n  if (x > maximum) return maximum;\n"
        "  if (x < minimum) return minimum;\n  return x;\n}\n"}},
      // T-norms.
      {"fz_t_product", {{}, "static T fz_t_product(T a, T b)\n{\n  return a * b;\n}\n"}},
      {"fz_t_bounded_difference",
       {{"fz_max"},
        "static T fz_t_bounded_difference(T a, T b)\n{\n  return fz_max(L(0.0), a + b - L(1.0));\n}\n"}},
      {"fz_t_drastic",
       {{"fz_eq", "fz_max", "fz_min"},
        "static T fz_t_drastic(T a, T b)\n{\n  return fz_eq(fz_max(a, b), L(1.0)) ? fz_min(a, b) : "
        "L(0.0);\n}\n"}},
      {"fz_t_einstein",
       {{}, "static T fz_t_einstein(T a, T b)\n{\n  return (a * b) / (L(2.0) - (a + b - a * b));\n}\n"}},
      {"fz_t_hamacher",
       {{"fz_eq"},
        "static T fz_t_hamacher(T a, T b)\n{\n  return fz_eq(a + b, L(0.0)) ? L(0.0) : (a * b) / (a + b - a "
        "* b);\n}\n"}},
      {"fz_t_nilpotent",
       {{"fz_gt", "fz_min"},
        "static T fz_t_nilpotent(T a, T b)\n{\n  return fz_gt(a + b, L(1.0)) ? fz_min(a, b) : L(0.0);\n}\n"}},
      // S-norms.
      {"fz_s_algebraic", {{}, "static T fz_s_algebraic(T a, T b)\n{\n  return a + b - a * b;\n}\n"}},
      {"fz_s_bounded",
       {{"fz_min"}, "static T fz_s_bounded(T a, T b)\n{\n  return fz_min(L(1.0), a + b);\n}\n"}},
      {"fz_s_drastic",
       {{"fz_eq", "fz_max", "fz_min"},
        "static T fz_s_drastic(T a, T b)\n{\n  return fz_eq(fz_min(a, b), L(0.0)) ? fz_max(a, b) : "
        "L(1.0);\n}\n"}},
      {"fz_s_einstein",
       {{}, "static T fz_s_einstein(T a, T b)\n{\n  return (a + b) / (L(1.0) + a * b);\n}\n"}},
      {"fz_s_hamacher",
       {{"fz_eq"},
        "static T fz_s_hamacher(T a, T b)\n{\n  return fz_eq(a * b, L(1.0)) ? L(1.0) : (a + b - L(2.0) * a * "
        "b) / (L(1.0) - a * "
        "b);\n}\n"}},
      {"fz_s_nilpotent",
       {{"fz_lt", "fz_max"},
        "static T fz_s_nilpotent(T a, T b)\n{\n  return fz_lt(a + b, L(1.0)) ? fz_max(a, b) : L(1.0);\n}\n"}},
      {"fz_s_normalized",
       {{"fz_max"}, "static T fz_s_normalized(T a, T b)\n{\n  return (a + b) / fz_max(L(1.0), a + b);\n}\n"}},
      {"fz_s_unbounded", {{}, "static T fz_s_unbounded(T a, T b)\n{\n  return a + b;\n}\n"}},
      // Hedges (fuzzylite).
      {"fz_h_not", {{}, "static T fz_h_not(T x)\n{\n  return L(1.0) - x;\n}\n"}},
      {"fz_h_very", {{}, "static T fz_h_very(T x)\n{\n  return x * x;\n}\n"}},
      {"fz_h_somewhat", {{}, "static T fz_h_somewhat(T x)\n{\n  return SQRT(x);\n}\n"}},
      {"fz_h_extremely",
       {{"fz_le"},
        "static T fz_h_extremely(T x)\n{\n  return fz_le(x, L(0.5)) ? L(2.0) * x * x : L(1.0) - L(2.0) * "
        "(L(1.0) - x) * "
        "(L(1.0) - x);\n}\n"}},
      {"fz_h_seldom",
       {{"fz_le"},
        "static T fz_h_seldom(T x)\n{\n  return fz_le(x, L(0.5)) ? SQRT(L(0.5) * x) : L(1.0) - SQRT(L(0.5) * "
        "(L(1.0) - "
        "x));\n}\n"}},
      {"fz_h_any", {{}, "static T fz_h_any(T x)\n{\n  (void)x;\n  return L(1.0);\n}\n"}},
      // The binary heap of fuzzylite's Highest/Lowest activation (a std::priority_queue): the
      // same sift-up and sift-down as libstdc++'s push_heap/pop_heap, so that rules of equal
      // degree come out in the same order. `before(a, b)`: degree[a] < degree[b] (highest
      // first) or degree[a] > degree[b] (lowest first).
      {"fz_heap_before",
       {{},
        "static int fz_heap_before(const T *degree, int highest, int a, int b)\n{\n"
        "  return highest ? degree[a] < degree[b] : degree[a] > degree[b];\n}\n"}},
      {"fz_heap_sift_up",
       {{"fz_heap_before"},
        "static void fz_heap_sift_up(int *heap, int hole, int top, int value, const T *degree, int "
        "highest)\n{\n"
        "  int parent = (hole - 1) / 2;\n"
        "  while (hole > top && fz_heap_before(degree, highest, heap[parent], value)) {\n"
        "    heap[hole] = heap[parent];\n    hole = parent;\n    parent = (hole - 1) / 2;\n  }\n"
        "  heap[hole] = value;\n}\n"}},
      {"fz_heap_push",
       {{"fz_heap_sift_up"},
        "static void fz_heap_push(int *heap, int size, const T *degree, int highest)\n{\n"
        "  fz_heap_sift_up(heap, size - 1, 0, heap[size - 1], degree, highest);\n}\n"}},
      {"fz_heap_pop",
       {{"fz_heap_sift_up", "fz_heap_before"},
        "static void fz_heap_pop(int *heap, int size, const T *degree, int highest)\n{\n"
        "  int value, length, hole = 0, child = 0;\n"
        "  if (size < 2) return;\n"
        "  value = heap[size - 1];\n  heap[size - 1] = heap[0];\n  length = size - 1;\n"
        "  while (child < (length - 1) / 2) {\n"
        "    child = 2 * (child + 1);\n"
        "    if (fz_heap_before(degree, highest, heap[child], heap[child - 1])) child--;\n"
        "    heap[hole] = heap[child];\n    hole = child;\n  }\n"
        "  if ((length & 1) == 0 && child == (length - 2) / 2) {\n"
        "    child = 2 * (child + 1);\n    heap[hole] = heap[child - 1];\n    hole = child - 1;\n  }\n"
        "  fz_heap_sift_up(heap, hole, 0, value, degree, highest);\n}\n"}},
      // MATLAB/Octave (fuzzy-logic-toolkit 0.4.6) forms, where they differ from fuzzylite's.
      {"fz_m_hamacher_product",
       {{}, "static T fz_m_hamacher_product(T a, T b)\n{\n  return (a * b) / (a + b - a * b);\n}\n"}},
      {"fz_m_drastic_product",
       {{"fz_max", "fz_min"},
        "static T fz_m_drastic_product(T a, T b)\n{\n  return fz_max(a, b) == L(1.0) ? fz_min(a, b) : "
        "L(0.0);\n}\n"}},
      {"fz_m_hamacher_sum",
       {{},
        "static T fz_m_hamacher_sum(T a, T b)\n{\n  return (a + b - L(2.0) * a * b) / (L(1.0) - a * "
        "b);\n}\n"}},
      {"fz_m_drastic_sum",
       {{"fz_max", "fz_min"},
        "static T fz_m_drastic_sum(T a, T b)\n{\n  return fz_min(a, b) == L(0.0) ? fz_max(a, b) : "
        "L(1.0);\n}\n"}},
      {"fz_m_fold_hamacher_sum",
       {{},
        "static T fz_m_fold_hamacher_sum(T s, T y)\n{\n  return (s == L(1.0) && y == L(1.0)) ? L(1.0) : (s + "
        "y - "
        "L(2.0) * s * y) / (L(1.0) - s * y);\n}\n"}},
      {"fz_m_fold_hamacher_product",
       {{},
        "static T fz_m_fold_hamacher_product(T s, T y)\n{\n  return (s == L(0.0) && y == L(0.0)) ? L(0.0) : "
        "(s * y) / (s "
        "+ y - s * y);\n}\n"}},
      {"fz_m_power", {{}, "static T fz_m_power(T x, T p)\n{\n  return POW(x, p);\n}\n"}},
      {"fz_m_logistic",
       {{},
        "static T fz_m_logistic(T a, T c, T x)\n{\n  return L(1.0) / (L(1.0) + EXP(-a * (x - c)));\n}\n"}},
      {"fz_m_s_part",
       {{},
        "static T fz_m_s_part(T x, T a, T b)\n{\n  T average = (a + b) / L(2.0), width = b - a;\n"
        "  if (x <= a) return L(0.0);\n"
        "  if (x <= average) return L(2.0) * POW((x - a) / width, L(2.0));\n"
        "  if (x < b) return L(1.0) - L(2.0) * POW((x - b) / width, L(2.0));\n  return L(1.0);\n}\n"}},
      {"fz_m_z_part",
       {{},
        "static T fz_m_z_part(T x, T a, T b)\n{\n  T average = (a + b) / L(2.0), width = b - a;\n"
        "  if (x <= a) return L(1.0);\n"
        "  if (x <= average) return L(1.0) - L(2.0) * POW((x - a) / width, L(2.0));\n"
        "  if (x < b) return L(2.0) * POW((x - b) / width, L(2.0));\n  return L(0.0);\n}\n"}},
      {"fz_m_trapz",
       {{},
        "static T fz_m_trapz(const T *x, const T *y, int n)\n{\n  T sum = L(0.0);\n  int i;\n"
        "  for (i = 0; i + 1 < n; ++i) sum += (x[i + 1] - x[i]) * (y[i] + y[i + 1]);\n"
        "  return L(0.5) * sum;\n}\n"}},
  };
  return table;
}

// Replaces T, L(x), FABS/SQRT/EXP/POW and the fz_ prefix in a helper's text.
std::string expand(const std::string& text, const Scalar& scalar, const std::string& prefix) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto starts = [&](std::string_view word) { return text.compare(i, word.size(), word) == 0; };
    const bool word_start =
        i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_');
    if (word_start && starts("L(")) {
      const std::size_t close = text.find(')', i);
      const std::string number = text.substr(i + 2, close - i - 2);
      out += scalar.literal(std::stod(number));
      i = close + 1;
    } else if (word_start && starts("T ")) {
      out += scalar.type() + " ";
      i += 2;
    } else if (word_start && starts("T *")) {
      out += scalar.type() + " *";
      i += 3;
    } else if (word_start && starts("fz_")) {
      out += prefix + "_";
      i += 3;
    } else if (word_start && starts("FABS(")) {
      out += scalar.fn("fabs") + "(";
      i += 5;
    } else if (word_start && starts("SQRT(")) {
      out += scalar.fn("sqrt") + "(";
      i += 5;
    } else if (word_start && starts("EXP(")) {
      out += scalar.fn("exp") + "(";
      i += 4;
    } else if (word_start && starts("POW(")) {
      out += scalar.fn("pow") + "(";
      i += 4;
    } else {
      out += text[i++];
    }
  }
  return out;
}

}  // namespace

std::string Helpers::use(const std::string& name) {
  const auto& table = helper_table();
  const auto found = table.find(name);
  if (found == table.end()) throw std::logic_error("export_c: unknown helper " + name);
  if (used_.insert(name).second)
    for (const std::string& dependency : found->second.dependencies) use(dependency);
  return local(name.substr(3));  // "fz_min" -> "PREFIX_min"
}

std::string Helpers::macro(const std::string& name) const {
  std::string upper = prefix_;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return upper + "_" + name;
}

std::string Helpers::definitions(const Scalar& scalar) const {
  // Dependencies first: a helper is written after everything it calls.
  std::vector<std::string> order;
  std::set<std::string> written;
  const auto& table = helper_table();
  const auto visit = [&](const auto& self, const std::string& name) -> void {
    if (written.count(name)) return;
    written.insert(name);
    for (const std::string& dependency : table.at(name).dependencies) self(self, dependency);
    order.push_back(name);
  };
  for (const std::string& name : used_) visit(visit, name);
  std::string text;
  for (const std::string& name : order) text += expand(table.at(name).text, scalar, prefix_) + "\n";
  return text;
}

std::string tnorm_helper(fuzzy::TNorm norm) {
  switch (norm) {
    case fuzzy::TNorm::Minimum:
      return "fz_min";
    case fuzzy::TNorm::AlgebraicProduct:
      return "fz_t_product";
    case fuzzy::TNorm::BoundedDifference:
      return "fz_t_bounded_difference";
    case fuzzy::TNorm::DrasticProduct:
      return "fz_t_drastic";
    case fuzzy::TNorm::EinsteinProduct:
      return "fz_t_einstein";
    case fuzzy::TNorm::HamacherProduct:
      return "fz_t_hamacher";
    case fuzzy::TNorm::NilpotentMinimum:
      return "fz_t_nilpotent";
  }
  throw std::logic_error("export_c: unknown T-norm");
}

std::string snorm_helper(fuzzy::SNorm norm) {
  switch (norm) {
    case fuzzy::SNorm::Maximum:
      return "fz_max";
    case fuzzy::SNorm::AlgebraicSum:
      return "fz_s_algebraic";
    case fuzzy::SNorm::BoundedSum:
      return "fz_s_bounded";
    case fuzzy::SNorm::DrasticSum:
      return "fz_s_drastic";
    case fuzzy::SNorm::EinsteinSum:
      return "fz_s_einstein";
    case fuzzy::SNorm::HamacherSum:
      return "fz_s_hamacher";
    case fuzzy::SNorm::NilpotentMaximum:
      return "fz_s_nilpotent";
    case fuzzy::SNorm::NormalizedSum:
      return "fz_s_normalized";
    case fuzzy::SNorm::UnboundedSum:
      return "fz_s_unbounded";
  }
  throw std::logic_error("export_c: unknown S-norm");
}

std::string hedge_helper(fuzzy::Hedge hedge) {
  switch (hedge) {
    case fuzzy::Hedge::Not:
      return "fz_h_not";
    case fuzzy::Hedge::Very:
      return "fz_h_very";
    case fuzzy::Hedge::Somewhat:
      return "fz_h_somewhat";
    case fuzzy::Hedge::Extremely:
      return "fz_h_extremely";
    case fuzzy::Hedge::Seldom:
      return "fz_h_seldom";
    case fuzzy::Hedge::Any:
      return "fz_h_any";
  }
  throw std::logic_error("export_c: unknown hedge");
}

std::string call(Helpers& helpers, const std::string& name, const std::string& a, const std::string& b) {
  return helpers.use(name) + "(" + a + ", " + b + ")";
}

std::string call(Helpers& helpers, const std::string& name, const std::string& a) {
  return helpers.use(name) + "(" + a + ")";
}

std::string string_literal(std::string_view text) {
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '?' && i + 1 < text.size() && text[i + 1] == '?') {
      out += "?\"\"";  // "??" would start a trigraph
    } else if (c < 0x20 || c == 0x7f) {
      char octal[8];
      std::snprintf(octal, sizeof octal, "\\%03o", c);
      out += octal;
    } else {
      out += static_cast<char>(c);  // UTF-8 bytes as they are (C99 accepts them in strings)
    }
  }
  return out + "\"";
}

std::string comment_text(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      out += ' ';
    } else if (c == '*' && i + 1 < text.size() && text[i + 1] == '/') {
      out += "* ";
    } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      out += "/ ";
    } else if (c == '?' && i + 1 < text.size() && text[i + 1] == '?') {
      out += "? ";
    } else if (c == '\\' && i + 1 == text.size()) {
      out += "\\ ";  // a backslash at the end of a line would splice the next one
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string array_initializer(const Scalar& scalar, const std::vector<double>& values, std::size_t per_line,
                              std::string_view indent) {
  std::string text = "{";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i % per_line == 0) text += "\n" + std::string(indent);
    text += scalar.literal(values[i]);
    if (i + 1 < values.size()) text += i % per_line == per_line - 1 ? "," : ", ";
  }
  return text + "}";
}

}  // namespace fuzzynav::export_c::detail
