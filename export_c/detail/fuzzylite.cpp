// SPDX-License-Identifier: GPL-3.0-or-later
// The evaluation under fuzzylite 6 semantics, as straight-line C: docs/engine.md's rules step by
// step (lock-range on the inputs; the memberships the rules read; each enabled rule block's
// activation method computing and triggering its rules, with consequent hedges carried over;
// each output's activated terms aggregated and defuzzified; default, lock-previous and
// lock-range). What the engine decides at compile time is decided here too, and the rest is
// unrolled: one statement per rule, one C function per term, one sample table per output term.
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <variant>

#include "export_c/detail/function_c.hpp"
#include "export_c/detail/generator.hpp"
#include "export_c/detail/terms.hpp"
#include "export_c/export_c.hpp"
#include "fuzzy_engine/function.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/operators.hpp"

namespace fuzzynav::export_c::detail {

std::string input_variable(std::size_t i) { return "x" + std::to_string(i); }

std::string indent_lines(const std::vector<std::string>& lines, const std::string& indent) {
  std::string text;
  for (const std::string& line : lines)
    text += line.empty() ? "\n" : (line[0] == '#' ? line : indent + line) + "\n";  // directives unindented
  return text;
}

std::vector<std::string> input_statements(const fuzzy::EngineModel& model, const std::vector<bool>& used,
                                          const Scalar& scalar, Helpers& helpers) {
  std::vector<std::string> lines;
  lines.push_back("/* A NaN input: status 1 (the outputs are still what the engine gives). */");
  for (std::size_t i = 0; i < model.inputs.size(); ++i)
    lines.push_back("if (inputs[" + std::to_string(i) + "] != inputs[" + std::to_string(i) +
                    "]) status = 1;");
  for (std::size_t i = 0; i < model.inputs.size(); ++i) {
    if (!used[i]) continue;
    const fuzzy::InputVariable& in = model.inputs[i];
    std::string value = (scalar.single ? "(float)inputs[" : "inputs[") + std::to_string(i) + "]";
    if (in.lock_range)
      value = helpers.use("fz_bound") + "(" + value + ", " + scalar.literal(in.minimum) + ", " +
              scalar.literal(in.maximum) + ")";
    lines.push_back("const " + scalar.type() + " " + input_variable(i) + " = " + value + ";  /* " +
                    comment_text(in.name) + (in.lock_range ? ", lock-range" : "") + " */");
  }
  return lines;
}

namespace {

using namespace fuzzy;

constexpr double kMachEps = 1e-6;  // fuzzylite::macheps: a rule fires at degree >= 1e-6

bool is_integral(DefuzzifierKind kind) {
  return kind != DefuzzifierKind::WeightedAverage && kind != DefuzzifierKind::WeightedSum;
}

// One consequent that can activate an output: rule `rule` (global index) of block `block`,
// its consequent `consequent`, on term `term`, with the block's implication.
struct Slot {
  std::size_t block = 0, rule = 0, consequent = 0;
  std::int32_t term = 0;
  std::optional<TNorm> implication;
};

enum class OutputKind {
  Disabled,  // NaN (fuzzylite leaves a disabled output's value alone: NaN in a fresh engine)
  Default,   // nothing activates it: always the default (or the previous value)
  NoRange,   // integral defuzzifier over an infinite range: NaN once activated
  Weighted,  // WeightedAverage / WeightedSum
  Combined,  // Maximum aggregation of one Minimum or AlgebraicProduct implication: per-term degrees
  General    // any other integral case: every activation folded at every sample
};

struct OutputPlan {
  OutputKind kind = OutputKind::Default;
  std::vector<Slot> slots;          // in static program order
  bool dynamic_order = false;       // a Highest/Lowest block feeds it: activations in a list
  bool deferred = false;            // Weighted, with a Function term over outputs: summed at defuzzification
  std::set<std::int32_t> terms;     // terms some slot activates
  TNorm combined = TNorm::Minimum;  // Combined
  std::size_t resolution = 0;       // integral
  double dx = 0.0;
  std::vector<double> x;  // sample points (padded with zeros to `padded` when Combined)
  std::size_t padded = 0;
};

// The Combined Centroid's sample tables are padded with zeros to a multiple of 8 (the SIMD
// kernels' smallest step), which adds nothing: the aggregated value at a padded sample is 0.
constexpr std::size_t kLanes = 8;

// The Centroid of an output whose activations combine per term, as one C function: the
// engine's clip-aggregate-sum kernel, with the compiler's SSE2 or AVX intrinsics where it
// targets them (and NAME_PORTABLE undefined), plain C99 elsewhere. `product`: AlgebraicProduct
// implication (degree * row) instead of Minimum.
std::string centroid_kernel(const std::string& name, bool product, const Scalar& s, const Helpers& h) {
  const std::string T = s.type(), L0 = s.literal(0.0);
  const bool f = s.single;
  const std::string sfx = f ? "_ps" : "_pd";
  const auto clip = [&](const std::string& pre, const std::string& row, const std::string& d) {
    return product ? pre + "mul" + sfx + "(" + d + ", " + row + ")"
                   : pre + "min" + sfx + "(" + row + ", " + d + ")";
  };
  // The engine's kernel: blocks of 4 registers of samples, the activated terms' clipped rows
  // folded into them by max, then the two sums; a tail of one register at a time.
  const auto simd = [&](const std::string& V, const std::string& pre, int lanes) {
    const std::string W = std::to_string(lanes), block = std::to_string(4 * lanes);
    const std::string zero = pre + "setzero" + sfx + "()";
    std::string t;
    t += "  " + V + " n0 = " + zero + ", n1 = n0, n2 = n0, n3 = n0, d0 = n0, d1 = n0, d2 = n0, d3 = n0;\n";
    t += "  " + T + " n[" + W + "], d[" + W + "];\n";
    t += "  int c = 0, k, l;\n";
    t += "  for (; c + " + block + " <= padded; c += " + block + ") {\n";
    t += "    " + V + " v0 = " + zero + ", v1 = v0, v2 = v0, v3 = v0;\n";
    t += "    for (k = 0; k < count; ++k) {\n";
    t += "      const " + T + " *r = rows[k] + c;\n";
    t += "      const " + V + " e = " + pre + "set1" + sfx + "(degrees[k]);\n";
    for (int q = 0; q < 4; ++q) {
      const std::string off = q == 0 ? "r" : "r + " + std::to_string(q * lanes), qs = std::to_string(q);
      t += "      v" + qs + " = " + pre + "max" + sfx + "(" +
           clip(pre, pre + "loadu" + sfx + "(" + off + ")", "e") + ", v" + qs + ");\n";
    }
    t += "    }\n";
    for (int q = 0; q < 4; ++q) {
      const std::string qs = std::to_string(q),
                        off = q == 0 ? "x + c" : "x + c + " + std::to_string(q * lanes);
      t += "    n" + qs + " = " + pre + "add" + sfx + "(n" + qs + ", " + pre + "mul" + sfx + "(v" + qs +
           ", " + pre + "loadu" + sfx + "(" + off + ")));\n";
      t += "    d" + qs + " = " + pre + "add" + sfx + "(d" + qs + ", v" + qs + ");\n";
    }
    t += "  }\n";
    t += "  for (; c < padded; c += " + W + ") {\n";
    t += "    " + V + " v0 = " + zero + ";\n";
    t += "    for (k = 0; k < count; ++k)\n";
    t += "      v0 = " + pre + "max" + sfx + "(" +
         clip(pre, pre + "loadu" + sfx + "(rows[k] + c)", pre + "set1" + sfx + "(degrees[k])") + ", v0);\n";
    t += "    n0 = " + pre + "add" + sfx + "(n0, " + pre + "mul" + sfx + "(v0, " + pre + "loadu" + sfx +
         "(x + c)));\n";
    t += "    d0 = " + pre + "add" + sfx + "(d0, v0);\n";
    t += "  }\n";
    const auto sum = [&](const std::string& v) {
      return pre + "add" + sfx + "(" + pre + "add" + sfx + "(" + v + "0, " + v + "1), " + pre + "add" + sfx +
             "(" + v + "2, " + v + "3))";
    };
    t += "  " + pre + "storeu" + sfx + "(n, " + sum("n") + ");\n";
    t += "  " + pre + "storeu" + sfx + "(d, " + sum("d") + ");\n";
    t += "  for (l = 1; l < " + W + "; ++l) {\n    n[0] += n[l];\n    d[0] += d[l];\n  }\n";
    t += "  return n[0] / d[0];\n";
    return t;
  };
  // The SSE2 version (every x86-64 compiler), an AVX version where the compiler targets AVX or
  // (GCC, Clang) can build one function for it, and a dispatcher.
  const std::string args =
      "(const " + T + " *const *rows, const " + T + " *degrees, int count, int padded, const " + T + " *x)";
  const std::string sse2 = name + "_sse2", avx = name + "_avx";
  std::string t = "/* The Centroid of an output whose activations combine per term (Maximum aggregation of\n";
  t += std::string(" * ") + (product ? "AlgebraicProduct" : "Minimum") + " implications): y = max(0, max_k " +
       (product ? "degrees[k] * rows[k][i]" : "min(rows[k][i], degrees[k])") + ") at each sample,\n";
  t += " * sum(y x) / sum(y) over `padded` samples (a multiple of 8; the padding adds 0), in SIMD\n";
  t += " * partial sums. Without SSE2 the evaluate function has its own plain loop instead. */\n";
  t += "#if defined(" + h.macro("SSE2") + ")\n";
  t += "#if !defined(" + h.macro("AVX") + ")\n";
  t += "static " + T + " " + sse2 + args + "\n{\n" + simd(f ? "__m128" : "__m128d", "_mm_", f ? 4 : 2) +
       "}\n#endif\n\n";
  t += "#if defined(" + h.macro("AVX") + ") || defined(" + h.macro("AVX_AT_RUN_TIME") + ")\n";
  t += "#if defined(" + h.macro("AVX_AT_RUN_TIME") + ")\n__attribute__((target(\"avx\")))\n#endif\n";
  t += "static " + T + " " + avx + args + "\n{\n" + simd(f ? "__m256" : "__m256d", "_mm256_", f ? 8 : 4) +
       "}\n";
  t += "#endif\n\n";
  t += "static " + T + " " + name + args + "\n{\n";
  t += "#if defined(" + h.macro("AVX") + ")\n";
  t += "  return " + avx + "(rows, degrees, count, padded, x);\n";
  t += "#elif defined(" + h.macro("AVX_AT_RUN_TIME") + ")\n";
  t += "  /* The CPU's features, not the model: AVX where this CPU has it. */\n";
  t += "  return __builtin_cpu_supports(\"avx\") ? " + avx + "(rows, degrees, count, padded, x)\n";
  t += "                                       : " + sse2 + "(rows, degrees, count, padded, x);\n";
  t += "#else\n";
  t += "  return " + sse2 + "(rows, degrees, count, padded, x);\n";
  t += "#endif\n}\n#endif\n";
  return t;
}

class Writer {
 public:
  Writer(const EngineModel& model, const Scalar& scalar, Helpers& helpers)
      : m_(model), s_(scalar), h_(helpers), input_used_(model.inputs.size(), false) {}

  Evaluation run() {
    for (const auto* terms : all_terms())
      for (const Term& term : *terms)
        if (const auto* f = std::get_if<Function>(&term.shape))
          reads_outputs_ = reads_outputs_ || fuzzy::reads_outputs(f->program);
    plan_outputs();
    write_accumulators();
    find_chained();
    for (std::size_t b = 0, first_rule = 0; b < m_.rule_blocks.size(); ++b) {
      if (m_.rule_blocks[b].enabled) write_block(b, first_rule);
      first_rule += m_.rule_blocks[b].rules.size();
    }
    for (std::size_t o = 0; o < m_.outputs.size(); ++o) write_output(o);

    Evaluation e;
    if (!kernels_.empty()) {
      const std::string portable = h_.macro("PORTABLE");
      e.preamble = "/* SIMD for the Centroid kernel where the compiler targets SSE2 or AVX (define " +
                   portable + " for\n * plain C everywhere). */\n";
      e.preamble +=
          "#if !defined(" + portable +
          ") && (defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2))\n";
      e.preamble += "#define " + h_.macro("SSE2") + " 1\n#include <emmintrin.h>\n";
      e.preamble += "#if defined(__AVX__)\n#define " + h_.macro("AVX") + " 1\n#include <immintrin.h>\n";
      e.preamble += "#elif defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))\n";
      e.preamble +=
          "#define " + h_.macro("AVX_AT_RUN_TIME") + " 1  /* an AVX kernel, used where the CPU has AVX */\n";
      e.preamble += "#include <immintrin.h>\n#endif\n#endif\n\n";
    }
    e.definitions = function_helpers(function_ops_, h_.prefix()) + definitions_;
    e.keeps_outputs = reads_outputs_;
    e.body = input_statements(m_, input_used_, s_, h_);
    if (!values_.empty()) {
      e.body.push_back("");
      e.body.push_back(
          "/* Membership degrees the rules read (hedges applied where a proposition has them). */");
      e.body.insert(e.body.end(), values_.begin(), values_.end());
    }
    if (uses_nan_free_) {
      // Without a NaN degree (the common case), fuzzylite's NaN-ignoring min and max are the
      // plain ones: rules of Minimum `and`s and Maximum `or`s then take the faster form.
      std::string test;
      for (const std::string& name : value_names_)
        test += (test.empty() ? "" : " || ") + name + " != " + name;
      e.body.push_back("const int nan_free = " + (test.empty() ? std::string("1") : "!(" + test + ")") + ";");
    }
    if (!accumulators_.empty()) {
      e.body.push_back("");
      e.body.push_back("/* What the rules activate, per output. */");
      e.body.insert(e.body.end(), accumulators_.begin(), accumulators_.end());
    }
    if (uses_d_) e.body.push_back(s_.type() + " d;  /* a rule's degree */");
    if (uses_t_) e.body.push_back(s_.type() + " t;  /* the running degree of its consequents */");
    if (uses_v_) e.body.push_back(s_.type() + " v;  /* what one consequent activates */");
    if (uses_f_) e.body.push_back("int f;  /* whether the rule fired */");
    e.body.insert(e.body.end(), blocks_.begin(), blocks_.end());
    e.body.push_back("");
    e.body.insert(e.body.end(), outputs_.begin(), outputs_.end());
    if (!uses_state_) e.body.push_back("(void)state;");
    e.stack_doubles = stack_;
    e.notes = notes_;
    return e;
  }

 private:
  std::string L(double v) const { return s_.literal(v); }
  std::vector<const std::vector<Term>*> all_terms() const {
    std::vector<const std::vector<Term>*> all;
    for (const InputVariable& in : m_.inputs) all.push_back(&in.terms);
    for (const OutputVariable& out : m_.outputs) all.push_back(&out.terms);
    return all;
  }
  std::string T() const { return s_.type(); }

  // ---- inputs and memberships -----------------------------------------------------------------

  std::string input(std::size_t i) {
    input_used_[i] = true;
    return input_variable(i);
  }

  // The value of a Constant or Linear term, marking the inputs a Linear term reads as used.
  std::string value_of(const TermShape& shape) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < m_.inputs.size(); ++i) names.push_back(input_variable(i));
    if (const auto* linear = std::get_if<Linear>(&shape))
      for (std::size_t i = 0; i < m_.inputs.size() && i < linear->coefficients.size(); ++i) input(i);
    return term_value(shape, names, s_);
  }

  // A call of the C function of Function term `shape` (written once per `key`) at `x`, with the
  // variables it reads: the inputs after lock-range, and the outputs' values as fuzzylite's
  // getValue() returns them now, which state->last holds (the previous evaluation's until an
  // output is defuzzified: write_output updates it right after each output, in order).
  std::string function_call(const TermShape& shape, const std::string& key, const std::string& comment,
                            const std::string& x) {
    const Function& function = std::get<Function>(shape);
    auto it = functions_.find(key);
    if (it == functions_.end()) {
      const std::string name = h_.local("fn_") + key;
      FunctionC c =
          function_c(function, name, comment + ": Function " + function.formula, h_.prefix(), function_ops_);
      definitions_ += c.definition + "\n";
      it = functions_.emplace(key, std::make_pair(name, std::move(c))).first;
    }
    const auto& [name, c] = it->second;
    std::string call = name + "(" + x;
    for (int i : c.inputs) call += ", " + input(static_cast<std::size_t>(i));
    for (int o : c.outputs) {
      uses_state_ = true;
      call += ", state->last[" + std::to_string(o) + "]";
    }
    call += ")";
    return s_.single ? "(float)" + call : call;
  }

  // A Function term over variables: evaluated at every sample point in every evaluation.
  bool is_dynamic_function(std::size_t o, std::int32_t t) const {
    const auto* f = std::get_if<Function>(&m_.outputs[o].terms[static_cast<std::size_t>(t)].shape);
    return f != nullptr && fuzzy::reads_variables(f->program);
  }

  // The membership function of input term (i, t), written once.
  std::string input_mf(std::size_t i, std::size_t t) {
    const auto key = std::make_pair(i, t);
    if (auto it = input_mf_.find(key); it != input_mf_.end()) return it->second;
    const std::string name = h_.local("mf_") + std::to_string(i) + "_" + std::to_string(t);
    const InputVariable& in = m_.inputs[i];
    definitions_ += membership_function(in.terms[t].shape, name,
                                        "input " + in.name + ", term " + in.terms[t].name + ": " +
                                            term_description(in.terms[t].shape),
                                        s_, h_) +
                    "\n";
    input_mf_.emplace(key, name);
    return name;
  }

  // The membership of (i, t) at the input value, as a variable m<k>.
  std::string slot(std::size_t i, std::size_t t) {
    const auto key = std::make_pair(i, t);
    if (auto it = slots_.find(key); it != slots_.end()) return it->second;
    const TermShape& shape = m_.inputs[i].terms[t].shape;
    std::string value;
    if (std::holds_alternative<Constant>(shape) || std::holds_alternative<Linear>(shape))
      value = value_of(shape);
    else if (std::holds_alternative<Function>(shape))
      value = function_call(shape, "in" + std::to_string(i) + "_" + std::to_string(t),
                            "input " + m_.inputs[i].name + ", term " + m_.inputs[i].terms[t].name, input(i));
    else
      value = input_mf(i, t) + "(" + input(i) + ")";
    const std::string name = "m" + std::to_string(slots_.size());
    value_names_.push_back(name);
    values_.push_back("const " + T() + " " + name + " = " + value + ";  /* " +
                      comment_text(m_.inputs[i].name) + " is " + comment_text(m_.inputs[i].terms[t].name) +
                      " */");
    ++stack_;
    slots_.emplace(key, name);
    return name;
  }

  // Hedges applied to `value`, the one next to the term first (fuzzylite's order).
  std::string apply_hedges(const std::vector<Hedge>& hedges, std::string value) {
    for (std::size_t k = hedges.size(); k-- > 0;) value = call(h_, hedge_helper(hedges[k]), value);
    return value;
  }

  // Chained inference: `Power is HIGH` reads the degree to which the rules so far activated HIGH
  // (docs/engine.md): r<o>_<t>, the running fold of those activations, which trigger() updates.
  std::string chained_var(std::size_t o, std::int32_t t) const {
    return "r" + std::to_string(o) + "_" + std::to_string(t);
  }

  std::string output_proposition(const Proposition& p) {
    const auto o = static_cast<std::size_t>(p.variable);
    const bool any = p.term == kNoTerm || (!p.hedges.empty() && p.hedges.back() == Hedge::Any);
    if (!m_.outputs[o].enabled) return L(0.0);  // a disabled output reads 0
    if (any) {
      double value = 1.0;
      const std::size_t n = p.hedges.size() - (!p.hedges.empty() && p.hedges.back() == Hedge::Any ? 1 : 0);
      for (std::size_t k = n; k-- > 0;) value = fuzzy::hedge(p.hedges[k], value);
      return L(value);
    }
    return apply_hedges(p.hedges, chained_var(o, p.term));
  }

  // The (output, term) pairs some proposition reads (chained inference).
  void find_chained() {
    for (const RuleBlock& block : m_.rule_blocks)
      for (const Rule& rule : block.rules)
        for (const Proposition& p : rule.propositions) {
          if (p.kind != VariableKind::Output || p.term == kNoTerm) continue;
          if (!p.hedges.empty() && p.hedges.back() == Hedge::Any) continue;
          const auto o = static_cast<std::size_t>(p.variable);
          if (m_.outputs[o].enabled) chained_.insert({o, p.term});
        }
    for (const auto& [o, t] : chained_) {
      accumulators_.push_back(T() + " " + chained_var(o, t) + " = " + L(0.0) +
                              ";  /* chained: " + comment_text(m_.outputs[o].name) + " is " +
                              comment_text(m_.outputs[o].terms[static_cast<std::size_t>(t)].name) +
                              " so far */");
      accumulators_.push_back("(void)" + chained_var(o, t) + ";");
      ++stack_;
    }
  }

  // What a proposition of an antecedent reads: a variable or a constant.
  std::string proposition(const Proposition& p) {
    if (p.kind == VariableKind::Output) return output_proposition(p);
    const InputVariable& in = m_.inputs[static_cast<std::size_t>(p.variable)];
    const bool any = p.term == kNoTerm || (!p.hedges.empty() && p.hedges.back() == Hedge::Any);
    if (!in.enabled) return L(0.0);  // fuzzylite: 0 over a disabled variable, hedges or not
    if (any) {  // `x is [hedges] any`: the term is never evaluated, the hedges apply to 1
      double value = 1.0;
      const std::size_t n = p.hedges.size() - (!p.hedges.empty() && p.hedges.back() == Hedge::Any ? 1 : 0);
      for (std::size_t k = n; k-- > 0;) value = fuzzy::hedge(p.hedges[k], value);
      return L(value);
    }
    const std::string base = slot(static_cast<std::size_t>(p.variable), static_cast<std::size_t>(p.term));
    if (p.hedges.empty()) return base;
    const auto key = std::make_pair(base, p.hedges);
    if (auto it = hedged_.find(key); it != hedged_.end()) return it->second;
    const std::string name = "h" + std::to_string(hedged_.size());
    value_names_.push_back(name);
    values_.push_back("const " + T() + " " + name + " = " + apply_hedges(p.hedges, base) + ";");
    ++stack_;
    hedged_.emplace(key, name);
    return name;
  }

  // A rule's degree as C: the postfix program turned back into a tree, each operator the block's
  // norm, in the same nesting (so the same rounding) as the engine. A deep tree is split into
  // temporaries (compilers limit nesting: clang to 256 brackets). `fast`, when not empty, is the
  // same tree with plain min/max for when no membership degree is NaN (every operator of the
  // rule is a Minimum `and` or a Maximum `or`, which then never see a NaN).
  struct Degree {
    std::vector<std::string> temporaries;
    std::string exact, fast;
  };

  Degree antecedent(const Rule& rule, const RuleBlock& block) {
    constexpr int kMaxDepth = 24;
    struct Operand {
      std::string exact, fast;
      int depth = 0;
    };
    Degree result;
    std::vector<Operand> stack;
    const TNorm conjunction = block.conjunction.value_or(TNorm::Minimum);
    const SNorm disjunction = block.disjunction.value_or(SNorm::Maximum);
    bool plain = true;  // only Minimum `and`s and Maximum `or`s
    bool operators = false;
    for (const AntecedentNode& node : rule.antecedent) {
      if (node.kind == AntecedentNode::Kind::Proposition) {
        const Proposition& p = rule.propositions[static_cast<std::size_t>(node.proposition)];
        if (p.kind == VariableKind::Output) plain = false;  // an activation degree may be NaN
        const std::string value = proposition(p);
        stack.push_back({value, value, 0});
        continue;
      }
      const Operand b = stack.back();
      stack.pop_back();
      const Operand a = stack.back();
      stack.pop_back();
      const bool is_and = node.kind == AntecedentNode::Kind::And;
      operators = true;
      plain = plain && (is_and ? conjunction == TNorm::Minimum : disjunction == SNorm::Maximum);
      Operand c;
      c.exact = is_and ? call(h_, tnorm_helper(conjunction), a.exact, b.exact)
                       : call(h_, snorm_helper(disjunction), a.exact, b.exact);
      c.fast = "(" + a.fast + (is_and ? " < " : " > ") + b.fast + " ? " + a.fast + " : " + b.fast + ")";
      c.depth = std::max(a.depth, b.depth) + 1;
      if (c.depth > kMaxDepth) {
        const std::string name = "e" + std::to_string(result.temporaries.size());
        result.temporaries.push_back("const " + T() + " " + name + " = " + c.exact + ";");
        c = {name, name, 0};
        plain = false;  // (no fast form for split trees)
      }
      stack.push_back(c);
    }
    const auto weighted = [&](const std::string& degree) {
      return rule.weight == 1.0 ? degree : L(rule.weight) + " * " + degree;  // 1 * v == v exactly
    };
    result.exact = weighted(stack.back().exact);
    // The fast form duplicates operands (a < b ? a : b): only for small trees.
    if (plain && operators && stack.back().depth <= 6) {
      result.fast = weighted(stack.back().fast);
      uses_nan_free_ = true;
    }
    return result;
  }

  // `target = degree;` (a block with the temporaries if there are any).
  void assign(std::vector<std::string>& out, const std::string& indent, const std::string& target,
              const Degree& degree) {
    if (!degree.temporaries.empty()) {
      out.push_back(indent + "{");
      for (const std::string& t : degree.temporaries) out.push_back(indent + "  " + t);
      out.push_back(indent + "  " + target + " = " + degree.exact + ";");
      out.push_back(indent + "}");
    } else if (!degree.fast.empty()) {
      out.push_back(indent + target + " = nan_free ? " + degree.fast + " : " + degree.exact + ";");
    } else {
      out.push_back(indent + target + " = " + degree.exact + ";");
    }
  }

  static std::string term_description(const TermShape& shape);

  // ---- outputs: what activates them and how they are defuzzified -----------------------------

  void plan_outputs() {
    plans_.resize(m_.outputs.size());
    for (std::size_t b = 0, r0 = 0; b < m_.rule_blocks.size(); ++b) {
      const RuleBlock& block = m_.rule_blocks[b];
      const ActivationKind kind = block.activation.value_or(Activation{}).kind;
      for (std::size_t r = 0; r < block.rules.size(); ++r) {
        const Rule& rule = block.rules[r];
        for (std::size_t c = 0; c < rule.consequents.size(); ++c) {
          const Proposition& p = rule.consequents[c];
          const auto o = static_cast<std::size_t>(p.variable);
          if (!block.enabled || !m_.outputs[o].enabled || !rule.enabled) continue;
          OutputPlan& plan = plans_[o];
          plan.slots.push_back({b, r0 + r, c, p.term, block.implication});
          plan.terms.insert(p.term);
          if (kind == ActivationKind::Highest || kind == ActivationKind::Lowest) plan.dynamic_order = true;
        }
      }
      r0 += block.rules.size();
    }
    for (std::size_t o = 0; o < m_.outputs.size(); ++o) {
      const OutputVariable& out = m_.outputs[o];
      OutputPlan& plan = plans_[o];
      if (!out.enabled) {
        plan.kind = OutputKind::Disabled;
        continue;
      }
      if (plan.slots.empty() || !out.defuzzifier) {
        plan.kind = OutputKind::Default;
        continue;
      }
      if (!is_integral(out.defuzzifier->kind)) {
        plan.kind = OutputKind::Weighted;
        // The engine evaluates the terms at defuzzification, where a Function term reads the new
        // values of the outputs before this one: keep the activations in order, sum them then.
        for (std::int32_t t : plan.terms)
          if (const auto* f = std::get_if<Function>(&out.terms[static_cast<std::size_t>(t)].shape))
            plan.deferred = plan.deferred || fuzzy::reads_outputs(f->program);
        continue;
      }
      if (!std::isfinite(out.minimum + out.maximum)) {
        plan.kind = OutputKind::NoRange;
        continue;
      }
      plan.resolution = static_cast<std::size_t>(out.defuzzifier->resolution);
      plan.dx = (out.maximum - out.minimum) / out.defuzzifier->resolution;
      plan.x.resize(plan.resolution);
      for (std::size_t i = 0; i < plan.resolution; ++i)
        plan.x[i] = out.minimum + (static_cast<double>(i) + 0.5) * plan.dx;
      plan.kind = combinable(o) ? OutputKind::Combined : OutputKind::General;
      if (plan.kind == OutputKind::Combined) plan.combined = *plan.slots.front().implication;
      // Without an aggregation only one consequent can activate the output (the engine checks):
      // its order does not matter.
      if (!out.aggregation) plan.dynamic_order = false;
      plan.padded = plan.kind == OutputKind::Combined ? (plan.resolution + kLanes - 1) / kLanes * kLanes
                                                      : plan.resolution;
      plan.x.resize(plan.padded, 0.0);
    }
  }

  // Maximum aggregation, one implication (Minimum or AlgebraicProduct) for every activation,
  // and finite, non-negative samples: then max_k I(row, d_k) == I(row, max_k d_k) exactly, and
  // the fold from 0 is max(0, ...): each activated term needs only its largest degree.
  bool combinable(std::size_t o) const {
    const OutputVariable& out = m_.outputs[o];
    const OutputPlan& plan = plans_[o];
    if (!out.aggregation || *out.aggregation != SNorm::Maximum) return false;
    const std::optional<TNorm> implication = plan.slots.front().implication;
    for (const Slot& slot : plan.slots)
      if (slot.implication != implication) return false;
    if (!implication || (*implication != TNorm::Minimum && *implication != TNorm::AlgebraicProduct))
      return false;
    const double dx = (out.maximum - out.minimum) / out.defuzzifier->resolution;
    const int n = out.defuzzifier->resolution;
    for (std::int32_t t : plan.terms) {
      const TermShape& shape = out.terms[static_cast<std::size_t>(t)].shape;
      if (std::holds_alternative<Linear>(shape) || is_dynamic_function(o, t)) return false;
      for (int i = 0; i < n; ++i) {
        const double left = membership(shape, out.minimum + (static_cast<double>(i) + 0.5) * dx);
        if (!(std::isfinite(left) && left >= 0.0)) return false;
        if (out.defuzzifier->kind != DefuzzifierKind::Bisector) continue;
        const double right = membership(shape, out.maximum - (static_cast<double>(i) + 0.5) * dx);
        if (!(std::isfinite(right) && right >= 0.0)) return false;
      }
    }
    return true;
  }

  std::string out_var(const char* what, std::size_t o) const { return what + std::to_string(o); }
  std::string combined_var(std::size_t o, std::int32_t t) const {
    return "c" + std::to_string(o) + "_" + std::to_string(t);
  }
  std::string slot_var(const char* what, std::size_t o, std::size_t s) const {
    return what + std::to_string(o) + "_" + std::to_string(s);
  }

  void write_accumulators() {
    for (std::size_t o = 0; o < m_.outputs.size(); ++o) {
      const OutputPlan& plan = plans_[o];
      const std::string name = comment_text(m_.outputs[o].name);
      switch (plan.kind) {
        case OutputKind::Disabled:
        case OutputKind::Default:
          break;
        case OutputKind::NoRange:
          accumulators_.push_back("int a" + std::to_string(o) + " = 0;  /* " + name + " activated */");
          break;
        case OutputKind::Weighted:
          if (plan.deferred) {
            const std::string k = std::to_string(plan.slots.size());
            accumulators_.push_back("int a" + std::to_string(o) + " = 0, l" + std::to_string(o) + "[" + k +
                                    "] = {0}, n" + std::to_string(o) + " = 0;  /* " + name +
                                    ": activated; the consequents in order, */");
            accumulators_.push_back(T() + " g" + std::to_string(o) + "[" + k + "] = {" + L(0.0) +
                                    "};  /* and their degrees */");
            stack_ += plan.slots.size() * 2;
          } else if (m_.outputs[o].defuzzifier->kind == DefuzzifierKind::WeightedSum) {
            accumulators_.push_back("int a" + std::to_string(o) + " = 0;  /* " + name +
                                    ": activated; sum of w z */");
            accumulators_.push_back(T() + " " + out_var("ws", o) + " = " + L(0.0) + ";");
          } else {
            accumulators_.push_back("int a" + std::to_string(o) + " = 0;  /* " + name +
                                    ": activated; sum of w z, sum of w */");
            accumulators_.push_back(T() + " " + out_var("ws", o) + " = " + L(0.0) + ", " + out_var("ww", o) +
                                    " = " + L(0.0) + ";");
          }
          stack_ += 2;
          break;
        case OutputKind::Combined: {
          accumulators_.push_back("int a" + std::to_string(o) + " = 0;  /* " + name +
                                  ": activated; each term's largest degree */");
          std::string line = T();
          for (std::int32_t t : plan.terms)
            line +=
                std::string(line.size() > T().size() ? "," : "") + " " + combined_var(o, t) + " = " + L(0.0);
          accumulators_.push_back(line + ";");
          stack_ += plan.terms.size();
          break;
        }
        case OutputKind::General: {
          accumulators_.push_back("int a" + std::to_string(o) + " = 0;  /* " + name + ": activated */");
          const std::string k = std::to_string(plan.slots.size());
          if (plan.dynamic_order) {
            accumulators_.push_back("int l" + std::to_string(o) + "[" + k + "] = {0}, n" + std::to_string(o) +
                                    " = 0;  /* the activated consequents in order, */");
            accumulators_.push_back(T() + " g" + std::to_string(o) + "[" + k + "] = {" + L(0.0) +
                                    "};  /* and their degrees */");
          } else {
            for (std::size_t s = 0; s < plan.slots.size() && m_.outputs[o].aggregation; ++s)
              accumulators_.push_back("int " + slot_var("f", o, s) + " = 0;  /* rule " +
                                      std::to_string(plan.slots[s].rule + 1) + ", consequent " +
                                      std::to_string(plan.slots[s].consequent + 1) +
                                      " activated, to degree */");
            std::string line = T();
            for (std::size_t s = 0; s < plan.slots.size(); ++s)
              line += std::string(s ? "," : "") + " " + slot_var("g", o, s) + " = " + L(0.0);
            accumulators_.push_back(line + ";");
          }
          stack_ += plan.slots.size() * 2;
          break;
        }
      }
    }
  }

  // The value the consequent's term gives a weighted defuzzifier at degree `w`.
  std::string weighted_value(std::size_t o, std::int32_t t, const std::string& w) {
    const OutputVariable& out = m_.outputs[o];
    const TermShape& shape = out.terms[static_cast<std::size_t>(t)].shape;
    if (std::holds_alternative<Constant>(shape) || std::holds_alternative<Linear>(shape))
      return value_of(shape);
    if (std::holds_alternative<Function>(shape)) {
      // TakagiSugeno and Tsukamoto alike: a Function is evaluated at the degree (docs/engine.md).
      return function_call(shape, "out" + std::to_string(o) + "_" + std::to_string(t),
                           "output " + out.name + ", term " + out.terms[static_cast<std::size_t>(t)].name, w);
    }
    // Automatic treats each term by its own type: Constant and Linear their value, the others
    // their Tsukamoto value, as fuzzylite does (docs/engine.md).
    const bool takagi_sugeno = out.defuzzifier->weighted_type == WeightedType::TakagiSugeno;
    if (takagi_sugeno || !has_tsukamoto_formula(shape)) return output_mf(o, t) + "(" + w + ")";
    const bool calls_membership = std::holds_alternative<SShape>(shape) ||
                                  std::holds_alternative<ZShape>(shape) ||
                                  std::holds_alternative<Concave>(shape);
    const std::string mf = calls_membership ? output_mf(o, t) : std::string();
    const auto key = std::make_pair(o, static_cast<std::size_t>(t));
    auto it = tsukamoto_.find(key);
    if (it == tsukamoto_.end()) {
      const std::string name = h_.local("tsukamoto_") + std::to_string(o) + "_" + std::to_string(t);
      definitions_ += tsukamoto_function(shape, name, mf, out.minimum, out.maximum,
                                         "Tsukamoto value of output " + out.name + ", term " +
                                             out.terms[static_cast<std::size_t>(t)].name,
                                         s_, h_) +
                      "\n";
      it = tsukamoto_.emplace(key, name).first;
    }
    return it->second + "(" + w + ")";
  }

  std::string output_mf(std::size_t o, std::int32_t t) {
    const auto key = std::make_pair(o, static_cast<std::size_t>(t));
    if (auto it = output_mf_.find(key); it != output_mf_.end()) return it->second;
    const OutputVariable& out = m_.outputs[o];
    const Term& term = out.terms[static_cast<std::size_t>(t)];
    const std::string name = h_.local("omf_") + std::to_string(o) + "_" + std::to_string(t);
    definitions_ +=
        membership_function(
            term.shape, name,
            "output " + out.name + ", term " + term.name + ": " + term_description(term.shape), s_, h_) +
        "\n";
    output_mf_.emplace(key, name);
    return name;
  }

  // The statements that add one activation (degree in `t`) to output o's accumulators.
  void activate(std::vector<std::string>& lines, const std::string& indent, std::size_t o, std::size_t s) {
    OutputPlan& plan = plans_[o];
    const Slot& slot = plan.slots[s];
    const std::string a = "a" + std::to_string(o);
    switch (plan.kind) {
      case OutputKind::Disabled:
      case OutputKind::Default:
        return;  // (never: a slot exists only for an output that can be activated)
      case OutputKind::NoRange:
        lines.push_back(indent + a + " = 1;");
        return;
      case OutputKind::Weighted:
        lines.push_back(indent + a + " = 1;");
        if (plan.deferred) {
          const std::string n = "n" + std::to_string(o);
          lines.push_back(indent + "l" + std::to_string(o) + "[" + n + "] = " + std::to_string(s) + ";");
          lines.push_back(indent + "g" + std::to_string(o) + "[" + n + "++] = t;");
          return;
        }
        lines.push_back(indent + out_var("ws", o) + " += t * " + weighted_value(o, slot.term, "t") + ";");
        if (m_.outputs[o].defuzzifier->kind != DefuzzifierKind::WeightedSum)
          lines.push_back(indent + out_var("ww", o) + " += t;");
        return;
      case OutputKind::Combined: {
        const std::string c = combined_var(o, slot.term);
        lines.push_back(indent + a + " = 1;");
        // A NaN degree: Minimum ignores it (the term unclipped, as at degree +inf); a product
        // with it is NaN, which the Maximum aggregation ignores (no contribution).
        if (plan.combined == TNorm::Minimum) lines.push_back(indent + "if (t != t) " + c + " = INFINITY;");
        lines.push_back(indent + "if (" + c + " < t) " + c + " = t;");
        return;
      }
      case OutputKind::General:
        lines.push_back(indent + a + " = 1;");
        if (plan.dynamic_order) {
          const std::string n = "n" + std::to_string(o);
          lines.push_back(indent + "l" + std::to_string(o) + "[" + n + "] = " + std::to_string(s) + ";");
          lines.push_back(indent + "g" + std::to_string(o) + "[" + n + "++] = t;");
        } else {
          if (m_.outputs[o].aggregation) lines.push_back(indent + slot_var("f", o, s) + " = 1;");
          lines.push_back(indent + slot_var("g", o, s) + " = t;");
        }
        return;
    }
  }

  // fuzzylite's Rule::trigger for a rule whose degree is in `degree` (it fired): each
  // consequent of an enabled output passes the running degree through its hedges and
  // activates its term (the hedged degree carries over to the next consequent).
  void trigger(std::vector<std::string>& lines, const std::string& indent, std::size_t b,
               std::size_t global_rule, const Rule& rule, const std::string& degree) {
    bool any_enabled = false;
    for (const Proposition& p : rule.consequents)
      any_enabled = any_enabled || m_.outputs[static_cast<std::size_t>(p.variable)].enabled;
    if (!any_enabled) return;  // every consequent's output is disabled: nothing happens
    uses_t_ = true;
    lines.push_back(indent + "t = " + degree + ";");
    for (std::size_t c = 0; c < rule.consequents.size(); ++c) {
      const Proposition& p = rule.consequents[c];
      const auto o = static_cast<std::size_t>(p.variable);
      if (!m_.outputs[o].enabled) continue;  // skipped, hedges included
      if (!p.hedges.empty()) lines.push_back(indent + "t = " + apply_hedges(p.hedges, "t") + ";");
      if (chained_.count({o, p.term})) {
        // fuzzylite's Aggregated::activationDegree: the aggregation folded from 0, or the sum.
        const std::string r = chained_var(o, p.term);
        const auto& aggregation = m_.outputs[o].aggregation;
        lines.push_back(indent + r + " = " +
                        (aggregation ? call(h_, snorm_helper(*aggregation), r, "t") : r + " + t") + ";");
      }
      const OutputPlan& plan = plans_[o];
      for (std::size_t s = 0; s < plan.slots.size(); ++s)
        if (plan.slots[s].block == b && plan.slots[s].rule == global_rule && plan.slots[s].consequent == c)
          activate(lines, indent, o, s);
    }
  }

  // Whether the rule's triggering can be written without a branch: every consequent goes to an
  // output whose activation is a flag and a running maximum or a per-consequent slot (the
  // common case), so `fired ? degree : 0` and flags replace the `if`: a rule's firing depends on
  // the inputs, and a mispredicted branch per rule costs more than the few extra operations.
  bool branchless(const Rule& rule) const {
    for (const Proposition& p : rule.consequents) {
      const auto o = static_cast<std::size_t>(p.variable);
      if (!m_.outputs[o].enabled) continue;
      if (chained_.count({o, p.term})) return false;  // a later rule reads what it activates
      const OutputPlan& plan = plans_[o];
      const bool flat = plan.kind == OutputKind::Combined || plan.kind == OutputKind::NoRange ||
                        (plan.kind == OutputKind::General && !plan.dynamic_order);
      if (!flat) return false;
    }
    return true;
  }

  // trigger() without a branch: `f` tells whether the rule fired (degree in `d`).
  void trigger_branchless(std::vector<std::string>& lines, std::size_t b, std::size_t global_rule,
                          const Rule& rule) {
    bool any_enabled = false;
    for (const Proposition& p : rule.consequents)
      any_enabled = any_enabled || m_.outputs[static_cast<std::size_t>(p.variable)].enabled;
    if (!any_enabled) {
      lines.push_back("(void)d;  /* the rule concludes only disabled outputs */");
      return;
    }
    bool needs_t = false;  // some consequent reads the running degree (not only a flag)
    for (const Proposition& p : rule.consequents) {
      const auto o = static_cast<std::size_t>(p.variable);
      needs_t = needs_t || (m_.outputs[o].enabled && plans_[o].kind != OutputKind::NoRange);
    }
    uses_f_ = true;
    lines.push_back("f = " + fires("d") + ";");
    if (needs_t) {
      uses_t_ = true;
      lines.push_back("t = d;");
    }
    bool hedged = false;  // whether t may be NaN (a hedge of a fired degree can make it so)
    for (std::size_t c = 0; c < rule.consequents.size(); ++c) {
      const Proposition& p = rule.consequents[c];
      const auto o = static_cast<std::size_t>(p.variable);
      if (!m_.outputs[o].enabled) continue;
      if (!p.hedges.empty() && needs_t) {
        lines.push_back("t = " + apply_hedges(p.hedges, "t") + ";");
        hedged = true;
      }
      const OutputPlan& plan = plans_[o];
      const std::string a = "a" + std::to_string(o);
      for (std::size_t s = 0; s < plan.slots.size(); ++s) {
        if (!(plan.slots[s].block == b && plan.slots[s].rule == global_rule && plan.slots[s].consequent == c))
          continue;
        lines.push_back(a + " |= f;");
        if (plan.kind == OutputKind::Combined) {
          uses_v_ = true;
          const std::string cv = combined_var(o, plan.slots[s].term);
          lines.push_back("v = f ? t : " + L(0.0) + ";");
          // A NaN degree: Minimum ignores it (the term unclipped, as at degree +inf); a product
          // with it is NaN, which the Maximum aggregation ignores (the comparison below fails).
          if (hedged && plan.combined == TNorm::Minimum) lines.push_back("v = v != v ? INFINITY : v;");
          lines.push_back(cv + " = " + cv + " < v ? v : " + cv + ";");
        } else if (plan.kind == OutputKind::General) {
          if (m_.outputs[o].aggregation) lines.push_back(slot_var("f", o, s) + " = f;");
          lines.push_back("if (f) " + slot_var("g", o, s) + " = t;");
        }
      }
    }
  }

  static std::string rule_comment(const Rule& rule, std::size_t index) {
    return "/* rule " + std::to_string(index + 1) + ": " +
           comment_text(rule.text.empty() ? "(no text)" : rule.text) + (rule.enabled ? "" : " (disabled)") +
           " */";
  }

  std::string fires(const std::string& degree) const { return degree + " >= " + L(kMachEps); }

  void write_block(std::size_t b, std::size_t first_rule) {
    const RuleBlock& block = m_.rule_blocks[b];
    const Activation activation = block.activation.value_or(Activation{});
    std::vector<std::string>& out = blocks_;
    out.push_back("");
    out.push_back("/* Rule block " + std::to_string(b + 1) +
                  (block.name.empty() ? "" : " '" + comment_text(block.name) + "'") + ", " +
                  activation_description(activation) + " activation. */");
    const std::size_t n = block.rules.size();
    bool any_enabled = false;
    for (const Rule& rule : block.rules) any_enabled = any_enabled || rule.enabled;
    if (!any_enabled) {  // nothing in it can activate an output
      out.push_back("/* (no enabled rule: nothing to do) */");
      return;
    }
    switch (activation.kind) {
      case ActivationKind::General:
        // Degrees do not depend on what earlier rules triggered: each rule in turn.
        for (std::size_t r = 0; r < n; ++r) {
          const Rule& rule = block.rules[r];
          if (!rule.enabled) continue;  // its degree is never used
          out.push_back(rule_comment(rule, r));
          assign(out, "", "d", antecedent(rule, block));
          uses_d_ = true;
          if (branchless(rule)) {
            trigger_branchless(out, b, first_rule + r, rule);
            continue;
          }
          out.push_back("if (" + fires("d") + ") {");
          trigger(out, "  ", b, first_rule + r, rule, "d");
          out.push_back("}");
        }
        return;
      case ActivationKind::First:
      case ActivationKind::Last: {
        // The first (last) N rules that fire at a degree >= threshold; a disabled rule takes its
        // place among the N without firing, as in fuzzylite.
        const bool forward = activation.kind == ActivationKind::First;
        out.push_back("{");
        out.push_back("  int activated = 0;");
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t r = forward ? k : n - 1 - k;
          const Rule& rule = block.rules[r];
          out.push_back("  " + rule_comment(rule, r));
          assign(out, "  ", "d", antecedent(rule, block));
          uses_d_ = true;
          out.push_back("  if (activated < " + std::to_string(activation.number_of_rules) + " && " +
                        fires("d") + " && " + call(h_, "fz_ge", "d", L(activation.threshold)) + ") {");
          if (rule.enabled) trigger(out, "    ", b, first_rule + r, rule, "d");
          out.push_back("    ++activated;");
          out.push_back("  }");
        }
        out.push_back("}");
        return;
      }
      case ActivationKind::Highest:
      case ActivationKind::Lowest: {
        // The N rules of highest (lowest) degree among those that fire, through the same binary
        // heap as fuzzylite's std::priority_queue (ties come out in the same order).
        const std::string highest = activation.kind == ActivationKind::Highest ? "1" : "0";
        const std::string count = std::to_string(n);
        out.push_back("{");
        out.push_back("  " + T() + " degree[" + count + "];");
        out.push_back("  int heap[" + count + "], size = 0, activated;");
        stack_ += 2 * n;
        for (std::size_t r = 0; r < n; ++r) {
          out.push_back("  " + rule_comment(block.rules[r], r));
          assign(out, "  ", "degree[" + std::to_string(r) + "]", antecedent(block.rules[r], block));
          out.push_back("  if (" + fires("degree[" + std::to_string(r) + "]") + ") {");
          out.push_back("    heap[size++] = " + std::to_string(r) + ";");
          out.push_back("    " + h_.use("fz_heap_push") + "(heap, size, degree, " + highest + ");");
          out.push_back("  }");
        }
        out.push_back("  for (activated = 0; size > 0 && activated < " +
                      std::to_string(activation.number_of_rules) + "; ++activated) {");
        out.push_back("    switch (heap[0]) {");
        for (std::size_t r = 0; r < n; ++r) {
          const Rule& rule = block.rules[r];
          if (!rule.enabled) continue;
          out.push_back("      case " + std::to_string(r) + ":");
          trigger(out, "        ", b, first_rule + r, rule, "degree[" + std::to_string(r) + "]");
          out.push_back("        break;");
        }
        out.push_back("      default:");
        out.push_back("        break;");
        out.push_back("    }");
        out.push_back("    " + h_.use("fz_heap_pop") + "(heap, size, degree, " + highest + ");");
        out.push_back("    --size;");
        out.push_back("  }");
        out.push_back("}");
        return;
      }
      case ActivationKind::Proportional: {
        // Every degree divided by their sum (disabled rules included), then triggered.
        const std::string count = std::to_string(n);
        out.push_back("{");
        out.push_back("  " + T() + " degree[" + count + "], sum = " + L(0.0) + ";");
        stack_ += n + 1;
        for (std::size_t r = 0; r < n; ++r) {
          out.push_back("  " + rule_comment(block.rules[r], r));
          assign(out, "  ", "degree[" + std::to_string(r) + "]", antecedent(block.rules[r], block));
          out.push_back("  sum += degree[" + std::to_string(r) + "];");
        }
        for (std::size_t r = 0; r < n; ++r) {
          const Rule& rule = block.rules[r];
          if (!rule.enabled) continue;
          const std::string d = "degree[" + std::to_string(r) + "]";
          out.push_back("  " + d + " /= sum;");
          out.push_back("  if (" + fires(d) + ") {");
          trigger(out, "    ", b, first_rule + r, rule, d);
          out.push_back("  }");
        }
        out.push_back("}");
        return;
      }
      case ActivationKind::Threshold: {
        const std::string threshold = L(activation.threshold);
        const std::string passes = comparison(activation.comparison, "d", threshold);
        for (std::size_t r = 0; r < n; ++r) {
          const Rule& rule = block.rules[r];
          if (!rule.enabled) continue;
          out.push_back(rule_comment(rule, r));
          assign(out, "", "d", antecedent(rule, block));
          uses_d_ = true;
          out.push_back("if (" + passes + " && " + fires("d") + ") {");
          trigger(out, "  ", b, first_rule + r, rule, "d");
          out.push_back("}");
        }
        return;
      }
    }
  }

  std::string comparison(Comparison c, const std::string& a, const std::string& b) {
    switch (c) {
      case Comparison::LessThan:
        return call(h_, "fz_lt", a, b);
      case Comparison::LessThanOrEqualTo:
        return call(h_, "fz_le", a, b);
      case Comparison::EqualTo:
        return call(h_, "fz_eq", a, b);
      case Comparison::NotEqualTo:
        return "!" + call(h_, "fz_eq", a, b);
      case Comparison::GreaterThanOrEqualTo:
        return call(h_, "fz_ge", a, b);
      case Comparison::GreaterThan:
        return call(h_, "fz_gt", a, b);
    }
    throw std::logic_error("export_c: unknown comparison");
  }

  static std::string activation_description(const Activation& a) {
    switch (a.kind) {
      case ActivationKind::General:
        return "General";
      case ActivationKind::First:
        return "First " + std::to_string(a.number_of_rules);
      case ActivationKind::Last:
        return "Last " + std::to_string(a.number_of_rules);
      case ActivationKind::Highest:
        return "Highest " + std::to_string(a.number_of_rules);
      case ActivationKind::Lowest:
        return "Lowest " + std::to_string(a.number_of_rules);
      case ActivationKind::Proportional:
        return "Proportional";
      case ActivationKind::Threshold:
        return "Threshold";
    }
    return "?";
  }

  // ---- defuzzification ------------------------------------------------------------------------

  // A static const table of the output's samples.
  std::string table(const std::string& name, const std::vector<double>& values) {
    definitions_ += "static const " + T() + " " + name + "[" + std::to_string(values.size()) +
                    "] = " + array_initializer(s_, values, 4, "    ") + ";\n\n";
    return name;
  }

  // The rows of the activated terms at the sample points (the Bisector's right-hand points when
  // `right`), written once per output and side.
  std::string row(std::size_t o, std::int32_t t, bool right) {
    const auto key = std::make_tuple(o, t, right);
    if (auto it = rows_.find(key); it != rows_.end()) return it->second;
    const OutputVariable& out = m_.outputs[o];
    const OutputPlan& plan = plans_[o];
    const TermShape& shape = out.terms[static_cast<std::size_t>(t)].shape;
    std::string name;
    if (std::holds_alternative<Linear>(shape)) {
      // A Linear term's "membership" depends on the inputs: one value for every sample.
      // (declared by write_output before the defuzzifier's loop)
      return "lin" + std::to_string(o) + "_" + std::to_string(t);
    }
    if (is_dynamic_function(o, t))  // filled by write_output before the defuzzifier's loop
      return (right ? "fright" : "frow") + std::to_string(o) + "_" + std::to_string(t);
    std::vector<double> values(plan.padded, 0.0);
    for (std::size_t i = 0; i < plan.resolution; ++i) {
      if (right) {
        // fuzzylite's right-hand points max - (j + 1/2) dx, stored at index resolution - 1 - j.
        const std::size_t j = plan.resolution - 1 - i;
        values[i] = membership(shape, out.maximum - (static_cast<double>(j) + 0.5) * plan.dx);
      } else {
        values[i] = membership(shape, plan.x[i]);
      }
    }
    name = h_.local(right ? "right" : "row") + std::to_string(o) + "_" + std::to_string(t);
    definitions_ += "/* output " + comment_text(out.name) + ", term " +
                    comment_text(out.terms[static_cast<std::size_t>(t)].name) + " at the " +
                    (right ? "Bisector's right-hand" : "defuzzifier's") + " sample points */\n";
    table(name, values);
    rows_.emplace(key, name);
    return name;
  }

  bool is_linear(std::size_t o, std::int32_t t) const {
    return std::holds_alternative<Linear>(m_.outputs[o].terms[static_cast<std::size_t>(t)].shape);
  }

  // Statements setting `y` to the aggregated membership at sample `i` (an expression), from the
  // left-hand rows or the Bisector's right-hand ones.
  std::vector<std::string> aggregate(std::size_t o, const std::string& i, bool right) {
    const OutputVariable& out = m_.outputs[o];
    const OutputPlan& plan = plans_[o];
    std::vector<std::string> lines;
    const auto at = [&](std::int32_t t) {
      const std::string r = row(o, t, right);
      return is_linear(o, t) ? r : r + "[" + i + "]";
    };
    if (plan.kind == OutputKind::Combined) {
      // max(0, max_t I(row_t, c_t)) with the engine's kernel's min/max (never NaN operands).
      lines.push_back("y = " + L(0.0) + ";");
      for (std::int32_t t : plan.terms) {
        const std::string r = at(t), c = combined_var(o, t);
        if (plan.combined == TNorm::Minimum)
          lines.push_back("v = " + r + " < " + c + " ? " + r + " : " + c + ";");
        else
          lines.push_back("v = " + c + " * " + r + ";");
        lines.push_back("y = y < v ? v : y;");
      }
      return lines;
    }
    // General: fuzzylite's fold y = S(y, I(term(x), degree)) from 0, activation by activation.
    const auto implication = [&](const Slot& slot, const std::string& degree) {
      return call(h_, tnorm_helper(slot.implication.value_or(TNorm::Minimum)), at(slot.term), degree);
    };
    if (!out.aggregation) {  // a single consequent activates it (checked by the engine)
      lines.push_back("y = " +
                      implication(plan.slots.front(), plan.dynamic_order ? "g" + std::to_string(o) + "[0]"
                                                                         : slot_var("g", o, 0)) +
                      ";");
      return lines;
    }
    const std::string aggregation = snorm_helper(*out.aggregation);
    lines.push_back("y = " + L(0.0) + ";");
    if (plan.dynamic_order) {
      lines.push_back("for (k = 0; k < n" + std::to_string(o) + "; ++k) {");
      lines.push_back("  switch (l" + std::to_string(o) + "[k]) {");
      for (std::size_t s = 0; s < plan.slots.size(); ++s) {
        lines.push_back("    case " + std::to_string(s) + ":");
        lines.push_back(
            "      y = " +
            call(h_, aggregation, "y", implication(plan.slots[s], "g" + std::to_string(o) + "[k]")) + ";");
        lines.push_back("      break;");
      }
      lines.push_back("    default:");
      lines.push_back("      break;");
      lines.push_back("  }");
      lines.push_back("}");
    } else {
      for (std::size_t s = 0; s < plan.slots.size(); ++s)
        lines.push_back("if (" + slot_var("f", o, s) + ") y = " +
                        call(h_, aggregation, "y", implication(plan.slots[s], slot_var("g", o, s))) + ";");
    }
    return lines;
  }

  void append(std::vector<std::string>& to, const std::vector<std::string>& lines,
              const std::string& indent) {
    for (const std::string& line : lines) to.push_back(indent + line);
  }

  // `v = ` the defuzzified value of an activated integral output.
  void defuzzify_integral(std::size_t o) {
    const OutputVariable& out = m_.outputs[o];
    const OutputPlan& plan = plans_[o];
    const bool bisector = out.defuzzifier->kind == DefuzzifierKind::Bisector;
    const std::string x = bisector ? std::string() : table(h_.local("points") + std::to_string(o), plan.x);
    const std::string n = std::to_string(plan.resolution);
    std::vector<std::string>& L_ = outputs_;
    const std::string locals =
        T() + " y, v;" + (plan.kind == OutputKind::General && plan.dynamic_order ? " int k;" : "");
    switch (out.defuzzifier->kind) {
      case DefuzzifierKind::Centroid: {
        if (plan.kind == OutputKind::Combined) {
          // With SSE2: the activated terms' rows and degrees (a term at 0 adds nothing), for the
          // kernel. Without: every term at every sample, unrolled, in 4 partial sums.
          const bool product = plan.combined == TNorm::AlgebraicProduct;
          const std::string kernel = h_.local(product ? "centroid_product" : "centroid_min");
          if (!kernels_.count(kernel)) {
            kernels_.insert(kernel);
            definitions_ += centroid_kernel(kernel, product, s_, h_) + "\n";
          }
          const std::string n = std::to_string(plan.terms.size());
          L_.push_back("#if defined(" + h_.macro("SSE2") + ")");
          L_.push_back("  const " + T() + " *rows[" + n + "];");
          L_.push_back("  " + T() + " degrees[" + n + "];");
          L_.push_back("  int count = 0;");
          for (std::int32_t t : plan.terms) {
            const std::string c = combined_var(o, t);
            L_.push_back("  if (" + c + " > " + L(0.0) + ") {");
            L_.push_back("    rows[count] = " + row(o, t, false) + ";");
            L_.push_back("    degrees[count++] = " + c + ";");
            L_.push_back("  }");
          }
          L_.push_back("  value = " + kernel + "(rows, degrees, count, " + std::to_string(plan.padded) +
                       ", " + x + ");");
          L_.push_back("#else");
          L_.push_back("  " + T() + " num[4] = {" + L(0.0) + "}, den[4] = {" + L(0.0) + "};");
          L_.push_back("  int i, j;");
          L_.push_back("  " + T() + " y, v;");
          L_.push_back("  for (i = 0; i < " + std::to_string(plan.padded) + "; i += 4) {");
          L_.push_back("    for (j = 0; j < 4; ++j) {");
          append(L_, aggregate(o, "i + j", false), "      ");
          L_.push_back("      num[j] += y * " + x + "[i + j];");
          L_.push_back("      den[j] += y;");
          L_.push_back("    }");
          L_.push_back("  }");
          L_.push_back(
              "  value = ((num[0] + num[1]) + (num[2] + num[3])) / ((den[0] + den[1]) + (den[2] + den[3]));");
          L_.push_back("#endif");
          stack_ += 2 * plan.terms.size() + 8;
        } else {
          L_.push_back("  " + T() + " num = " + L(0.0) + ", den = " + L(0.0) + ";");
          L_.push_back("  int i;");
          L_.push_back("  " + locals);
          L_.push_back("  for (i = 0; i < " + n + "; ++i) {");
          append(L_, aggregate(o, "i", false), "    ");
          L_.push_back("    num += y * " + x + "[i];");
          L_.push_back("    den += y;");
          L_.push_back("  }");
          L_.push_back("  (void)v;");
          L_.push_back("  value = num / den;");
        }
        return;
      }
      case DefuzzifierKind::Bisector: {
        // Areas grow from both ends, one sample at a time, the smaller side first; the right
        // side's samples are fuzzylite's max - (j + 1/2) dx (their own rows).
        L_.push_back("  int left = 0, right = 0, counter, i;");
        L_.push_back("  " + T() + " left_area = " + L(0.0) + ", right_area = " + L(0.0) +
                     ", x_left = " + L(out.minimum) + ", x_right = " + L(out.maximum) + ";");
        L_.push_back("  " + locals);
        L_.push_back("  for (counter = " + n + "; counter-- > 0;) {");
        L_.push_back("    if (" + call(h_, "fz_le", "left_area", "right_area") + ") {");
        L_.push_back("      x_left = " + L(out.minimum) + " + (left + " + L(0.5) + ") * " + L(plan.dx) + ";");
        L_.push_back("      i = left;");
        append(L_, aggregate(o, "i", false), "      ");
        L_.push_back("      left_area += y;");
        L_.push_back("      ++left;");
        L_.push_back("    } else {");
        L_.push_back("      x_right = " + L(out.maximum) + " - (right + " + L(0.5) + ") * " + L(plan.dx) +
                     ";");
        L_.push_back("      i = " + std::to_string(plan.resolution - 1) + " - right;");
        append(L_, aggregate(o, "i", true), "      ");
        L_.push_back("      right_area += y;");
        L_.push_back("      ++right;");
        L_.push_back("    }");
        L_.push_back("  }");
        L_.push_back("  (void)v;");
        L_.push_back("  value = (left_area * x_right + right_area * x_left) / (left_area + right_area);");
        return;
      }
      case DefuzzifierKind::SmallestOfMaximum:
      case DefuzzifierKind::LargestOfMaximum: {
        const bool smallest = out.defuzzifier->kind == DefuzzifierKind::SmallestOfMaximum;
        L_.push_back("  " + T() + " y_max = " + L(-1.0) +
                     ", x_at = " + L(smallest ? out.minimum : out.maximum) + ";");
        L_.push_back("  int i;");
        L_.push_back("  " + locals);
        L_.push_back("  for (i = 0; i < " + n + "; ++i) {");
        append(L_, aggregate(o, "i", false), "    ");
        L_.push_back("    if (" + call(h_, smallest ? "fz_gt" : "fz_ge", "y", "y_max") + ") {");
        L_.push_back("      y_max = y;");
        L_.push_back("      x_at = " + x + "[i];");
        L_.push_back("    }");
        L_.push_back("  }");
        L_.push_back("  (void)v;");
        L_.push_back("  value = x_at;");
        return;
      }
      case DefuzzifierKind::MeanOfMaximum: {
        L_.push_back("  " + T() + " y_max = " + L(-1.0) + ", x_smallest = " + L(out.minimum) +
                     ", x_largest = " + L(out.maximum) + ";");
        L_.push_back("  int i, same_plateau = 0;");
        L_.push_back("  " + locals);
        L_.push_back("  for (i = 0; i < " + n + "; ++i) {");
        append(L_, aggregate(o, "i", false), "    ");
        L_.push_back("    if (" + call(h_, "fz_gt", "y", "y_max") + ") {");
        L_.push_back("      y_max = y;");
        L_.push_back("      x_smallest = " + x + "[i];");
        L_.push_back("      x_largest = " + x + "[i];");
        L_.push_back("      same_plateau = 1;");
        L_.push_back("    } else if (" + call(h_, "fz_eq", "y", "y_max") + " && same_plateau) {");
        L_.push_back("      x_largest = " + x + "[i];");
        L_.push_back("    } else if (" + call(h_, "fz_lt", "y", "y_max") + ") {");
        L_.push_back("      same_plateau = 0;");
        L_.push_back("    }");
        L_.push_back("  }");
        L_.push_back("  (void)v;");
        L_.push_back("  value = " + L(0.5) + " * (x_largest + x_smallest);");
        return;
      }
      default:
        throw std::logic_error("export_c: not an integral defuzzifier");
    }
  }

  // The rows of output o's Function terms over variables, at the sample points (and the
  // Bisector's right-hand points), as the engine's fill_dynamic_rows computes them.
  void write_function_rows(std::size_t o) {
    const OutputVariable& out = m_.outputs[o];
    const OutputPlan& plan = plans_[o];
    const bool bisector = out.defuzzifier->kind == DefuzzifierKind::Bisector;
    const std::string n = std::to_string(plan.resolution);
    for (const bool right : {false, true}) {
      if (right && !bisector) break;
      std::string points;
      for (std::int32_t t : plan.terms) {
        if (!is_dynamic_function(o, t)) continue;
        if (points.empty()) {
          std::vector<double> x(plan.resolution);
          for (std::size_t i = 0; i < plan.resolution; ++i)
            x[i] = right ? out.maximum - (static_cast<double>(plan.resolution - 1 - i) + 0.5) * plan.dx
                         : plan.x[i];
          points = h_.local(right ? "fright_x" : "frow_x") + std::to_string(o);
          definitions_ += "/* output " + comment_text(out.name) + ": the " +
                          (right ? "Bisector's right-hand" : "defuzzifier's") +
                          " sample points, for its Function terms */\n";
          definitions_ += "static const double " + points + "[" + n +
                          "] = " + array_initializer(Scalar{false}, x, 4, "    ") + ";\n\n";
        }
        const std::string r = row(o, t, right);
        const std::string key = "out" + std::to_string(o) + "_" + std::to_string(t);
        outputs_.push_back("    " + T() + " " + r + "[" + n + "];");
        outputs_.push_back("    {");
        outputs_.push_back("      int k;");
        outputs_.push_back("      for (k = 0; k < " + n + "; ++k)");
        outputs_.push_back(
            "        " + r + "[k] = " +
            function_call(out.terms[static_cast<std::size_t>(t)].shape, key,
                          "output " + out.name + ", term " + out.terms[static_cast<std::size_t>(t)].name,
                          points + "[k]") +
            ";");
        outputs_.push_back("    }");
        stack_ += plan.resolution;
      }
    }
  }

  void write_output(std::size_t o) {
    const OutputVariable& out = m_.outputs[o];
    const OutputPlan& plan = plans_[o];
    const std::string index = std::to_string(o);
    std::vector<std::string>& L_ = outputs_;
    L_.push_back("/* Output " + index + ": " + comment_text(out.name) + " */");
    if (plan.kind == OutputKind::Disabled) {
      L_.push_back("outputs[" + index + "] = NAN;  /* disabled: fuzzylite leaves its value, NaN, alone */");
      L_.push_back("");
      return;
    }
    // Nothing activated: the default, or with lock-previous the last finite value.
    std::string fallback = L(out.default_value);
    if (out.lock_previous) {
      uses_state_ = true;
      fallback = "(state->previous[" + index + "] == state->previous[" + index + "] ? state->previous[" +
                 index + "] : " + fallback + ")";
    }
    L_.push_back("{");
    L_.push_back("  " + T() + " value;");
    const std::string a = "a" + index;
    switch (plan.kind) {
      case OutputKind::Disabled:
        break;
      case OutputKind::Default:
        L_.push_back("  value = " + fallback + ";  /* no rule activates it */");
        break;
      case OutputKind::NoRange:
        L_.push_back("  value = " + a + " ? NAN : " + fallback + ";  /* an infinite range: NaN */");
        break;
      case OutputKind::Weighted:
        if (plan.deferred) {
          // fuzzylite's WeightedAverage/WeightedSum over the activations in order, each term's
          // value computed now (a Function term reads the outputs as they are at this point).
          const bool average = out.defuzzifier->kind != DefuzzifierKind::WeightedSum;
          const std::string n = std::to_string(o);
          L_.push_back("  if (" + a + ") {");
          L_.push_back("    " + T() + " ws = " + L(0.0) + (average ? ", ww = " + L(0.0) : std::string()) +
                       ", w, z;");
          L_.push_back("    int k;");
          L_.push_back("    for (k = 0; k < n" + n + "; ++k) {");
          L_.push_back("      w = g" + n + "[k];");
          L_.push_back("      switch (l" + n + "[k]) {");
          for (std::size_t s = 0; s < plan.slots.size(); ++s) {
            L_.push_back("        case " + std::to_string(s) + ":");
            L_.push_back("          z = " + weighted_value(o, plan.slots[s].term, "w") + ";");
            L_.push_back("          break;");
          }
          L_.push_back("        default:");
          L_.push_back("          z = " + L(0.0) + ";");
          L_.push_back("          break;");
          L_.push_back("      }");
          L_.push_back("      ws += w * z;");
          if (average) L_.push_back("      ww += w;");
          L_.push_back("    }");
          L_.push_back("    value = " + std::string(average ? "ws / ww" : "ws") + ";");
          L_.push_back("  } else {");
          L_.push_back("    value = " + fallback + ";");
          L_.push_back("  }");
          break;
        }
        L_.push_back("  if (" + a + ")");
        L_.push_back("    value = " +
                     (out.defuzzifier->kind == DefuzzifierKind::WeightedSum
                          ? out_var("ws", o)
                          : out_var("ws", o) + " / " + out_var("ww", o)) +
                     ";");
        L_.push_back("  else");
        L_.push_back("    value = " + fallback + ";");
        break;
      case OutputKind::Combined:
      case OutputKind::General:
        L_.push_back("  if (" + a + ") {");
        for (std::int32_t t : plan.terms)
          if (is_linear(o, t)) {
            // A Linear term's "membership" depends on the inputs: one value for every sample.
            L_.push_back("    const " + T() + " " + row(o, t, false) + " = " +
                         value_of(out.terms[static_cast<std::size_t>(t)].shape) + ";");
            ++stack_;
          }
        write_function_rows(o);
        {
          std::vector<std::string> saved;
          saved.swap(outputs_);
          defuzzify_integral(o);
          std::vector<std::string> lines;
          lines.swap(outputs_);
          outputs_.swap(saved);
          for (const std::string& line : lines) outputs_.push_back(line[0] == '#' ? line : "  " + line);
        }
        L_.push_back("  } else {");
        L_.push_back("    value = " + fallback + ";");
        L_.push_back("  }");
        break;
    }
    if (out.lock_range)
      L_.push_back("  value = " + h_.use("fz_bound") + "(value, " + L(out.minimum) + ", " + L(out.maximum) +
                   ");");
    if (out.lock_previous) L_.push_back("  if (isfinite(value)) state->previous[" + index + "] = value;");
    L_.push_back("  outputs[" + index + "] = value;");
    if (reads_outputs_) uses_state_ = true;
    if (reads_outputs_) L_.push_back("  state->last[" + index + "] = value;");
    L_.push_back("}");
  }

  const EngineModel& m_;
  const Scalar& s_;
  Helpers& h_;
  std::vector<bool> input_used_;
  std::string definitions_;
  std::vector<std::string> values_, accumulators_, blocks_, outputs_;
  std::vector<std::string> notes_;
  std::map<std::pair<std::size_t, std::size_t>, std::string> input_mf_, output_mf_, tsukamoto_, slots_;
  std::map<std::pair<std::string, std::vector<Hedge>>, std::string> hedged_;
  std::map<std::tuple<std::size_t, std::int32_t, bool>, std::string> rows_;
  std::vector<OutputPlan> plans_;
  std::set<std::string> kernels_;
  bool uses_d_ = false, uses_t_ = false, uses_v_ = false, uses_f_ = false, uses_state_ = false;
  bool uses_nan_free_ = false;
  bool reads_outputs_ = false;  // some Function term of the model reads outputs (set by run())
  std::set<fuzzy::FunctionOp> function_ops_;
  std::set<std::pair<std::size_t, std::int32_t>> chained_;  // (output, term) pairs antecedents read
  std::map<std::string, std::pair<std::string, FunctionC>> functions_;
  std::vector<std::string> value_names_;  // every membership and hedged value (m<k>, h<k>)
  std::size_t stack_ = 0;
};

std::string Writer::term_description(const TermShape& shape) { return term_text(shape); }

}  // namespace

Evaluation fuzzylite_evaluation(const EngineModel& model, const Scalar& scalar, Helpers& helpers) {
  return Writer(model, scalar, helpers).run();
}

}  // namespace fuzzynav::export_c::detail
