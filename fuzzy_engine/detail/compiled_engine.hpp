// SPDX-License-Identifier: GPL-3.0-or-later
// The compiled form of an EngineModel (private to fuzzy_engine/): flat arrays of plain structs
// referring to each other by index, plus the layout of a Workspace's scratch arrays.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzzy_engine/detail/matlab.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy::detail {

inline constexpr std::int32_t kNone = -1;

struct InputSpec {
  double minimum = 0.0, maximum = 0.0;
  bool lock_range = false;
};

// A membership degree some proposition reads ("slot"): term `term` of input `input`.
// Gaussian terms (the common case) get their own loop with the denominator precomputed.
struct GaussianSlot {
  std::int32_t input = 0, slot = 0;
  double mean = 0.0, denominator = 1.0, height = 1.0;  // denominator = 2 sd^2, as fuzzylite computes it
};
// The other terms by kind, their parameters in `p` (the type's fields in declaration order,
// height last). The compiler sorts them by kind into runs (SlotRun), so that fuzzification
// switches once per run and the formula is inlined in a loop over the run; Discrete, Linear
// and Function terms (Generic) are GenericSlots, through the variant.
enum class SlotKind : std::uint8_t {
  Generic,
  Bell,
  Binary,
  Concave,
  Constant,
  Cosine,
  GaussianProduct,
  PiShape,
  Ramp,
  Rectangle,
  Sigmoid,
  SigmoidDifference,
  SigmoidProduct,
  Spike,
  SShape,
  Trapezoid,
  Triangle,
  ZShape
};
struct ShapeSlot {
  std::int32_t input = 0, slot = 0;
  SlotKind kind = SlotKind::Generic;
  double p[6] = {0, 0, 0, 0, 0, 0};
};
struct SlotRun {
  SlotKind kind = SlotKind::Generic;
  std::uint32_t begin = 0, end = 0;  // into CompiledEngine::shape_slots
};
struct GenericSlot {
  std::int32_t input = 0, slot = 0;
  TermShape shape;
};

// How a weighted defuzzifier (WeightedAverage, WeightedSum) gets a consequent term's value z:
// a Constant's value (known at compile time), a Linear term over the inputs, or the term's
// TakagiSugeno membership / Tsukamoto value at the activation degree.
enum class WeightedZ : std::uint8_t { Constant, Linear, Other };

// The values the antecedents read ("values", one array): first every slot's membership
// degree, then each distinct (slot, hedges) combination with its hedges applied (hedges apply
// from the last one written to the first), then constants (`x is any`, a disabled variable).
struct HedgedValue {
  std::int32_t slot = 0;
  std::uint32_t hedge_begin = 0, hedge_count = 0;
};

// Chained inference: a proposition over an output variable reads the degree to which the
// rules evaluated so far activated the term (fuzzylite's Aggregated::activationDegree: the
// output's aggregation folded from 0 over that term's activations, or their sum without an
// aggregation), hedges applied. Its value is recomputed just before each rule that reads it.
struct OutputValue {
  std::int32_t output = 0, term = 0;
  std::uint32_t hedge_begin = 0, hedge_count = 0;
  std::uint32_t value = 0;  // its index in the values
};

enum class OpCode : std::uint8_t { Value, And, Or };
struct Instruction {
  OpCode op = OpCode::Value;
  std::int32_t value = 0;  // index into the values when op == Value
};

// How a rule's antecedent is evaluated: a fold of one operator over a list of values (a single
// proposition; a left-deep chain `a and b and c`; any tree of only Minimum-`and`s or only
// Maximum-`or`s, which are exactly associative and commutative), or a postfix program.
enum class AntecedentShape : std::uint8_t { Fold, Program };

struct ConsequentSpec {
  std::int32_t output = 0, term = 0;
  std::uint32_t hedge_begin = 0, hedge_count = 0;
  bool output_enabled = true;
  // `direct`: the output is weighted-defuzzified straight from the rules (OutputSpec::direct):
  // the activation goes into its sums of w * z and w instead of the activation list.
  bool direct = false;
  WeightedZ z_kind = WeightedZ::Other;
  double z = 0.0;                  // WeightedZ::Constant: the value
  std::uint32_t reals_direct = 0;  // the output's sums (OutputSpec::reals_direct)
  // `combine`: the output combines its activations by term (OutputSpec::planned_combine): the
  // activation goes straight into the output's per-term degree.
  bool combine = false;
  std::uint32_t reals_combined = 0;
  // The output's activation list in the workspace (copied from its OutputSpec).
  std::uint32_t reals_activation_degree = 0, ints_activation_term = 0, ints_activation_implication = 0,
                ints_activation_count = 0;
};

// A consequent of a General, unchained block to a direct output (OutputSpec::direct), as the
// block's plan adds it: after the block's rule degrees are known, the entries of each output
// are summed in registers (rule order, which is fuzzylite's activation order). `hedges`: every
// hedge applied to the running degree up to this consequent (fuzzylite applies consequent
// hedges to one running degree), ready for apply_hedges.
struct DirectEntry {
  std::uint32_t rule = 0;
  std::uint32_t hedge_begin = 0, hedge_count = 0;
  WeightedZ z_kind = WeightedZ::Other;
  std::int32_t term = 0;
  double z = 0.0;  // Constant: the value; Linear: the constant coefficient (when present), else 0
  std::uint32_t linear_begin = 0, linear_count = 0;  // Linear: into CompiledEngine::linear_coefficients
  bool linear_constant = false;                      // Linear: has one coefficient more than inputs
};
// One output's entries of one block.
struct DirectGroup {
  std::uint32_t output = 0;
  std::uint32_t begin = 0, end = 0;  // into CompiledEngine::direct_entries
};

struct RuleSpec {
  AntecedentShape shape = AntecedentShape::Program;
  OpCode fold_op = OpCode::And;                       // Fold: the operator (irrelevant for a single value)
  std::uint32_t fold_begin = 0, fold_size = 0;        // Fold: into CompiledEngine::fold_values
  std::uint32_t program_begin = 0, program_size = 0;  // Program: into CompiledEngine::program
  std::uint32_t consequent_begin = 0, consequent_count = 0;
  double weight = 1.0;
  bool enabled = true;
  std::uint32_t block = 0, index_in_block = 0;
  // Chained inference: the output values this rule reads, into CompiledEngine::output_values.
  std::uint32_t output_value_begin = 0, output_value_count = 0;
};

struct BlockSpec {
  bool enabled = true;
  TNorm conjunction = TNorm::Minimum;  // meaningful when a rule uses `and` (checked at compile time)
  SNorm disjunction = SNorm::Maximum;  // ... `or`
  TNorm implication = TNorm::Minimum;  // ... when a consequent's output is integral-defuzzified
  Activation activation;
  std::uint32_t rule_begin = 0, rule_count = 0;
  bool min_folds_only = false;  // every rule: one proposition or a fold of Minimum-`and`s
  // A rule reads an output variable: General activation then computes and triggers rule by
  // rule, as fuzzylite does (a later rule sees what an earlier one activated).
  bool chained = false;
  // General and unchained: the consequents to direct outputs are planned as DirectGroups
  // [group_begin, group_end); `all_direct`: no other consequent (nothing to trigger).
  bool planned = false, all_direct = false;
  std::uint32_t group_begin = 0, group_end = 0;
};

struct OutputSpec {
  bool enabled = true;
  double minimum = 0.0, maximum = 0.0;
  bool lock_range = false;
  double default_value = 0.0;
  bool lock_previous = false;
  bool has_defuzzifier = false;
  Defuzzifier defuzzifier;
  bool integral = false;  // Centroid, Bisector, *OfMaximum
  bool has_aggregation = false;
  SNorm aggregation = SNorm::Maximum;
  std::vector<TermShape> terms;

  // Integral defuzzifiers: the sample points and every term's membership at them.
  bool finite_range = false;  // min + max is finite (else fuzzylite's result is NaN)
  int resolution = 0;
  std::size_t padded = 0;  // resolution rounded up to a multiple of kPad
  double dx = 0.0;
  std::vector<double> x;        // padded with zeros
  std::vector<double> samples;  // [term][padded], padded with zeros
  // Bisector only: the samples at fuzzylite's right-side points max - (j + 1/2) dx, stored at
  // index resolution - 1 - j (next to the left-side point they approximate).
  std::vector<double> samples_right;
  // Per term: its row in the workspace, or kNone. Linear terms and Function terms that read
  // variables depend on the evaluation: they are sampled at each one.
  std::vector<std::int32_t> dynamic_row;
  std::size_t dynamic_rows = 0;
  // Maximum aggregation of Minimum or AlgebraicProduct implications over finite,
  // non-negative samples: activations of one term combine into one degree first (exact).
  bool combine_by_term = false;
  TNorm combined_implication = TNorm::Minimum;
  // combine_by_term in an engine without chained inference: the rules write the per-term
  // degrees directly (no activation lists; a trace still goes through the lists).
  bool planned_combine = false;
  // combine_by_term: per term [begin, end) of the samples outside which its rows (left and, for
  // the Bisector, right) are 0; begin a multiple of kLanes, end one or `padded`.
  std::vector<std::size_t> support;

  // Weighted defuzzifier without Function terms, in an engine without chained inference: the
  // rules add each activation's w * z and w to two running sums (in activation order, as
  // fuzzylite's WeightedAverage adds them), nothing is listed or dispatched per activation.
  // A trace evaluates through the lists instead (it reports the activations).
  bool direct = false;
  std::size_t reals_direct = 0;  // [2]: sum of w * z, sum of w

  // Workspace layout.
  std::size_t activation_capacity = 0;
  std::size_t reals_activation_degree = 0;  // [activation_capacity]
  std::size_t ints_activation_term = 0;     // [activation_capacity]
  std::size_t ints_activation_implication = 0;
  std::size_t ints_activation_count = 0;   // [1]
  std::size_t reals_aggregated = 0;        // [padded]
  std::size_t reals_aggregated_right = 0;  // [padded] (Bisector)
  std::size_t reals_combined = 0;          // [2 * terms]
  std::size_t reals_dynamic = 0;           // [dynamic_rows * padded]
  std::size_t reals_dynamic_right = 0;     // [dynamic_rows * padded] (Bisector: right-side points)
};

inline constexpr std::size_t kLanes = 16;  // the kernel's block of samples
inline constexpr std::size_t kPad = 4;     // sample arrays are padded to a multiple of this
// Outputs with more terms than this take the general aggregation path (the fast path keeps
// the activated terms' row pointers on the stack).
inline constexpr std::size_t kMaxCombinedTerms = 64;

struct CompiledEngine {
  EngineModel model;
  Semantics semantics = Semantics::Fuzzylite;
  MatlabData matlab;  // Semantics::Matlab only
  std::vector<InputSpec> inputs;
  std::vector<GaussianSlot> gaussian_slots;
  std::vector<ShapeSlot> shape_slots;  // sorted by kind
  std::vector<SlotRun> slot_runs;
  std::vector<GenericSlot> generic_slots;
  std::size_t slot_count = 0;
  std::vector<HedgedValue> hedged_values;         // values [slot_count, slot_count + hedged)
  std::vector<double> constants;                  // values [slot_count + hedged, ...)
  std::size_t static_value_count = 0;             // slots, hedged values, constants
  std::vector<OutputValue> output_values;         // values [static_value_count, value_count)
  std::vector<std::uint32_t> rule_output_values;  // into output_values, per rule (RuleSpec)
  std::size_t value_count = 0;
  std::vector<Hedge> hedges;
  std::vector<std::uint32_t> fold_values;
  std::vector<Instruction> program;
  std::vector<ConsequentSpec> consequents;
  std::vector<RuleSpec> rules;
  std::vector<BlockSpec> blocks;
  std::vector<OutputSpec> outputs;
  std::size_t max_stack = 1;
  bool any_direct = false;  // some output is OutputSpec::direct
  std::vector<DirectEntry> direct_entries;
  std::vector<DirectGroup> direct_groups;
  std::vector<double> linear_coefficients;

  // Workspace layout.
  std::size_t reals_size = 0, integers_size = 0;
  std::size_t reals_inputs = 0, reals_values = 0, reals_rule_degree = 0, reals_stack = 0;
  std::size_t reals_last_value = 0, reals_previous_value = 0;
  std::size_t ints_rule_fired = 0, ints_heap = 0;
};

}  // namespace fuzzynav::fuzzy::detail
