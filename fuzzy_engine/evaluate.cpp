// SPDX-License-Identifier: GPL-3.0-or-later
// The hot path: evaluate() on a compiled engine, with fuzzylite 6's semantics step by step
// (docs/engine.md): clamp the inputs (lock-range), fuzzify the terms the rules read, let each
// enabled rule block's activation method compute and trigger its rules, aggregate each
// output's activated terms and defuzzify them, then apply default / lock-previous /
// lock-range. Nothing here allocates or throws.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "fuzzy_engine/detail/compiled_engine.hpp"
#include "fuzzy_engine/detail/term_membership.hpp"
#include "fuzzy_engine/engine.hpp"
#include "fuzzy_engine/function.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/operators.hpp"

// The aggregation and centroid kernels are built twice, for AVX2 and for the baseline x86-64,
// and the loader picks the one the CPU runs (GCC/Clang function multi-versioning).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define FUZZYNAV_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define FUZZYNAV_KERNEL
#endif

namespace fuzzynav::fuzzy {

struct WorkspaceAccess {
  static double* reals(Workspace& w) noexcept { return w.reals_.data(); }
  static std::int32_t* integers(Workspace& w) noexcept { return w.integers_.data(); }
};

namespace {

using detail::CompiledEngine;
using detail::fl_eq;
using detail::fl_ge;
using detail::fl_gt;
using detail::fl_le;
using detail::fl_lt;
using detail::kLanes;
using detail::OutputSpec;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- kernels --------------------------------------------------------------------------------

// Four doubles in one register (AVX2: one ymm; baseline x86-64: two xmm): GCC/Clang vector
// extensions keep the kernel vectorized without intrinsics. (No helper functions take or
// return these by value: that would have a different ABI with and without AVX.)
typedef double Double4 __attribute__((vector_size(32)));

static_assert(kLanes == 16 && detail::kPad == 4, "the kernel processes four Double4 per block, then one");

// aggregated[i] = max(0, max_k min(degree_k, row_k[i])) (or degree_k * row_k[i]), and, for
// the Centroid, the sums of aggregated[i] * x[i] and aggregated[i] (as 16 partial sums).
// `b < a ? b : a` and `a < b ? b : a` are exactly std::min and std::max lane by lane (the
// operands are never NaN here). Blocks of 16 samples keep the running maxima in registers
// while the activated terms go by.
#define FUZZYNAV_LOAD4(name, pointer) \
  Double4 name;                       \
  std::memcpy(&name, pointer, sizeof name)
__attribute__((always_inline)) inline void clip_and_sum(bool product, double* __restrict aggregated,
                                                        const double* const* __restrict rows,
                                                        const double* __restrict degrees, std::size_t count,
                                                        std::size_t padded, std::size_t begin,
                                                        std::size_t end, const double* __restrict x,
                                                        double& weighted_sum, double& sum) noexcept {
  // Outside [begin, end) every activated row is 0: the aggregated set is 0 there and adds
  // nothing to the sums (blocks keep their lanes: begin is a multiple of kLanes).
  std::fill(aggregated, aggregated + begin, 0.0);
  std::fill(aggregated + end, aggregated + padded, 0.0);
  const Double4 zero = {0.0, 0.0, 0.0, 0.0};
  Double4 num0 = zero, num1 = zero, num2 = zero, num3 = zero;
  Double4 den0 = zero, den1 = zero, den2 = zero, den3 = zero;
  std::size_t c = begin;
  for (; c + kLanes <= end; c += kLanes) {
    Double4 v0 = zero, v1 = zero, v2 = zero, v3 = zero;
    for (std::size_t k = 0; k < count; ++k) {
      const double* row = rows[k] + c;
      const double degree = degrees[k];
      const Double4 d = {degree, degree, degree, degree};
      FUZZYNAV_LOAD4(r0, row);
      FUZZYNAV_LOAD4(r1, row + 4);
      FUZZYNAV_LOAD4(r2, row + 8);
      FUZZYNAV_LOAD4(r3, row + 12);
      const Double4 c0 = product ? d * r0 : (r0 < d ? r0 : d);
      const Double4 c1 = product ? d * r1 : (r1 < d ? r1 : d);
      const Double4 c2 = product ? d * r2 : (r2 < d ? r2 : d);
      const Double4 c3 = product ? d * r3 : (r3 < d ? r3 : d);
      v0 = v0 < c0 ? c0 : v0;
      v1 = v1 < c1 ? c1 : v1;
      v2 = v2 < c2 ? c2 : v2;
      v3 = v3 < c3 ? c3 : v3;
    }
    std::memcpy(aggregated + c, &v0, sizeof v0);
    std::memcpy(aggregated + c + 4, &v1, sizeof v1);
    std::memcpy(aggregated + c + 8, &v2, sizeof v2);
    std::memcpy(aggregated + c + 12, &v3, sizeof v3);
    FUZZYNAV_LOAD4(x0, x + c);
    FUZZYNAV_LOAD4(x1, x + c + 4);
    FUZZYNAV_LOAD4(x2, x + c + 8);
    FUZZYNAV_LOAD4(x3, x + c + 12);
    num0 += v0 * x0;
    num1 += v1 * x1;
    num2 += v2 * x2;
    num3 += v3 * x3;
    den0 += v0;
    den1 += v1;
    den2 += v2;
    den3 += v3;
  }
  for (; c < end; c += 4) {  // the rest, 4 samples at a time (end is padded or a multiple of kLanes)
    Double4 v0 = zero;
    for (std::size_t k = 0; k < count; ++k) {
      const double degree = degrees[k];
      const Double4 d = {degree, degree, degree, degree};
      FUZZYNAV_LOAD4(r0, rows[k] + c);
      const Double4 c0 = product ? d * r0 : (r0 < d ? r0 : d);
      v0 = v0 < c0 ? c0 : v0;
    }
    std::memcpy(aggregated + c, &v0, sizeof v0);
    FUZZYNAV_LOAD4(x0, x + c);
    num0 += v0 * x0;
    den0 += v0;
  }
  const Double4 n = (num0 + num1) + (num2 + num3), d = (den0 + den1) + (den2 + den3);
  weighted_sum = (n[0] + n[1]) + (n[2] + n[3]);
  sum = (d[0] + d[1]) + (d[2] + d[3]);
}
#undef FUZZYNAV_LOAD4

FUZZYNAV_KERNEL
void clip_min_and_sum(double* aggregated, const double* const* rows, const double* degrees, std::size_t count,
                      std::size_t padded, std::size_t begin, std::size_t end, const double* x,
                      double& weighted_sum, double& sum) noexcept {
  clip_and_sum(false, aggregated, rows, degrees, count, padded, begin, end, x, weighted_sum, sum);
}

FUZZYNAV_KERNEL
void clip_product_and_sum(double* aggregated, const double* const* rows, const double* degrees,
                          std::size_t count, std::size_t padded, std::size_t begin, std::size_t end,
                          const double* x, double& weighted_sum, double& sum) noexcept {
  clip_and_sum(true, aggregated, rows, degrees, count, padded, begin, end, x, weighted_sum, sum);
}

// The Centroid's sums of y[i] * x[i] and y[i] over i < n, as 16 partial sums: one running sum
// would be a chain of n dependent additions (4 cycles each). The order of the additions
// differs from fuzzylite's one running sum: the results agree to ~1e-16 relative.
FUZZYNAV_KERNEL
void centroid_sums(const double* __restrict y, const double* __restrict x, std::size_t n,
                   double& weighted_sum, double& sum) noexcept {
  double num[16] = {}, den[16] = {};
  std::size_t i = 0;
  for (; i + 16 <= n; i += 16)
    for (std::size_t l = 0; l < 16; ++l) {
      num[l] += y[i + l] * x[i + l];
      den[l] += y[i + l];
    }
  for (std::size_t l = 0; i < n; ++i, ++l) {
    num[l] += y[i] * x[i];
    den[l] += y[i];
  }
  double a = 0.0, b = 0.0;
  for (std::size_t l = 0; l < 16; ++l) {
    a += num[l];
    b += den[l];
  }
  weighted_sum = a;
  sum = b;
}

// The general aggregation: fuzzylite's fold mu = S(mu, I(term(x), degree)) from mu = 0, one
// activated term after the other, with the operators fixed at compile time of this function.
template <TNorm kImplication, SNorm kAggregation>
__attribute__((always_inline)) inline void fold_activation(double* __restrict aggregated,
                                                           const double* __restrict row, double degree,
                                                           std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i)
    aggregated[i] = snorm(kAggregation, aggregated[i], tnorm(kImplication, row[i], degree));
}

template <TNorm kImplication>
__attribute__((always_inline)) inline void fold_activation(SNorm aggregation, double* aggregated,
                                                           const double* row, double degree,
                                                           std::size_t n) noexcept {
  switch (aggregation) {
#define FUZZYNAV_CASE(S) \
  case SNorm::S:         \
    return fold_activation<kImplication, SNorm::S>(aggregated, row, degree, n);
    FUZZYNAV_CASE(Maximum)
    FUZZYNAV_CASE(AlgebraicSum)
    FUZZYNAV_CASE(BoundedSum)
    FUZZYNAV_CASE(DrasticSum)
    FUZZYNAV_CASE(EinsteinSum)
    FUZZYNAV_CASE(HamacherSum)
    FUZZYNAV_CASE(NilpotentMaximum)
    FUZZYNAV_CASE(NormalizedSum)
    FUZZYNAV_CASE(UnboundedSum)
#undef FUZZYNAV_CASE
  }
}

// (Built for AVX2 and the baseline like the kernels above: every (implication, aggregation)
// loop is inlined here, so each is vectorized 4 doubles wide where the CPU has AVX2.)
FUZZYNAV_KERNEL
void fold_activation(TNorm implication, SNorm aggregation, double* aggregated, const double* row,
                     double degree, std::size_t n) noexcept {
  switch (implication) {
#define FUZZYNAV_CASE(T) \
  case TNorm::T:         \
    return fold_activation<TNorm::T>(aggregation, aggregated, row, degree, n);
    FUZZYNAV_CASE(Minimum)
    FUZZYNAV_CASE(AlgebraicProduct)
    FUZZYNAV_CASE(BoundedDifference)
    FUZZYNAV_CASE(DrasticProduct)
    FUZZYNAV_CASE(EinsteinProduct)
    FUZZYNAV_CASE(HamacherProduct)
    FUZZYNAV_CASE(NilpotentMinimum)
#undef FUZZYNAV_CASE
  }
}

// fuzzylite's SmallestOfMaximum, LargestOfMaximum and MeanOfMaximum: one scan with its 1e-6
// comparisons against the running maximum y_max (which moves only when a sample exceeds it by
// more than 1e-6: fl_gt; LargestOfMaximum: fl_ge). Blocks of 16 samples whose outcome is
// known from the block's smallest and largest sample are decided at once: rounding is
// monotonic, so |y - y_max| for every y of the block lies between the values for the block's
// extremes. A block entirely below y_max (fl_lt of its largest sample) changes nothing but
// ends MeanOfMaximum's plateau; a block within 1e-6 of y_max (both extremes fl_eq) continues
// the plateau; SmallestOfMaximum skips a block without a sample above (not fl_gt of the
// largest). Blocks with NaN or infinite samples, and all others, are scanned sample by sample.
// Same result as the plain scan.
template <DefuzzifierKind kKind>
__attribute__((always_inline)) inline void scan_maximum(double y, double x, double& y_max, double& x_smallest,
                                                        double& x_largest, bool& same_plateau) noexcept {
  if constexpr (kKind == DefuzzifierKind::SmallestOfMaximum) {
    if (fl_gt(y, y_max)) {
      y_max = y;
      x_smallest = x;
    }
  } else if constexpr (kKind == DefuzzifierKind::LargestOfMaximum) {
    if (fl_ge(y, y_max)) {
      y_max = y;
      x_largest = x;
    }
  } else {
    if (fl_gt(y, y_max)) {
      y_max = y;
      x_smallest = x;
      x_largest = x;
      same_plateau = true;
    } else if (fl_eq(y, y_max) && same_plateau) {
      x_largest = x;
    } else if (fl_lt(y, y_max)) {
      same_plateau = false;
    }
  }
}

template <DefuzzifierKind kKind>
double of_maximum(const double* y, const double* x, int resolution, double minimum, double maximum) noexcept {
  constexpr int kBlock = 16;
  double y_max = -1.0, x_smallest = kKind == DefuzzifierKind::LargestOfMaximum ? maximum : minimum;
  double x_largest = kKind == DefuzzifierKind::SmallestOfMaximum ? minimum : maximum;
  bool same_plateau = false;
  int i = 0;
  for (; i + kBlock <= resolution; i += kBlock) {
    // The block's extremes, four lanes at a time, and `finite`: 0 when no sample is NaN or
    // infinite (y - y is 0 only for finite y).
    Double4 lo4, hi4, finite4;
    std::memcpy(&lo4, y + i, sizeof lo4);
    hi4 = lo4;
    finite4 = lo4 - lo4;
    for (int j = 4; j < kBlock; j += 4) {
      Double4 v;
      std::memcpy(&v, y + i + j, sizeof v);
      lo4 = v < lo4 ? v : lo4;
      hi4 = hi4 < v ? v : hi4;
      finite4 += v - v;
    }
    const double lo = std::min(std::min(lo4[0], lo4[1]), std::min(lo4[2], lo4[3]));
    const double hi = std::max(std::max(hi4[0], hi4[1]), std::max(hi4[2], hi4[3]));
    const double finite = (finite4[0] + finite4[1]) + (finite4[2] + finite4[3]);
    if (finite == 0.0) {  // y_max is never NaN: it starts at -1 and only takes samples above it
      if (fl_lt(hi, y_max)) {
        same_plateau = false;
        continue;
      }
      if constexpr (kKind == DefuzzifierKind::SmallestOfMaximum) {
        if (!fl_gt(hi, y_max)) continue;
      }
      if constexpr (kKind == DefuzzifierKind::MeanOfMaximum) {
        if (std::fabs(lo - y_max) < detail::kMachEps && std::fabs(hi - y_max) < detail::kMachEps) {
          if (same_plateau) x_largest = x[i + kBlock - 1];
          continue;
        }
      }
    }
    for (int j = 0; j < kBlock; ++j)
      scan_maximum<kKind>(y[i + j], x[i + j], y_max, x_smallest, x_largest, same_plateau);
  }
  for (; i < resolution; ++i) scan_maximum<kKind>(y[i], x[i], y_max, x_smallest, x_largest, same_plateau);
  if constexpr (kKind == DefuzzifierKind::SmallestOfMaximum) return x_smallest;
  if constexpr (kKind == DefuzzifierKind::LargestOfMaximum) return x_largest;
  return 0.5 * (x_largest + x_smallest);
}

// ---- one evaluation -------------------------------------------------------------------------

class Evaluation {
 public:
  Evaluation(const CompiledEngine& e, double* reals, std::int32_t* ints) noexcept
      : e_(e), reals_(reals), ints_(ints) {}

  // kDirect: the direct outputs (OutputSpec::direct) sum their activations as the rules fire;
  // otherwise (a trace) every output lists its activations.
  template <bool kDirect>
  void run(std::span<const double> inputs, std::span<double> outputs) noexcept {
    set_inputs(inputs);
    fuzzify();
    for (const OutputSpec& out : e_.outputs) {
      ints_[out.ints_activation_count] = 0;
      if (kDirect && out.direct) {
        reals_[out.reals_direct] = 0.0;
        reals_[out.reals_direct + 1] = 0.0;
      }
      if (kDirect && out.planned_combine)  // -inf: not activated
        std::fill(reals_ + out.reals_combined, reals_ + out.reals_combined + out.terms.size(), -kInf);
    }
    // (The rules' degrees and fired flags are not cleared: every enabled block writes its
    // rules' degrees before reading them, and only a trace reads the flags; it clears them.)
    for (const detail::BlockSpec& block : e_.blocks)
      if (block.enabled) activate<kDirect>(block);
    for (std::size_t o = 0; o < e_.outputs.size(); ++o) {
      const double value = finish_output<kDirect>(o);
      if (o < outputs.size()) outputs[o] = value;
    }
  }

 private:
  void set_inputs(std::span<const double> inputs) noexcept {
    double* in = reals_ + e_.reals_inputs;
    for (std::size_t i = 0; i < e_.inputs.size(); ++i) {
      const double x = i < inputs.size() ? inputs[i] : kNaN;
      const detail::InputSpec& spec = e_.inputs[i];
      in[i] = spec.lock_range ? detail::fl_bound(x, spec.minimum, spec.maximum) : x;
    }
  }

  void fuzzify() noexcept {
    const double* in = reals_ + e_.reals_inputs;
    double* value = reals_ + e_.reals_values;
    for (const detail::GaussianSlot& g : e_.gaussian_slots) {
      const double d = in[g.input] - g.mean;
      value[g.slot] = g.height * std::exp((-d * d) / g.denominator);  // NaN input -> NaN, as fuzzylite
    }
    // One dispatch per run of slots of one kind, the formula inlined in the run's loop.
    for (const detail::SlotRun& run : e_.slot_runs) {
      const detail::ShapeSlot* begin = e_.shape_slots.data() + run.begin;
      const detail::ShapeSlot* end = e_.shape_slots.data() + run.end;
      switch (run.kind) {
#define FUZZYNAV_CASE(K)                                                \
  case detail::SlotKind::K:                                             \
    for (const detail::ShapeSlot* s = begin; s < end; ++s)              \
      value[s->slot] = kernel<detail::SlotKind::K>(s->p, in[s->input]); \
    break;
        FUZZYNAV_CASE(Bell)
        FUZZYNAV_CASE(Binary)
        FUZZYNAV_CASE(Concave)
        FUZZYNAV_CASE(Constant)
        FUZZYNAV_CASE(Cosine)
        FUZZYNAV_CASE(GaussianProduct)
        FUZZYNAV_CASE(PiShape)
        FUZZYNAV_CASE(Ramp)
        FUZZYNAV_CASE(Rectangle)
        FUZZYNAV_CASE(Sigmoid)
        FUZZYNAV_CASE(SigmoidDifference)
        FUZZYNAV_CASE(SigmoidProduct)
        FUZZYNAV_CASE(Spike)
        FUZZYNAV_CASE(SShape)
        FUZZYNAV_CASE(Trapezoid)
        FUZZYNAV_CASE(Triangle)
        FUZZYNAV_CASE(ZShape)
#undef FUZZYNAV_CASE
        case detail::SlotKind::Generic:
          break;
      }
    }
    if (!e_.generic_slots.empty()) {
      const std::span<const double> inputs(in, e_.inputs.size());
      const std::span<const double> outputs = output_values();  // a Function term may read them
      for (const detail::GenericSlot& g : e_.generic_slots)
        value[g.slot] = slot_membership(g.shape, in[g.input], inputs, outputs);
    }
    double* hedged = value + e_.slot_count;
    for (std::size_t h = 0; h < e_.hedged_values.size(); ++h) {
      const detail::HedgedValue& v = e_.hedged_values[h];
      hedged[h] = apply_hedges(value[v.slot], v.hedge_begin, v.hedge_count);
    }
    // Without NaNs (the common case), fuzzylite's NaN-ignoring min/max are plain min/max.
    bool nan = false;
    for (std::size_t v = 0; v < e_.static_value_count; ++v) nan |= value[v] != value[v];
    values_have_nan_ = nan;
  }

  // A slot's membership, its kind fixed (term_membership.hpp; bit-identical to fuzzylite's).
  template <detail::SlotKind kKind>
  __attribute__((always_inline)) static double kernel(const double* p, double x) noexcept {
    using K = detail::SlotKind;
    if constexpr (kKind == K::Bell) return detail::membership_of(Bell{p[0], p[1], p[2], p[3]}, x);
    if constexpr (kKind == K::Binary) return detail::membership_of(Binary{p[0], p[1], p[2]}, x);
    if constexpr (kKind == K::Concave) return detail::membership_of(Concave{p[0], p[1], p[2]}, x);
    if constexpr (kKind == K::Constant) return p[0];
    if constexpr (kKind == K::Cosine) return detail::membership_of(Cosine{p[0], p[1], p[2]}, x);
    if constexpr (kKind == K::GaussianProduct)
      return detail::membership_of(GaussianProduct{p[0], p[1], p[2], p[3], p[4]}, x);
    if constexpr (kKind == K::PiShape) return detail::membership_of(PiShape{p[0], p[1], p[2], p[3], p[4]}, x);
    if constexpr (kKind == K::Ramp) return detail::membership_of(Ramp{p[0], p[1], p[2]}, x);
    if constexpr (kKind == K::Rectangle) return detail::membership_of(Rectangle{p[0], p[1], p[2]}, x);
    if constexpr (kKind == K::Sigmoid) return detail::membership_of(Sigmoid{p[0], p[1], p[2]}, x);
    if constexpr (kKind == K::SigmoidDifference)
      return detail::membership_of(SigmoidDifference{p[0], p[1], p[2], p[3], p[4]}, x);
    if constexpr (kKind == K::SigmoidProduct)
      return detail::membership_of(SigmoidProduct{p[0], p[1], p[2], p[3], p[4]}, x);
    if constexpr (kKind == K::Spike) return detail::membership_of(Spike{p[0], p[1], p[2]}, x);
    if constexpr (kKind == K::SShape) return detail::membership_of(SShape{p[0], p[1], p[2]}, x);
    if constexpr (kKind == K::Trapezoid)
      return detail::membership_of(Trapezoid{p[0], p[1], p[2], p[3], p[4]}, x);
    if constexpr (kKind == K::Triangle) return detail::membership_of(Triangle{p[0], p[1], p[2], p[3]}, x);
    if constexpr (kKind == K::ZShape) return detail::membership_of(ZShape{p[0], p[1], p[2]}, x);
    return kNaN;
  }

  // The membership functions inline (term_membership.hpp), dispatched on the term's type.
  static double slot_membership(const TermShape& shape, double x, std::span<const double> inputs,
                                std::span<const double> outputs) noexcept {
    return std::visit(
        [&](const auto& term) -> double {
          using T = std::decay_t<decltype(term)>;
          if constexpr (std::is_same_v<T, Linear>)
            return detail::membership_of(term, inputs);
          else if constexpr (std::is_same_v<T, Function>)
            return evaluate_function(term.program, x, inputs, outputs);
          else
            return detail::membership_of(term, x);
        },
        shape);
  }

  // The output variables' values as fuzzylite's OutputVariable::getValue() returns them now:
  // the previous evaluation's during fuzzification and rule activation; while outputs are
  // defuzzified one after the other, the new values of those before.
  std::span<const double> output_values() const noexcept {
    return {reals_ + e_.reals_last_value, e_.outputs.size()};
  }

  // Chained inference: the degree to which the rules so far activated `term` of `output`
  // (fuzzylite's Aggregated::activationDegree), for each output proposition `rule` reads.
  void refresh_output_values(const detail::RuleSpec& rule) noexcept {
    double* value = reals_ + e_.reals_values;
    for (std::uint32_t k = 0; k < rule.output_value_count; ++k) {
      const detail::OutputValue& v = e_.output_values[e_.rule_output_values[rule.output_value_begin + k]];
      const OutputSpec& out = e_.outputs[static_cast<std::size_t>(v.output)];
      const double* degree = reals_ + out.reals_activation_degree;
      const std::int32_t* term = ints_ + out.ints_activation_term;
      const auto count = static_cast<std::size_t>(ints_[out.ints_activation_count]);
      double result = 0.0;
      for (std::size_t a = 0; a < count; ++a) {
        if (term[a] != v.term) continue;
        result = out.has_aggregation ? snorm(out.aggregation, result, degree[a]) : result + degree[a];
      }
      value[v.value] = apply_hedges(result, v.hedge_begin, v.hedge_count);
    }
  }

  double apply_hedges(double value, std::uint32_t begin, std::uint32_t count) const noexcept {
    for (std::uint32_t h = count; h-- > 0;) value = hedge(e_.hedges[begin + h], value);
    return value;
  }

  template <typename Norm>
  static double fold(const double* values, const std::uint32_t* index, std::uint32_t n, Norm norm) noexcept {
    double degree = values[index[0]];
    for (std::uint32_t k = 1; k < n; ++k) degree = norm(degree, values[index[k]]);
    return degree;
  }

  double fold_antecedent(const detail::RuleSpec& rule, const detail::BlockSpec& block,
                         bool maybe_nan) const noexcept {
    const double* values = reals_ + e_.reals_values;
    const std::uint32_t* index = e_.fold_values.data() + rule.fold_begin;
    const std::uint32_t n = rule.fold_size;
    if (n == 1) return values[index[0]];
    if (rule.fold_op == detail::OpCode::And) {
      if (block.conjunction == TNorm::Minimum) {
        if (maybe_nan) return fold(values, index, n, detail::fl_min);
        return fold(values, index, n, [](double a, double b) { return a < b ? a : b; });
      }
      if (block.conjunction == TNorm::AlgebraicProduct)
        return fold(values, index, n, [](double a, double b) { return a * b; });
      const TNorm norm = block.conjunction;
      return fold(values, index, n, [norm](double a, double b) { return tnorm(norm, a, b); });
    }
    if (block.disjunction == SNorm::Maximum) {
      if (maybe_nan) return fold(values, index, n, detail::fl_max);
      return fold(values, index, n, [](double a, double b) { return a > b ? a : b; });
    }
    const SNorm norm = block.disjunction;
    return fold(values, index, n, [norm](double a, double b) { return snorm(norm, a, b); });
  }

  double program_antecedent(const detail::RuleSpec& rule, const detail::BlockSpec& block) noexcept {
    const double* values = reals_ + e_.reals_values;
    double* stack = reals_ + e_.reals_stack;
    std::size_t top = 0;
    const detail::Instruction* program = e_.program.data() + rule.program_begin;
    for (std::uint32_t k = 0; k < rule.program_size; ++k) {
      switch (program[k].op) {
        case detail::OpCode::Value:
          stack[top++] = values[program[k].value];
          break;
        case detail::OpCode::And:
          --top;
          stack[top - 1] = tnorm(block.conjunction, stack[top - 1], stack[top]);
          break;
        case detail::OpCode::Or:
          --top;
          stack[top - 1] = snorm(block.disjunction, stack[top - 1], stack[top]);
          break;
      }
    }
    return stack[0];
  }

  double antecedent(const detail::RuleSpec& rule, const detail::BlockSpec& block) noexcept {
    // Output values (chained inference) are not covered by the NaN check of fuzzify().
    const bool chained = rule.output_value_count > 0;
    if (chained) refresh_output_values(rule);
    return rule.shape == detail::AntecedentShape::Fold
               ? fold_antecedent(rule, block, values_have_nan_ || chained)
               : program_antecedent(rule, block);
  }

  // Every rule of the block is a fold of Minimum-`and`s (or one proposition) and no value is
  // NaN: the degrees in one tight loop, min written as fuzzylite's (a < b ? a : b).
  void compute_min_folds(std::size_t begin, std::size_t end) noexcept {
    const double* values = reals_ + e_.reals_values;
    double* degree = reals_ + e_.reals_rule_degree;
    const detail::RuleSpec* rules = e_.rules.data();
    const std::uint32_t* fold_values = e_.fold_values.data();
    for (std::size_t r = begin; r < end; ++r) {
      const std::uint32_t* index = fold_values + rules[r].fold_begin;
      const std::uint32_t n = rules[r].fold_size;
      double d = values[index[0]];
      for (std::uint32_t k = 1; k < n; ++k) {
        const double v = values[index[k]];
        d = d < v ? d : v;
      }
      degree[r] = rules[r].weight * d;
    }
  }

  double compute(std::size_t r, const detail::BlockSpec& block) noexcept {
    const detail::RuleSpec& rule = e_.rules[r];
    const double degree = rule.weight * antecedent(rule, block);
    reals_[e_.reals_rule_degree + r] = degree;
    return degree;
  }

  // fuzzylite's Rule::trigger: an enabled rule whose degree is above 0 (by more than 1e-6)
  // adds each consequent's term, activated to the degree passed through that consequent's
  // hedges, to its output. The hedged degree carries over to the next consequent: fuzzylite
  // applies consequent hedges to one running degree (docs/engine.md).
  // kDirect: consequents to direct outputs add to the output's sums here, unless the block's
  // plan adds them (block.planned: sum_direct); only a trace reads the fired flags (it runs
  // with kDirect false).
  template <bool kDirect>
  void trigger(std::size_t r, const detail::BlockSpec& block) noexcept {
    const detail::RuleSpec& rule = e_.rules[r];
    double degree = reals_[e_.reals_rule_degree + r];
    if (!rule.enabled) return;
    // Without a branch on whether the rule fires (as good as random over varied inputs): the
    // activation is written in the next free entry either way and counted only if it fires.
    // (The entry exists: an output's list has room for every consequent naming it.)
    const std::int32_t fire = detail::fires(degree) ? 1 : 0;
    if (!kDirect) ints_[e_.ints_rule_fired + r] = fire;
    const detail::ConsequentSpec* consequent = e_.consequents.data() + rule.consequent_begin;
    for (std::uint32_t c = 0; c < rule.consequent_count; ++c, ++consequent) {
      if (!consequent->output_enabled) continue;
      degree = apply_hedges(degree, consequent->hedge_begin, consequent->hedge_count);
      std::int32_t& counter = ints_[consequent->ints_activation_count];
      if (kDirect && consequent->combine) {
        if (!block.planned) {  // (else sum_direct combines it)
          const OutputSpec& out = e_.outputs[static_cast<std::size_t>(consequent->output)];
          double& c = reals_[consequent->reals_combined + static_cast<std::size_t>(consequent->term)];
          c = std::max(c, combined_degree(out, degree, fire != 0));
          counter += fire;
        }
        continue;
      }
      if (kDirect && consequent->direct) {
        if (block.planned) {  // sum_direct adds it; the hedges carry over all the same
          continue;
        }
        // fuzzylite's WeightedAverage/WeightedSum: sum += w * z, weights += w over the
        // activations in order. Adding +0.0 for a rule that does not fire changes nothing (the
        // sums start at +0.0 and are never -0.0).
        double* sums = reals_ + consequent->reals_direct;
        if (consequent->z_kind == detail::WeightedZ::Constant) {
          const double wz = degree * consequent->z;
          sums[0] += fire ? wz : 0.0;
          sums[1] += fire ? degree : 0.0;
        } else if (fire) {
          const OutputSpec& out = e_.outputs[static_cast<std::size_t>(consequent->output)];
          sums[0] += degree * weighted_z(out, consequent->term, degree);
          sums[1] += degree;
        }
        counter += fire;
        continue;
      }
      const auto count = static_cast<std::size_t>(counter);
      reals_[consequent->reals_activation_degree + count] = degree;
      ints_[consequent->ints_activation_term + count] = consequent->term;
      ints_[consequent->ints_activation_implication + count] = static_cast<std::int32_t>(block.implication);
      counter += fire;
    }
  }

  // The block's consequents to direct outputs (detail::DirectEntry), output by output, the
  // sums and the count in registers: sum += w * z, weights += w for each rule that fires, in
  // rule order (fuzzylite's WeightedAverage/WeightedSum over the activations in order). Adding
  // +0.0 for a rule that does not fire changes nothing (the sums start at +0.0 and are never
  // -0.0), so Constant and Linear terms are added without a branch.
  // What an activation of degree `degree` contributes to its term's combined degree
  // (aggregate(): max over the term's activations; -inf: none): fuzzylite's min ignores a NaN
  // degree (the row unclipped: +inf); a product with it is NaN, which its max ignores.
  static double combined_degree(const OutputSpec& out, double degree, bool fire) noexcept {
    const bool product = out.combined_implication == TNorm::AlgebraicProduct;
    const double d = degree != degree ? (product ? -kInf : kInf) : degree;
    return fire ? d : -kInf;
  }

  void sum_direct(const detail::BlockSpec& block) noexcept {
    const double* degrees = reals_ + e_.reals_rule_degree;
    const double* in = reals_ + e_.reals_inputs;
    const double* coefficients = e_.linear_coefficients.data();
    for (std::uint32_t g = block.group_begin; g < block.group_end; ++g) {
      const detail::DirectGroup& group = e_.direct_groups[g];
      const OutputSpec& out = e_.outputs[group.output];
      std::int32_t& counter = ints_[out.ints_activation_count];
      if (out.planned_combine) {  // the per-term degrees (aggregate's combine_by_term)
        double* combined = reals_ + out.reals_combined;
        std::int32_t count = counter;
        for (std::uint32_t k = group.begin; k < group.end; ++k) {
          const detail::DirectEntry& entry = e_.direct_entries[k];
          const double rule_degree = degrees[entry.rule];
          const bool fire = detail::fires(rule_degree);
          const double w = entry.hedge_count == 0
                               ? rule_degree
                               : apply_hedges(rule_degree, entry.hedge_begin, entry.hedge_count);
          double& c = combined[static_cast<std::size_t>(entry.term)];
          c = std::max(c, combined_degree(out, w, fire));
          count += fire ? 1 : 0;
        }
        counter = count;
        continue;
      }
      double* sums = reals_ + out.reals_direct;
      double sum = sums[0], weights = sums[1];
      std::int32_t count = counter;
      const detail::DirectEntry* entry = e_.direct_entries.data() + group.begin;
      const detail::DirectEntry* const end = e_.direct_entries.data() + group.end;
      for (; entry < end; ++entry) {
        const double rule_degree = degrees[entry->rule];
        const bool fire = detail::fires(rule_degree);
        const double w = entry->hedge_count == 0
                             ? rule_degree
                             : apply_hedges(rule_degree, entry->hedge_begin, entry->hedge_count);
        count += fire ? 1 : 0;
        double z;
        switch (entry->z_kind) {
          case detail::WeightedZ::Constant:
            z = entry->z;
            break;
          case detail::WeightedZ::Linear: {
            // membership_of(Linear) term by term, in its order.
            const double* c = coefficients + entry->linear_begin;
            double result = 0.0;
            for (std::uint32_t i = 0; i < entry->linear_count; ++i) result += c[i] * in[i];
            if (entry->linear_constant) result += entry->z;
            z = result;
            break;
          }
          default:
            if (fire) {
              sum += w * weighted_z(out, entry->term, w);
              weights += w;
            }
            continue;
        }
        const double wz = w * z;
        sum += fire ? wz : 0.0;
        weights += fire ? w : 0.0;
      }
      sums[0] = sum;
      sums[1] = weights;
      counter = count;
    }
  }

  template <bool kDirect>
  void activate(const detail::BlockSpec& block) noexcept {
    const std::size_t begin = block.rule_begin, end = begin + block.rule_count;
    const Activation& activation = block.activation;
    switch (activation.kind) {
      case ActivationKind::General:
        if (block.chained) {  // a rule may read what the rules before it activated
          for (std::size_t r = begin; r < end; ++r) {
            compute(r, block);
            trigger<kDirect>(r, block);
          }
          return;
        }
        // Degrees do not depend on what earlier rules triggered: compute them all, then trigger.
        if (block.min_folds_only && !values_have_nan_) {
          compute_min_folds(begin, end);
        } else {
          for (std::size_t r = begin; r < end; ++r) compute(r, block);
        }
        if (!(kDirect && block.all_direct))
          for (std::size_t r = begin; r < end; ++r) trigger<kDirect>(r, block);
        if (kDirect) sum_direct(block);
        return;
      case ActivationKind::First:
      case ActivationKind::Last: {
        int activated = 0;
        const bool forward = activation.kind == ActivationKind::First;
        for (std::size_t k = 0; k < block.rule_count; ++k) {
          const std::size_t r = forward ? begin + k : end - 1 - k;
          const double degree = compute(r, block);
          if (activated < activation.number_of_rules && detail::fires(degree) &&
              fl_ge(degree, activation.threshold)) {
            trigger<kDirect>(r, block);
            ++activated;
          }
        }
        return;
      }
      case ActivationKind::Highest:
      case ActivationKind::Lowest: {
        // A binary heap of the candidate rules, built and popped as std::priority_queue does, so
        // that rules of equal degree come out in the same order as in fuzzylite.
        std::int32_t* heap = ints_ + e_.ints_heap;
        std::size_t size = 0;
        const double* degrees = reals_ + e_.reals_rule_degree;
        const bool highest = activation.kind == ActivationKind::Highest;
        const auto before = [degrees, highest](std::int32_t a, std::int32_t b) {
          return highest ? degrees[a] < degrees[b] : degrees[a] > degrees[b];
        };
        for (std::size_t r = begin; r < end; ++r) {
          if (detail::fires(compute(r, block))) {
            heap[size++] = static_cast<std::int32_t>(r);
            std::push_heap(heap, heap + size, before);
          }
        }
        for (int activated = 0; size > 0 && activated < activation.number_of_rules; ++activated) {
          trigger<kDirect>(static_cast<std::size_t>(heap[0]), block);
          std::pop_heap(heap, heap + size, before);
          --size;
        }
        return;
      }
      case ActivationKind::Proportional: {
        double sum = 0.0;
        for (std::size_t r = begin; r < end; ++r) sum += compute(r, block);
        for (std::size_t r = begin; r < end; ++r) {
          reals_[e_.reals_rule_degree + r] /= sum;
          trigger<kDirect>(r, block);
        }
        return;
      }
      case ActivationKind::Threshold: {
        for (std::size_t r = begin; r < end; ++r) {
          const double degree = compute(r, block);
          if (passes(degree, activation.comparison, activation.threshold)) trigger<kDirect>(r, block);
        }
        return;
      }
    }
  }

  static bool passes(double degree, Comparison comparison, double threshold) noexcept {
    switch (comparison) {
      case Comparison::LessThan:
        return fl_lt(degree, threshold);
      case Comparison::LessThanOrEqualTo:
        return fl_le(degree, threshold);
      case Comparison::EqualTo:
        return fl_eq(degree, threshold);
      case Comparison::NotEqualTo:
        return !fl_eq(degree, threshold);
      case Comparison::GreaterThanOrEqualTo:
        return fl_ge(degree, threshold);
      case Comparison::GreaterThan:
        return fl_gt(degree, threshold);
    }
    return false;
  }

  // ---- defuzzification ----------------------------------------------------------------------

  const double* row(const OutputSpec& out, const double* samples, std::int32_t term) const noexcept {
    const std::int32_t dynamic = out.dynamic_row[static_cast<std::size_t>(term)];
    if (dynamic != detail::kNone) {
      const std::size_t rows = samples == out.samples.data() ? out.reals_dynamic : out.reals_dynamic_right;
      return reals_ + rows + static_cast<std::size_t>(dynamic) * out.padded;
    }
    return samples + static_cast<std::size_t>(term) * out.padded;
  }

  // The rows of the terms that depend on the evaluation: a Linear term is one value at every
  // point; a Function over variables is evaluated at each point (for the Bisector also at its
  // right-side points, stored like samples_right).
  void fill_dynamic_rows(const OutputSpec& out) noexcept {
    const std::span<const double> inputs(reals_ + e_.reals_inputs, e_.inputs.size());
    const std::span<const double> outputs = output_values();
    const auto n = static_cast<std::size_t>(out.resolution);
    for (std::size_t t = 0; t < out.terms.size(); ++t) {
      const std::int32_t dynamic = out.dynamic_row[t];
      if (dynamic == detail::kNone) continue;
      double* r = reals_ + out.reals_dynamic + static_cast<std::size_t>(dynamic) * out.padded;
      if (const auto* function = std::get_if<Function>(&out.terms[t])) {
        for (std::size_t i = 0; i < n; ++i)
          r[i] = evaluate_function(function->program, out.x[i], inputs, outputs);
        if (!out.samples_right.empty()) {
          double* right = reals_ + out.reals_dynamic_right + static_cast<std::size_t>(dynamic) * out.padded;
          for (std::size_t j = 0; j < n; ++j)
            right[n - 1 - j] = evaluate_function(
                function->program, out.maximum - (static_cast<double>(j) + 0.5) * out.dx, inputs, outputs);
        }
        continue;
      }
      const double value = membership(out.terms[t], 0.0, inputs);
      std::fill(r, r + out.resolution, value);
      if (!out.samples_right.empty()) {
        double* right = reals_ + out.reals_dynamic_right + static_cast<std::size_t>(dynamic) * out.padded;
        std::fill(right, right + out.resolution, value);
      }
    }
  }

  // The aggregated fuzzy set at the sample points of `samples` (out.samples, or for the
  // Bisector out.samples_right), into `aggregated`; on the fast path also the Centroid's sums.
  template <bool kDirect>
  void aggregate(const OutputSpec& out, std::size_t count, const double* samples, double* aggregated,
                 double& weighted_sum, double& sum, bool& have_sums) noexcept {
    const double* degree = reals_ + out.reals_activation_degree;
    const std::int32_t* term = ints_ + out.ints_activation_term;
    have_sums = false;
    if (out.combine_by_term) {
      // max_k I(row_t, d_k) == I(row_t, max_k d_k) for I = min or product over rows >= 0.
      // A NaN degree: fuzzylite's min ignores it (the row unclipped: degree +inf); a product
      // with it is NaN, which fuzzylite's max ignores (no contribution).
      double* combined = reals_ + out.reals_combined;
      std::size_t fired_count = 0;
      const bool product = out.combined_implication == TNorm::AlgebraicProduct;
      const std::size_t terms = out.terms.size();
      if (!(kDirect && out.planned_combine)) {  // (else the rules combined them already)
        for (std::size_t t = 0; t < terms; ++t) combined[t] = -kInf;  // -inf: not activated
        for (std::size_t k = 0; k < count; ++k) {
          double d = degree[k];
          if (d != d) {
            if (product) continue;
            d = kInf;
          }
          double& c = combined[static_cast<std::size_t>(term[k])];
          c = std::max(c, d);
        }
      }
      // The activated terms' sample rows and degrees, compacted for the kernel.
      const double** fired_rows = fired_rows_;
      double* fired_degree = combined + terms;
      // The samples where some activated row is not 0 (out.support: per term, in whole blocks).
      std::size_t begin = out.padded, end = 0;
      for (std::size_t t = 0; t < terms; ++t)
        if (combined[t] != -kInf) {
          fired_rows[fired_count] = samples + t * out.padded;
          fired_degree[fired_count++] = combined[t];
          begin = std::min(begin, out.support[2 * t]);
          end = std::max(end, out.support[2 * t + 1]);
        }
      if (begin >= end) begin = end = 0;
      if (product) {
        clip_product_and_sum(aggregated, fired_rows, fired_degree, fired_count, out.padded, begin, end,
                             out.x.data(), weighted_sum, sum);
      } else {
        clip_min_and_sum(aggregated, fired_rows, fired_degree, fired_count, out.padded, begin, end,
                         out.x.data(), weighted_sum, sum);
      }
      have_sums = true;
      return;
    }
    if (out.dynamic_rows > 0 && samples == out.samples.data()) fill_dynamic_rows(out);
    const auto n = static_cast<std::size_t>(out.resolution);
    const std::int32_t* implication = ints_ + out.ints_activation_implication;
    if (!out.has_aggregation) {  // a single activated term (checked at compile time)
      const double* r = row(out, samples, term[0]);
      const auto imp = static_cast<TNorm>(implication[0]);
      for (std::size_t i = 0; i < n; ++i) aggregated[i] = tnorm(imp, r[i], degree[0]);
      return;
    }
    std::fill(aggregated, aggregated + n, 0.0);
    for (std::size_t k = 0; k < count; ++k)
      fold_activation(static_cast<TNorm>(implication[k]), out.aggregation, aggregated,
                      row(out, samples, term[k]), degree[k], n);
  }

  template <bool kDirect>
  double defuzzify_integral(const OutputSpec& out, std::size_t count) noexcept {
    if (!out.finite_range) return kNaN;
    double weighted_sum = 0.0, sum = 0.0;
    bool have_sums = false;
    aggregate<kDirect>(out, count, out.samples.data(), reals_ + out.reals_aggregated, weighted_sum, sum,
                       have_sums);
    const double* y = reals_ + out.reals_aggregated;
    const int resolution = out.resolution;
    const double* x = out.x.data();
    switch (out.defuzzifier.kind) {
      case DefuzzifierKind::Centroid: {
        if (!have_sums) centroid_sums(y, x, static_cast<std::size_t>(resolution), weighted_sum, sum);
        return weighted_sum / sum;
      }
      case DefuzzifierKind::Bisector: {
        // Areas grow from both ends, one sample at a time, the smaller side first. fuzzylite
        // takes the right side's samples at max - (j + 1/2) dx, which differ from the left
        // side's min + (i + 1/2) dx in the last bits: they have their own rows, as there.
        double unused_sum = 0.0, unused_weighted = 0.0;
        bool unused = false;
        double* y_right = reals_ + out.reals_aggregated_right;
        aggregate<kDirect>(out, count, out.samples_right.data(), y_right, unused_weighted, unused_sum,
                           unused);
        int left = 0, right = 0;
        double left_area = 0.0, right_area = 0.0, x_left = out.minimum, x_right = out.maximum;
        for (int counter = resolution; counter-- > 0;) {
          if (fl_le(left_area, right_area)) {
            x_left = out.minimum + (left + 0.5) * out.dx;
            left_area += y[left];
            ++left;
          } else {
            x_right = out.maximum - (right + 0.5) * out.dx;
            right_area += y_right[resolution - 1 - right];
            ++right;
          }
        }
        return (left_area * x_right + right_area * x_left) / (left_area + right_area);
      }
      case DefuzzifierKind::SmallestOfMaximum:
        return of_maximum<DefuzzifierKind::SmallestOfMaximum>(y, x, resolution, out.minimum, out.maximum);
      case DefuzzifierKind::LargestOfMaximum:
        return of_maximum<DefuzzifierKind::LargestOfMaximum>(y, x, resolution, out.minimum, out.maximum);
      case DefuzzifierKind::MeanOfMaximum:
        return of_maximum<DefuzzifierKind::MeanOfMaximum>(y, x, resolution, out.minimum, out.maximum);
      default:
        return kNaN;
    }
  }

  // The value z of activated term `t` of a weighted output at activation degree w. Automatic:
  // each term by its own type, as fuzzylite does (checked by experiment): Constant and Linear
  // terms give their value, the others their Tsukamoto value. tsukamoto() of a Constant or
  // Linear term is its value, so Automatic is Tsukamoto.
  double weighted_z(const OutputSpec& out, std::int32_t t, double w) const noexcept {
    const TermShape& shape = out.terms[static_cast<std::size_t>(t)];
    const std::span<const double> inputs(reals_ + e_.reals_inputs, e_.inputs.size());
    // Constant and Linear terms (the common Takagi-Sugeno case) are their value either way.
    if (const auto* constant = std::get_if<Constant>(&shape)) return constant->value;
    if (const auto* linear = std::get_if<Linear>(&shape)) return detail::membership_of(*linear, inputs);
    const std::span<const double> outputs = output_values();
    return out.defuzzifier.weighted_type == WeightedType::TakagiSugeno
               ? slot_membership(shape, w, inputs, outputs)
               : tsukamoto(shape, w, out.minimum, out.maximum, inputs, outputs);
  }

  double defuzzify_weighted(const OutputSpec& out, std::size_t count) const noexcept {
    const double* degree = reals_ + out.reals_activation_degree;
    const std::int32_t* term = ints_ + out.ints_activation_term;
    double sum = 0.0, weights = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      const double w = degree[k];
      sum += w * weighted_z(out, term[k], w);
      weights += w;
    }
    return out.defuzzifier.kind == DefuzzifierKind::WeightedSum ? sum : sum / weights;
  }

  // fuzzylite's OutputVariable::defuzzify.
  template <bool kDirect>
  double finish_output(std::size_t o) noexcept {
    const OutputSpec& out = e_.outputs[o];
    double& last = reals_[e_.reals_last_value + o];
    if (!out.enabled) return last;  // fuzzylite leaves a disabled output's value alone
    double& previous = reals_[e_.reals_previous_value + o];
    if (std::isfinite(last)) previous = last;
    const auto count = static_cast<std::size_t>(ints_[out.ints_activation_count]);
    double result;
    if (count > 0 && out.has_defuzzifier) {
      if (kDirect && out.direct) {
        const double* sums = reals_ + out.reals_direct;
        result = out.defuzzifier.kind == DefuzzifierKind::WeightedSum ? sums[0] : sums[0] / sums[1];
      } else {
        result = out.integral ? defuzzify_integral<kDirect>(out, count) : defuzzify_weighted(out, count);
      }
    } else {
      result = out.lock_previous && previous == previous ? previous : out.default_value;
    }
    last = out.lock_range ? detail::fl_bound(result, out.minimum, out.maximum) : result;
    return last;
  }

  const CompiledEngine& e_;
  double* reals_;
  std::int32_t* ints_;
  bool values_have_nan_ = true;
  const double* fired_rows_[detail::kMaxCombinedTerms];
};

}  // namespace

void evaluate(const Engine& engine, std::span<const double> inputs, Workspace& workspace,
              std::span<double> outputs) noexcept {
  if (!workspace.belongs_to(engine)) {
    std::fill(outputs.begin(), outputs.end(), kNaN);
    return;
  }
  const CompiledEngine& e = engine.compiled();
  double* reals = WorkspaceAccess::reals(workspace);
  std::int32_t* ints = WorkspaceAccess::integers(workspace);
  if (e.semantics == Semantics::Matlab) {
    detail::evaluate_matlab(e, reals, ints, inputs, outputs);
    return;
  }
  Evaluation(e, reals, ints).run<true>(inputs, outputs);
}

std::size_t evaluate_batch(const Engine& engine, std::span<const double> inputs, Workspace& workspace,
                           std::span<double> outputs) noexcept {
  const std::size_t ni = engine.input_count(), no = engine.output_count();
  std::size_t rows = ni > 0 ? inputs.size() / ni : (no > 0 ? outputs.size() / no : 0);
  if (no > 0) rows = std::min(rows, outputs.size() / no);
  if (!workspace.belongs_to(engine)) {
    std::fill(outputs.begin(), outputs.begin() + static_cast<std::ptrdiff_t>(rows * no), kNaN);
    return rows;
  }
  const CompiledEngine& e = engine.compiled();
  double* reals = WorkspaceAccess::reals(workspace);
  std::int32_t* ints = WorkspaceAccess::integers(workspace);
  if (e.semantics == Semantics::Matlab) {
    for (std::size_t r = 0; r < rows; ++r)
      detail::evaluate_matlab(e, reals, ints, inputs.subspan(r * ni, ni), outputs.subspan(r * no, no));
    return rows;
  }
  Evaluation evaluation(e, reals, ints);
  for (std::size_t r = 0; r < rows; ++r)
    evaluation.run<true>(inputs.subspan(r * ni, ni), outputs.subspan(r * no, no));
  return rows;
}

void evaluate(const Engine& engine, std::span<const double> inputs, Workspace& workspace,
              std::span<double> outputs, Trace& trace) {
  std::vector<double> values(engine.output_count(), kNaN);
  std::vector<double> previous_outputs;  // what a Function term read during fuzzification
  if (workspace.belongs_to(engine)) {
    const CompiledEngine& e = engine.compiled();
    double* reals = WorkspaceAccess::reals(workspace);
    previous_outputs.assign(reals + e.reals_last_value, reals + e.reals_last_value + engine.output_count());
    // The rules of disabled blocks keep degree 0 and "not fired" in the trace.
    std::fill(reals + e.reals_rule_degree, reals + e.reals_rule_degree + e.rules.size(), 0.0);
    std::int32_t* ints = WorkspaceAccess::integers(workspace);
    std::fill(ints + e.ints_rule_fired, ints + e.ints_rule_fired + e.rules.size(), 0);
  }
  if (workspace.belongs_to(engine) && engine.compiled().semantics == Semantics::Fuzzylite) {
    // Through the activation lists (which the trace reports), not the direct sums.
    Evaluation(engine.compiled(), WorkspaceAccess::reals(workspace), WorkspaceAccess::integers(workspace))
        .run<false>(inputs, values);
  } else {
    evaluate(engine, inputs, workspace, values);
  }
  std::copy_n(values.begin(), std::min(values.size(), outputs.size()), outputs.begin());
  trace = Trace{};
  if (!workspace.belongs_to(engine)) return;
  const CompiledEngine& e = engine.compiled();
  const double* reals = WorkspaceAccess::reals(workspace);
  const std::int32_t* ints = WorkspaceAccess::integers(workspace);
  trace.inputs.assign(reals + e.reals_inputs, reals + e.reals_inputs + e.inputs.size());
  for (std::size_t i = 0; i < e.inputs.size(); ++i) {
    std::vector<double> degrees;
    for (const Term& term : e.model.inputs[i].terms)
      degrees.push_back(membership(term.shape, trace.inputs[i], trace.inputs, previous_outputs));
    trace.input_degrees.push_back(std::move(degrees));
  }
  for (std::size_t r = 0; r < e.rules.size(); ++r)
    trace.rules.push_back({e.rules[r].block, e.rules[r].index_in_block, reals[e.reals_rule_degree + r],
                           ints[e.ints_rule_fired + r] != 0});
  for (std::size_t o = 0; o < e.outputs.size(); ++o) {
    const OutputSpec& out = e.outputs[o];
    OutputTrace ot;
    const auto count = static_cast<std::size_t>(ints[out.ints_activation_count]);
    for (std::size_t k = 0; k < count; ++k)
      ot.activated.push_back({static_cast<std::size_t>(ints[out.ints_activation_term + k]),
                              reals[out.reals_activation_degree + k]});
    ot.defuzzified = out.enabled && count > 0 && out.has_defuzzifier;
    if (e.semantics == Semantics::Matlab) {
      if (out.enabled && out.integral) {
        ot.x = e.matlab.x[o];
        const double* y = reals + e.matlab.reals_aggregated + o * detail::kMatlabPoints;
        ot.membership.assign(y, y + detail::kMatlabPoints);
      }
    } else if (ot.defuzzified && out.integral && out.finite_range) {
      const auto n = static_cast<std::size_t>(out.resolution);
      ot.x.assign(out.x.begin(), out.x.begin() + static_cast<std::ptrdiff_t>(n));
      ot.membership.assign(reals + out.reals_aggregated, reals + out.reals_aggregated + n);
    }
    ot.value = values[o];
    trace.outputs.push_back(std::move(ot));
  }
}

}  // namespace fuzzynav::fuzzy
