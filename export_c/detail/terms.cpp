// SPDX-License-Identifier: GPL-3.0-or-later
#include "export_c/detail/terms.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "fuzzy_engine/fl_compare.hpp"
#include "fuzzy_engine/names.hpp"

namespace fuzzynav::export_c::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;  // as fuzzy_engine/detail/term_membership.hpp

// Writes the body of one term's function; the parameter is `x` (or `w`).
class Body {
 public:
  Body(const Scalar& scalar, Helpers& helpers) : s_(scalar), h_(helpers) {}

  std::string L(double v) const { return s_.literal(v); }
  std::string f(const char* name) const { return s_.fn(name); }
  std::string T() const { return s_.type(); }
  // `height * expr` as C++ writes `t.height * expr`: with a height of 1 the product is expr
  // exactly (1 * v == v for every v, NaN and infinities included), so it is left out.
  std::string times(double height, const std::string& expr) const {
    return height == 1.0 ? expr : L(height) + " * " + expr;
  }
  std::string use(const char* name) { return h_.use(name); }
  std::string eq(const std::string& a, double b) { return call(h_, "fz_eq", a, L(b)); }
  std::string lt(const std::string& a, double b) { return call(h_, "fz_lt", a, L(b)); }
  std::string gt(const std::string& a, double b) { return call(h_, "fz_gt", a, L(b)); }
  std::string le(const std::string& a, double b) { return call(h_, "fz_le", a, L(b)); }
  std::string ge(const std::string& a, double b) { return call(h_, "fz_ge", a, L(b)); }
  std::string eq(const std::string& a, const std::string& b) { return call(h_, "fz_eq", a, b); }
  std::string min(const std::string& a, const std::string& b) { return call(h_, "fz_min", a, b); }
  std::string max(const std::string& a, const std::string& b) { return call(h_, "fz_max", a, b); }

  void line(const std::string& text) { lines.push_back(text); }
  void nan_check() { line("if (x != x) return x;"); }
  void table(const std::string& name, const std::vector<double>& values) {
    line("static const " + T() + " " + name + "[" + std::to_string(values.size()) +
         "] = " + array_initializer(s_, values, 4, "    ") + ";");
  }

  // fuzzylite's s_shape / z_shape of x into `target` (`r` is a declared scratch variable).
  void s_shape(const std::string& target, double start, double end) {
    const double mid = 0.5 * (start + end), width = end - start;
    line("if (" + le("x", start) + ") {");
    line("  " + target + " = " + L(0.0) + ";");
    line("} else if (" + le("x", mid) + ") {");
    line("  r = (x - " + L(start) + ") / " + L(width) + ";");
    line("  " + target + " = " + L(2.0) + " * r * r;");
    line("} else if (" + lt("x", end) + ") {");
    line("  r = (x - " + L(end) + ") / " + L(width) + ";");
    line("  " + target + " = " + L(1.0) + " - " + L(2.0) + " * r * r;");
    line("} else {");
    line("  " + target + " = " + L(1.0) + ";");
    line("}");
  }
  void z_shape(const std::string& target, double start, double end) {
    const double mid = 0.5 * (start + end), width = end - start;
    line("if (" + le("x", start) + ") {");
    line("  " + target + " = " + L(1.0) + ";");
    line("} else if (" + le("x", mid) + ") {");
    line("  r = (x - " + L(start) + ") / " + L(width) + ";");
    line("  " + target + " = " + L(1.0) + " - " + L(2.0) + " * r * r;");
    line("} else if (" + lt("x", end) + ") {");
    line("  r = (x - " + L(end) + ") / " + L(width) + ";");
    line("  " + target + " = " + L(2.0) + " * r * r;");
    line("} else {");
    line("  " + target + " = " + L(0.0) + ";");
    line("}");
  }

  std::string text(const std::string& comment, const std::string& signature) const {
    std::string out = "/* " + comment_text(comment) + " */\n" + signature + "\n{\n";
    for (const std::string& l : lines) out += "  " + l + "\n";
    return out + "}\n";
  }

  std::vector<std::string> lines;

 private:
  const Scalar& s_;
  Helpers& h_;
};

// fuzzylite 6's membership functions (fuzzy_engine/detail/term_membership.hpp), one branch per
// type; comparisons of two constants are decided here, comparisons with x are emitted.
void fuzzylite_body(const fuzzy::TermShape& shape, Body& b) {
  using namespace fuzzy;
  std::visit(
      [&](const auto& t) {
        using Type = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<Type, Bell>) {
          b.nan_check();
          b.line("return " +
                 b.times(t.height, "(" + b.L(1.0) + " / (" + b.L(1.0) + " + " + b.f("pow") + "(" +
                                       b.f("fabs") + "((x - " + b.L(t.center) + ") / " + b.L(t.width) +
                                       "), " + b.L(2.0 * t.slope) + ")))") +
                 ";");
        } else if constexpr (std::is_same_v<Type, Binary>) {
          b.nan_check();
          const std::string one = b.L(t.height * 1.0), zero = b.L(t.height * 0.0);
          if (t.direction > t.start)
            b.line("return " + b.ge("x", t.start) + " ? " + one + " : " + zero + ";");
          else if (t.direction < t.start)
            b.line("return " + b.le("x", t.start) + " ? " + one + " : " + zero + ";");
          else
            b.line("return " + zero + ";");
        } else if constexpr (std::is_same_v<Type, Concave>) {
          b.nan_check();
          if (fuzzy::detail::fl_le(t.inflection, t.end)) {  // increasing towards `end`
            b.line("if (" + b.lt("x", t.end) + ") return " + b.L(t.height * (t.end - t.inflection)) + " / (" +
                   b.L(2.0 * t.end - t.inflection) + " - x);");
          } else {  // decreasing towards `end`
            b.line("if (" + b.gt("x", t.end) + ") return " + b.L(t.height * (t.inflection - t.end)) + " / (" +
                   b.L(t.inflection - 2.0 * t.end) + " + x);");
          }
          b.line("return " + b.L(t.height * 1.0) + ";");
        } else if constexpr (std::is_same_v<Type, Cosine>) {
          b.nan_check();
          b.line("if (" + b.lt("x", t.center - 0.5 * t.width) + " || " + b.gt("x", t.center + 0.5 * t.width) +
                 ") return " + b.L(t.height * 0.0) + ";");
          b.line("return " +
                 b.times(t.height, "(" + b.L(0.5) + " * (" + b.L(1.0) + " + " + b.f("cos") + "(" +
                                       b.L(2.0 / t.width * kPi) + " * (x - " + b.L(t.center) + "))))") +
                 ";");
        } else if constexpr (std::is_same_v<Type, Discrete>) {
          const auto& p = t.points;
          if (p.empty()) throw std::logic_error("export_c: an empty Discrete term");  // the engine refuses it
          if (p.size() == 1) {
            b.nan_check();
            b.line("return " + b.L(t.height * p.front().second) + ";");
            return;
          }
          std::vector<double> xs, ys;
          for (const auto& [px, py] : p) {
            xs.push_back(px);
            ys.push_back(py);
          }
          b.table("px", xs);
          b.table("py", ys);
          b.line("int lo = 0, count = " + std::to_string(xs.size()) + ", step, at;");
          b.nan_check();
          b.line("if (" + b.le("x", xs.front()) + ") return " + b.L(t.height * ys.front()) + ";");
          b.line("if (" + b.ge("x", xs.back()) + ") return " + b.L(t.height * ys.back()) + ";");
          // std::lower_bound: the first point whose abscissa is not below x.
          b.line("while (count > 0) {");
          b.line("  step = count / 2;");
          b.line("  at = lo + step;");
          b.line("  if (px[at] < x) {");
          b.line("    lo = at + 1;");
          b.line("    count -= step + 1;");
          b.line("  } else {");
          b.line("    count = step;");
          b.line("  }");
          b.line("}");
          b.line("if (" + b.eq("x", std::string("px[lo]")) + ") return " + b.times(t.height, "py[lo]") + ";");
          b.line("return " +
                 b.times(t.height,
                         "((py[lo] - py[lo - 1]) / (px[lo] - px[lo - 1]) * (x - px[lo - 1]) + "
                         "py[lo - 1])") +
                 ";");
        } else if constexpr (std::is_same_v<Type, Gaussian>) {
          b.line(b.T() + " d;");
          b.nan_check();
          b.line("d = x - " + b.L(t.mean) + ";");
          b.line("return " +
                 b.times(t.height, b.f("exp") + "((-d * d) / " +
                                       b.L(2.0 * t.standard_deviation * t.standard_deviation) + ")") +
                 ";");
        } else if constexpr (std::is_same_v<Type, GaussianProduct>) {
          b.line(b.T() + " a = " + b.L(1.0) + ", c = " + b.L(1.0) + ", d;");
          b.nan_check();
          b.line("if (" + b.lt("x", t.mean_a) + ") {");
          b.line("  d = x - " + b.L(t.mean_a) + ";");
          b.line("  a = " + b.f("exp") + "((-d * d) / " +
                 b.L(2.0 * t.standard_deviation_a * t.standard_deviation_a) + ");");
          b.line("}");
          b.line("if (" + b.gt("x", t.mean_b) + ") {");
          b.line("  d = x - " + b.L(t.mean_b) + ";");
          b.line("  c = " + b.f("exp") + "((-d * d) / " +
                 b.L(2.0 * t.standard_deviation_b * t.standard_deviation_b) + ");");
          b.line("}");
          b.line("return " + b.times(t.height, "a") + " * c;");
        } else if constexpr (std::is_same_v<Type, PiShape>) {
          b.line(b.T() + " s, z, r;");
          b.nan_check();
          b.s_shape("s", t.bottom_left, t.top_left);
          b.z_shape("z", t.top_right, t.bottom_right);
          b.line("return " + b.times(t.height, "s") + " * z;");
        } else if constexpr (std::is_same_v<Type, Ramp>) {
          b.nan_check();
          const std::string one = b.L(t.height * 1.0), zero = b.L(t.height * 0.0);
          if (fuzzy::detail::fl_eq(t.start, t.end)) {
            b.line("return " + zero + ";");
          } else if (fuzzy::detail::fl_lt(t.start, t.end)) {
            b.line("if (" + b.le("x", t.start) + ") return " + zero + ";");
            b.line("if (" + b.ge("x", t.end) + ") return " + one + ";");
            b.line("return " + b.times(t.height, "(x - " + b.L(t.start) + ")") + " / " +
                   b.L(t.end - t.start) + ";");
          } else {
            b.line("if (" + b.ge("x", t.start) + ") return " + zero + ";");
            b.line("if (" + b.le("x", t.end) + ") return " + one + ";");
            b.line("return " + b.times(t.height, "(" + b.L(t.start) + " - x)") + " / " +
                   b.L(t.start - t.end) + ";");
          }
        } else if constexpr (std::is_same_v<Type, Rectangle>) {
          b.nan_check();
          b.line("return " + b.ge("x", t.start) + " && " + b.le("x", t.end) + " ? " + b.L(t.height * 1.0) +
                 " : " + b.L(t.height * 0.0) + ";");
        } else if constexpr (std::is_same_v<Type, Sigmoid>) {
          b.nan_check();
          b.line("return " + b.L(t.height * 1.0) + " / (" + b.L(1.0) + " + " + b.f("exp") + "(" +
                 b.L(-t.slope) + " * (x - " + b.L(t.inflection) + ")));");
        } else if constexpr (std::is_same_v<Type, SigmoidDifference>) {
          b.line(b.T() + " a, c;");
          b.nan_check();
          b.line("a = " + b.L(1.0) + " / (" + b.L(1.0) + " + " + b.f("exp") + "(" + b.L(-t.rising) +
                 " * (x - " + b.L(t.left) + ")));");
          b.line("c = " + b.L(1.0) + " / (" + b.L(1.0) + " + " + b.f("exp") + "(" + b.L(-t.falling) +
                 " * (x - " + b.L(t.right) + ")));");
          b.line("return " + b.times(t.height, b.f("fabs") + "(a - c)") + ";");
        } else if constexpr (std::is_same_v<Type, SigmoidProduct>) {
          b.line(b.T() + " a, c;");
          b.nan_check();
          b.line("a = " + b.L(1.0) + " + " + b.f("exp") + "(" + b.L(-t.rising) + " * (x - " + b.L(t.left) +
                 "));");
          b.line("c = " + b.L(1.0) + " + " + b.f("exp") + "(" + b.L(-t.falling) + " * (x - " + b.L(t.right) +
                 "));");
          b.line("return " + b.L(t.height * 1.0) + " / (a * c);");
        } else if constexpr (std::is_same_v<Type, Spike>) {
          b.nan_check();
          b.line("return " +
                 b.times(t.height, b.f("exp") + "(-" + b.f("fabs") + "(" + b.L(10.0 / t.width) + " * (x - " +
                                       b.L(t.center) + ")))") +
                 ";");
        } else if constexpr (std::is_same_v<Type, SShape>) {
          b.line(b.T() + " s, r;");
          b.nan_check();
          b.s_shape("s", t.start, t.end);
          b.line("return " + b.times(t.height, "s") + ";");
        } else if constexpr (std::is_same_v<Type, ZShape>) {
          b.line(b.T() + " z, r;");
          b.nan_check();
          b.z_shape("z", t.start, t.end);
          b.line("return " + b.times(t.height, "z") + ";");
        } else if constexpr (std::is_same_v<Type, Trapezoid>) {
          const std::string one = b.L(t.height * 1.0), zero = b.L(t.height * 0.0);
          b.nan_check();
          b.line("if (" + b.lt("x", t.vertex_a) + " || " + b.gt("x", t.vertex_d) + ") return " + zero + ";");
          if (t.vertex_a == -INFINITY) {
            b.line("if (" + b.lt("x", t.vertex_b) + ") return " + one + ";");
          } else {
            b.line("if (" + b.lt("x", t.vertex_b) + ") return " +
                   b.times(t.height, b.min(b.L(1.0), "(x - " + b.L(t.vertex_a) + ") / " +
                                                         b.L(t.vertex_b - t.vertex_a))) +
                   ";");
          }
          b.line("if (" + b.le("x", t.vertex_c) + ") return " + one + ";");
          if (t.vertex_d == INFINITY) {
            b.line("return " + one + ";");
          } else {
            b.line("if (" + b.lt("x", t.vertex_d) + ") return " +
                   b.times(t.height, "(" + b.L(t.vertex_d) + " - x)") + " / " + b.L(t.vertex_d - t.vertex_c) +
                   ";");
            b.line("return " + zero + ";");
          }
        } else if constexpr (std::is_same_v<Type, Triangle>) {
          const std::string one = b.L(t.height * 1.0), zero = b.L(t.height * 0.0);
          b.nan_check();
          b.line("if (" + b.lt("x", t.vertex_a) + " || " + b.gt("x", t.vertex_c) + ") return " + zero + ";");
          b.line("if (" + b.eq("x", t.vertex_b) + ") return " + one + ";");
          if (t.vertex_a == -INFINITY) {
            b.line("if (" + b.lt("x", t.vertex_b) + ") return " + one + ";");
          } else {
            b.line("if (" + b.lt("x", t.vertex_b) + ") return " +
                   b.times(t.height, "(x - " + b.L(t.vertex_a) + ")") + " / " + b.L(t.vertex_b - t.vertex_a) +
                   ";");
          }
          if (t.vertex_c == INFINITY) {
            b.line("return " + one + ";");
          } else {
            b.line("return " + b.times(t.height, "(" + b.L(t.vertex_c) + " - x)") + " / " +
                   b.L(t.vertex_c - t.vertex_b) + ";");
          }
        } else if constexpr (std::is_same_v<Type, Function>) {
          throw std::logic_error(
              "export_c: a Function term has no membership function here (function_c writes it)");
        } else {
          static_assert(std::is_same_v<Type, Constant> || std::is_same_v<Type, Linear>);
          throw std::logic_error("export_c: a Constant or Linear term has no membership function");
        }
      },
      shape);
}

}  // namespace

std::string term_text(const fuzzy::TermShape& shape) {
  using namespace fuzzy;
  const auto number = [](double v) {
    char buffer[64];
    const auto written = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::string(buffer, written.ptr);
  };
  std::string text(term_type_name(shape));
  const auto add = [&](double v) { text += " " + number(v); };
  std::visit(
      [&](const auto& t) {
        using Type = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<Type, Constant>) {
          add(t.value);
        } else if constexpr (std::is_same_v<Type, Linear>) {
          for (double c : t.coefficients) add(c);
        } else if constexpr (std::is_same_v<Type, Discrete>) {
          for (const auto& [x, y] : t.points) {
            add(x);
            add(y);
          }
          if (t.height != 1.0) add(t.height);
        } else if constexpr (std::is_same_v<Type, Function>) {
          text += " " + t.formula;
        } else {
          // Every other type: its parameters in fuzzylite's order, then the height if not 1.
          const auto fields = [&](auto... values) { (add(values), ...); };
          if constexpr (std::is_same_v<Type, Bell>) fields(t.center, t.width, t.slope);
          if constexpr (std::is_same_v<Type, Binary>) fields(t.start, t.direction);
          if constexpr (std::is_same_v<Type, Concave>) fields(t.inflection, t.end);
          if constexpr (std::is_same_v<Type, Cosine>) fields(t.center, t.width);
          if constexpr (std::is_same_v<Type, Gaussian>) fields(t.mean, t.standard_deviation);
          if constexpr (std::is_same_v<Type, GaussianProduct>)
            fields(t.mean_a, t.standard_deviation_a, t.mean_b, t.standard_deviation_b);
          if constexpr (std::is_same_v<Type, PiShape>)
            fields(t.bottom_left, t.top_left, t.top_right, t.bottom_right);
          if constexpr (std::is_same_v<Type, Ramp> || std::is_same_v<Type, Rectangle> ||
                        std::is_same_v<Type, SShape> || std::is_same_v<Type, ZShape>)
            fields(t.start, t.end);
          if constexpr (std::is_same_v<Type, Sigmoid>) fields(t.inflection, t.slope);
          if constexpr (std::is_same_v<Type, SigmoidDifference> || std::is_same_v<Type, SigmoidProduct>)
            fields(t.left, t.rising, t.falling, t.right);
          if constexpr (std::is_same_v<Type, Spike>) fields(t.center, t.width);
          if constexpr (std::is_same_v<Type, Trapezoid>)
            fields(t.vertex_a, t.vertex_b, t.vertex_c, t.vertex_d);
          if constexpr (std::is_same_v<Type, Triangle>) fields(t.vertex_a, t.vertex_b, t.vertex_c);
          if (t.height != 1.0) add(t.height);
        }
      },
      shape);
  return text;
}

std::string membership_function(const fuzzy::TermShape& shape, const std::string& name,
                                const std::string& comment, const Scalar& scalar, Helpers& helpers) {
  Body body(scalar, helpers);
  fuzzylite_body(shape, body);
  return body.text(comment, "static " + scalar.type() + " " + name + "(" + scalar.type() + " x)");
}

std::string term_value(const fuzzy::TermShape& shape, const std::vector<std::string>& inputs,
                       const Scalar& scalar) {
  if (const auto* constant = std::get_if<fuzzy::Constant>(&shape)) return scalar.literal(constant->value);
  const auto* linear = std::get_if<fuzzy::Linear>(&shape);
  if (linear == nullptr) throw std::logic_error("export_c: term_value of a membership-function term");
  // As the engine's loop: result = 0; result += c_i * x_i ...; result += constant (left to right).
  std::string text = "(" + scalar.literal(0.0);
  const std::size_t n = inputs.size();
  for (std::size_t i = 0; i < n && i < linear->coefficients.size(); ++i)
    text += " + " + scalar.literal(linear->coefficients[i]) + " * " + inputs[i];
  if (linear->coefficients.size() > n) text += " + " + scalar.literal(linear->coefficients.back());
  return text + ")";
}

bool has_tsukamoto_formula(const fuzzy::TermShape& shape) {
  return std::holds_alternative<fuzzy::Concave>(shape) || std::holds_alternative<fuzzy::Ramp>(shape) ||
         std::holds_alternative<fuzzy::Sigmoid>(shape) || std::holds_alternative<fuzzy::SShape>(shape) ||
         std::holds_alternative<fuzzy::ZShape>(shape);
}

std::string tsukamoto_function(const fuzzy::TermShape& shape, const std::string& name,
                               const std::string& membership, double minimum, double maximum,
                               const std::string& comment, const Scalar& scalar, Helpers& helpers) {
  Body b(scalar, helpers);
  if (const auto* ramp = std::get_if<fuzzy::Ramp>(&shape)) {
    b.line("return " + b.L(ramp->end - ramp->start) + " * w + " + b.L(ramp->start) + ";");
  } else if (const auto* sigmoid = std::get_if<fuzzy::Sigmoid>(&shape)) {
    // The inverse, except within 1e-6 of 0 and 1 where it diverges: the range's ends.
    b.line("if (" + b.eq("w", 0.0) + ") return " + b.L(sigmoid->slope < 0.0 ? maximum : minimum) + ";");
    b.line("if (" + b.eq("w", 1.0) + ") return " + b.L(sigmoid->slope < 0.0 ? minimum : maximum) + ";");
    b.line("return " + b.L(sigmoid->inflection) + " - " + b.f("log") + "(" + b.L(1.0) + " / w - " + b.L(1.0) +
           ") / " + b.L(sigmoid->slope) + ";");
  } else if (const auto* s_shape = std::get_if<fuzzy::SShape>(&shape)) {
    // Two candidates (one per half of the S); the one whose membership is closer to w.
    const double d = s_shape->end - s_shape->start;
    b.line(b.T() + " a = " + b.L(s_shape->start) + " + " + b.f("sqrt") + "(" + b.L(0.5) + " * w * " + b.L(d) +
           " * " + b.L(d) + ");");
    b.line(b.T() + " c = " + b.L(s_shape->end) + " + " + b.f("sqrt") + "(" + b.L(-0.5) + " * (w - " +
           b.L(1.0) + ") * " + b.L(d) + " * " + b.L(d) + ");");
    b.line("return " + b.f("fabs") + "(w - " + membership + "(a)) < " + b.f("fabs") + "(w - " + membership +
           "(c)) ? a : c;");
  } else if (const auto* z_shape = std::get_if<fuzzy::ZShape>(&shape)) {
    const double d = z_shape->end - z_shape->start;
    b.line(b.T() + " a = " + b.L(z_shape->start) + " + " + b.f("sqrt") + "(" + b.L(-0.5) + " * (w - " +
           b.L(1.0) + ") * " + b.L(d) + " * " + b.L(d) + ");");
    b.line(b.T() + " c = " + b.L(z_shape->end) + " + " + b.f("sqrt") + "(" + b.L(0.5) + " * w * " + b.L(d) +
           " * " + b.L(d) + ");");
    b.line("return " + b.f("fabs") + "(w - " + membership + "(a)) < " + b.f("fabs") + "(w - " + membership +
           "(c)) ? a : c;");
  } else if (const auto* concave = std::get_if<fuzzy::Concave>(&shape)) {
    b.line("return " + b.L(concave->inflection - concave->end) + " / " + membership + "(w) + " +
           b.L(2.0 * concave->end) + " - " + b.L(concave->inflection) + ";");
  } else {
    throw std::logic_error("export_c: no Tsukamoto formula for this term type");
  }
  return b.text(comment, "static " + scalar.type() + " " + name + "(" + scalar.type() + " w)");
}

std::string matlab_membership_function(const fuzzy::TermShape& shape, const std::string& name,
                                       const std::string& comment, const Scalar& scalar, Helpers& helpers) {
  using namespace fuzzy;
  Body b(scalar, helpers);
  const std::string pow = scalar.fn("pow"), exp = scalar.fn("exp");
  const auto logistic = [&](double a, double c) {
    return helpers.use("fz_m_logistic") + "(" + b.L(a) + ", " + b.L(c) + ", x)";
  };
  bool done = true;
  std::visit(
      [&](const auto& t) {
        using Type = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<Type, Triangle>) {
          b.line("return " +
                 b.times(t.height, b.max(b.L(0.0), b.min(b.min(b.L(1.0), "(x - " + b.L(t.vertex_a) + ") / " +
                                                                             b.L(t.vertex_b - t.vertex_a)),
                                                         "(" + b.L(t.vertex_c) + " - x) / " +
                                                             b.L(t.vertex_c - t.vertex_b)))) +
                 ";");
        } else if constexpr (std::is_same_v<Type, Trapezoid>) {
          b.line("return " +
                 b.times(t.height, b.max(b.L(0.0), b.min(b.min(b.L(1.0), "(x - " + b.L(t.vertex_a) + ") / " +
                                                                             b.L(t.vertex_b - t.vertex_a)),
                                                         "(" + b.L(t.vertex_d) + " - x) / " +
                                                             b.L(t.vertex_d - t.vertex_c)))) +
                 ";");
        } else if constexpr (std::is_same_v<Type, Gaussian>) {
          b.line("return " +
                 b.times(t.height, exp + "((-" + pow + "(x - " + b.L(t.mean) + ", " + b.L(2.0) + ")) / " +
                                       b.L(2.0 * std::pow(t.standard_deviation, 2.0)) + ")") +
                 ";");
        } else if constexpr (std::is_same_v<Type, GaussianProduct>) {
          b.line(b.T() + " f1 = (x <= " + b.L(t.mean_a) + " ? " + b.L(1.0) + " : " + b.L(0.0) + ") * " + exp +
                 "((-" + pow + "(x - " + b.L(t.mean_a) + ", " + b.L(2.0) + ")) / " +
                 b.L(2.0 * std::pow(t.standard_deviation_a, 2.0)) + ") + (x > " + b.L(t.mean_a) + " ? " +
                 b.L(1.0) + " : " + b.L(0.0) + ");");
          b.line(b.T() + " f2 = (x <= " + b.L(t.mean_b) + " ? " + b.L(1.0) + " : " + b.L(0.0) + ") + (x > " +
                 b.L(t.mean_b) + " ? " + b.L(1.0) + " : " + b.L(0.0) + ") * " + exp + "((-" + pow + "(x - " +
                 b.L(t.mean_b) + ", " + b.L(2.0) + ")) / " +
                 b.L(2.0 * std::pow(t.standard_deviation_b, 2.0)) + ");");
          b.line("return " + b.times(t.height, "(f1 * f2)") + ";");
        } else if constexpr (std::is_same_v<Type, Bell>) {
          b.line("return " +
                 b.times(t.height, "(" + b.L(1.0) + " / (" + b.L(1.0) + " + " + pow + "(" + b.f("fabs") +
                                       "((x - " + b.L(t.center) + ") / " + b.L(t.width) + "), " +
                                       b.L(2.0 * t.slope) + ")))") +
                 ";");
        } else if constexpr (std::is_same_v<Type, Sigmoid>) {
          b.line("return " + b.times(t.height, logistic(t.slope, t.inflection)) + ";");
        } else if constexpr (std::is_same_v<Type, SigmoidDifference>) {
          b.line("return " +
                 b.times(t.height, b.max(b.L(0.0), b.min(b.L(1.0), logistic(t.rising, t.left) + " - " +
                                                                       logistic(t.falling, t.right)))) +
                 ";");
        } else if constexpr (std::is_same_v<Type, SigmoidProduct>) {
          // psigmf's `1 / A * 1 / B` is ((1 / A) * 1) / B.
          b.line("return " +
                 b.times(t.height, "((" + b.L(1.0) + " / (" + b.L(1.0) + " + " + exp + "(" + b.L(-t.rising) +
                                       " * (x - " + b.L(t.left) + "))) * " + b.L(1.0) + ") / (" + b.L(1.0) +
                                       " + " + exp + "(" + b.L(-t.falling) + " * (x - " + b.L(t.right) +
                                       "))))") +
                 ";");
        } else if constexpr (std::is_same_v<Type, SShape>) {
          b.line("return " +
                 b.times(t.height,
                         helpers.use("fz_m_s_part") + "(x, " + b.L(t.start) + ", " + b.L(t.end) + ")") +
                 ";");
        } else if constexpr (std::is_same_v<Type, ZShape>) {
          b.line("return " +
                 b.times(t.height,
                         helpers.use("fz_m_z_part") + "(x, " + b.L(t.start) + ", " + b.L(t.end) + ")") +
                 ";");
        } else if constexpr (std::is_same_v<Type, PiShape>) {
          const double a = t.bottom_left, bb = t.top_left, c = t.top_right, d = t.bottom_right;
          b.line(b.T() + " y;");
          b.line("if (x <= " + b.L(a) + ")");
          b.line("  y = " + b.L(0.0) + ";");
          b.line("else if (x <= " + b.L((a + bb) / 2.0) + ")");
          b.line("  y = " + b.L(2.0) + " * " + pow + "((x - " + b.L(a) + ") / " + b.L(bb - a) + ", " +
                 b.L(2.0) + ");");
          b.line("else if (x < " + b.L(bb) + ")");
          b.line("  y = " + b.L(1.0) + " - " + b.L(2.0) + " * " + pow + "((x - " + b.L(bb) + ") / " +
                 b.L(bb - a) + ", " + b.L(2.0) + ");");
          b.line("else if (x <= " + b.L(c) + ")");
          b.line("  y = " + b.L(1.0) + ";");
          b.line("else if (x <= " + b.L((c + d) / 2.0) + ")");
          b.line("  y = " + b.L(1.0) + " - " + b.L(2.0) + " * " + pow + "((x - " + b.L(c) + ") / " +
                 b.L(d - c) + ", " + b.L(2.0) + ");");
          b.line("else if (x < " + b.L(d) + ")");
          b.line("  y = " + b.L(2.0) + " * " + pow + "((x - " + b.L(d) + ") / " + b.L(d - c) + ", " +
                 b.L(2.0) + ");");
          b.line("else");
          b.line("  y = " + b.L(0.0) + ";");
          b.line("return " + b.times(t.height, "y") + ";");
        } else {
          done = false;
        }
      },
      shape);
  if (!done) return membership_function(shape, name, comment, scalar, helpers);  // not a .fis type
  return b.text(comment, "static " + scalar.type() + " " + name + "(" + scalar.type() + " x)");
}

}  // namespace fuzzynav::export_c::detail
