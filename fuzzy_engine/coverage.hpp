// SPDX-License-Identifier: GPL-3.0-or-later
// Coverage analysis of a rulebase: where no rule fires strongly, which rules never matter,
// which ones conflict or repeat each other, which terms no rule uses, and how far the outputs
// are from a declared mirror symmetry (`fuzzynav validate --coverage`, docs/rulebase.md).
//
// The "strength" at an input point is the strongest rule activation there: the maximum over
// the enabled rules of enabled blocks of weight * antecedent degree (fuzzylite's activation
// degree; the activation method, implication and aggregation play no part). The exact part
// works on the EngineModel alone; the sampled part and the symmetry check evaluate the compiled
// engine (or, for the symmetry check, an evaluator the caller passes).
//
// Two answers to "is the strongest activation >= T everywhere?":
// - exact: a branch-and-bound over the input box with interval bounds (interval.hpp). Each box
//   is proven covered (>= T at every point), proven uncovered (< T at every point) or split;
//   boxes left when the budget or the resolution runs out are "undecided". Every point below T
//   lies in an uncovered or undecided box, so the exact part never misses a gap.
// - sampled: a seeded quasi-random sequence over the box (an additive recurrence with the
//   generalised golden ratio, Roberts 2018, shifted by a seeded random offset): the fraction
//   below T, the worst points and the per-rule statistics. Each sampled point below T is
//   checked against the exact part's boxes (a violation would be a soundness bug). The sampled
//   degrees are the compiled engine's own (fuzzy::evaluate with a Trace), so the check also
//   ties the interval bounds to what the engine computes.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fuzzy_engine/interval.hpp"
#include "fuzzy_engine/model.hpp"

namespace fuzzynav::fuzzy {

// An axis-aligned box of the input space: one interval per input variable, in model order.
struct Box {
  std::vector<interval::Interval> ranges;

  bool contains(std::span<const double> point) const;
  double volume_fraction(const Box& whole) const;  // product of width ratios (1 for a point range)
};

// Each input's [minimum, maximum]; throws std::invalid_argument naming an input whose range is
// not finite (coverage needs a bounded box).
Box input_box(const EngineModel& model);

struct RuleRef {
  std::size_t block = 0;  // index into EngineModel::rule_blocks
  std::size_t rule = 0;   // index into that block's rules
  bool operator==(const RuleRef&) const = default;
};

// The rules that take part: enabled rules of enabled rule blocks, in file order.
std::vector<RuleRef> active_rules(const EngineModel& model);
// "block/rule" with 1-based numbers, e.g. "1/8" (what messages and reports show).
std::string rule_label(const RuleRef& rule);

// Rule activations (weight * antecedent degree) of `rules`, at a point or bounded over a box.
// Built once per model; evaluates each used (input, term) membership once per point.
class ActivationEvaluator {
 public:
  ActivationEvaluator(const EngineModel& model, std::vector<RuleRef> rules);
  const std::vector<RuleRef>& rules() const { return rules_; }
  void at(std::span<const double> inputs, std::span<double> activations) const;
  void bounds(const Box& box, std::span<interval::Interval> activations) const;

 private:
  struct UsedTerm {
    std::size_t input;
    std::int32_t term;  // kNoTerm for `any`
  };
  struct CompiledRule {
    std::vector<std::size_t> proposition_terms;  // index into used_ per proposition
    std::vector<std::vector<Hedge>> proposition_hedges;
    std::vector<AntecedentNode> program;
    TNorm conjunction;
    SNorm disjunction;
    double weight;
  };
  const EngineModel* model_;
  std::vector<RuleRef> rules_;
  std::vector<UsedTerm> used_;
  std::vector<CompiledRule> compiled_;
};

// ---------------------------------------------------------------------------------------------
// Exact part

// What the analysis may hold in memory: the search tree, its queue of boxes with per-rule
// bounds, and the rule pairs of the overlap and subsumption checks (docs/reliability.md).
inline constexpr std::size_t kDefaultCoverageMemoryBytes = std::size_t{512} << 20;  // 512 MiB
// Rule pairs (overlap and subsumption candidates) checked at every sample, at most.
inline constexpr std::size_t kMaxCoveragePairs = 4'000'000;

// How far a long analysis has got, for a progress display: the phase ("exact", "sampled",
// "symmetry") and the share of it done, in [0, 1].
struct CoverageProgress {
  std::string_view phase;
  double fraction = 0.0;
};
using CoverageProgressCallback = std::function<void(const CoverageProgress&)>;

struct ExactCoverageOptions {
  double threshold = 0.1;
  std::size_t box_budget = 300'000;          // activation-bound evaluations the search may spend
  double min_width_fraction = 1.0 / 1024.0;  // a dimension narrower than this part of its range is not split
  std::size_t memory_limit_bytes = kDefaultCoverageMemoryBytes;  // the search stops (undecided) beyond it
  // The search stops (undecided) at this point of the steady clock; default: never.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  CoverageProgressCallback progress;  // called now and then with phase "exact"
};

struct ExactCoverage {
  bool proven = false;              // the strongest activation is >= threshold on the whole box
  std::vector<Box> uncovered;       // proven below the threshold everywhere (merged where adjacent)
  std::vector<Box> undecided;       // neither proven: resolution or budget reached (merged)
  double uncovered_fraction = 0.0;  // volume fractions of the input box
  double undecided_fraction = 0.0;
  double lowest_bound = 0.0;    // a lower bound of the strongest activation over the whole box
  std::size_t evaluations = 0;  // activation-bound evaluations spent
  bool budget_exhausted = false;
  bool memory_exhausted = false;  // stopped at memory_limit_bytes
  bool time_exhausted = false;    // stopped at the deadline

  // True if `point` lies in a box the search proved covered.
  bool proven_covered(std::span<const double> point) const;

  struct Node {            // the search tree: a leaf has no children
    int split_input = -1;  // -1: leaf
    double split_at = 0.0;
    std::int32_t below = -1, above = -1;  // children: input < split_at, input >= split_at
    enum class Status : std::uint8_t { Covered, Uncovered, Undecided, Split } status = Status::Undecided;
  };
  std::vector<Node> tree;  // tree[0] is the input box
  // The verdict on the leaf box that holds `point`: Covered, Uncovered or Undecided.
  Node::Status status_at(std::span<const double> point) const;
};

ExactCoverage exact_coverage(const EngineModel& model, const ExactCoverageOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Sampled part and per-rule statistics

struct CoverageOptions {
  double threshold = 0.1;
  std::size_t samples = 1'000'000;
  std::uint64_t seed = 1;
  std::size_t worst_points = 5;
  std::size_t box_budget = 300'000;
  double min_width_fraction = 1.0 / 1024.0;
  double overlap_threshold = 0.5;  // rules "overlap" where both activations exceed this
  // Overlapping rules contradict each other when, for an output both name, the centroids of
  // their terms lie more than this part of the output's range apart (e.g. HIGH vs NEGATIVE
  // speed, TURNLEFT vs SHIFTRIGHT), not merely neighbouring terms that blend (HIGH vs LOW).
  double conflict_separation = 0.25;
  std::size_t symmetry_samples = 100'000;
  double symmetry_tolerance = 1e-6;  // asymmetry below tolerance * output range width is noise
  // Bounds on a long analysis: wall-clock seconds for the whole of it (0: none) and memory.
  // Reaching either ends the analysis with what it has, marked partial (CoverageReport).
  double time_limit_s = 0.0;
  std::size_t memory_limit_bytes = kDefaultCoverageMemoryBytes;
  CoverageProgressCallback progress;
};

struct SampledPoint {
  std::vector<double> inputs;
  double strongest = 0.0;  // the strongest activation there
  std::size_t rule = 0;    // index into CoverageReport::rules of the strongest rule
};

struct RuleStatistics {
  RuleRef rule;
  double strongest_fraction = 0.0;  // of the samples where this rule is the (first) strongest
  double max_sampled = 0.0;         // largest sampled activation
  std::vector<double> max_sampled_at;
  double max_bound = 0.0;  // upper bound of the activation over the whole input box
  bool dead = false;       // proven never to reach the threshold (max_bound < threshold,
                           // or a search of its own where an input appears twice)
};

struct Overlap {
  RuleRef first, second;
  double degree = 0.0;                 // largest sampled min(activation first, activation second)
  std::vector<double> at;              // where
  std::vector<std::string> conflicts;  // e.g. "speed: HIGH vs NEGATIVE (1.9 apart)"
};

struct Subsumption {
  RuleRef rule;         // adds nothing under Maximum aggregation ...
  RuleRef by;           // ... because this rule has the same consequents and fires at least as strongly
  bool proven = false;  // from the antecedents' structure; otherwise held on every sample
};

struct TermRef {
  bool output = false;
  std::size_t variable = 0;
  std::size_t term = 0;
  std::string name;  // "variable.TERM"
};

// ---------------------------------------------------------------------------------------------
// Symmetry

// A mirror map: input i corresponds to input inputs[i].target with inputs[i].sign, and output
// o to outputs[o].target with its sign, e.g. course -> -course, proximityRgt <-> proximityLft,
// yawrate -> -yawrate; unlisted variables map to themselves.
struct MirrorMap {
  struct Entry {
    std::size_t target = 0;
    double sign = 1.0;
  };
  std::vector<Entry> inputs;
  std::vector<Entry> outputs;
};

// From (variable, image) pairs, the image being "[-]name" (the JSON rulebase's
// `properties.mirror` object). A one-way swap implies its reverse. Errors (unknown names,
// inputs mapped to outputs, not a permutation, ranges that do not mirror) go to `error`.
std::optional<MirrorMap> make_mirror_map(const EngineModel& model,
                                         const std::vector<std::pair<std::string, std::string>>& entries,
                                         std::string& error);
// From a command-line spec: comma-separated "a=[-]b", "a->[-]b" or "a<->b" items.
std::optional<MirrorMap> parse_mirror_spec(const EngineModel& model, std::string_view spec,
                                           std::string& error);

// Evaluates the rulebase's outputs at one input point (in model order), e.g. the compiled engine.
using OutputEvaluator = std::function<void(std::span<const double> inputs, std::span<double> outputs)>;

struct SymmetryResult {
  std::size_t output = 0;
  double asymmetry = 0.0;       // |out_target(mirror(x)) - sign * out(x)|
  double relative = 0.0;        // asymmetry / the output's range width
  std::vector<double> at;       // x
  double value = 0.0;           // out(x)
  double mirrored_value = 0.0;  // out_target(mirror(x))
};

struct SymmetryReport {
  // Structural part (needs only the map): a term's image is the term of the image variable
  // with the mirrored membership function; a rule's image maps every proposition and
  // consequent so. Rules whose image is not a rule of the rulebase, and terms without an image:
  std::vector<RuleRef> unmirrored_rules;
  std::vector<TermRef> unmirrored_terms;
  // Numeric part (needs an evaluator): the largest output asymmetry found, per output.
  std::size_t samples = 0;
  std::vector<SymmetryResult> outputs;
};

// The structural part alone.
SymmetryReport structural_symmetry(const EngineModel& model, const MirrorMap& mirror);

// ---------------------------------------------------------------------------------------------

struct CoverageReport {
  CoverageOptions options;
  Box box;
  std::vector<RuleRef> rules;
  ExactCoverage exact;
  std::size_t samples = 0;
  std::size_t samples_below = 0;
  double sampled_fraction = 0.0;
  std::vector<SampledPoint> worst;  // lowest strongest activation, spread out
  // Sampled points that contradict the exact part: below T inside a proven-covered box, or at
  // least T inside a proven-uncovered one (must be 0).
  std::size_t inconsistent_samples = 0;
  std::vector<RuleStatistics> rule_statistics;
  std::vector<Overlap> overlaps;  // contradictory consequents, degree > overlap_threshold
  std::vector<Subsumption> subsumed;
  std::vector<TermRef> unused_terms;
  std::optional<SymmetryReport> symmetry;  // when a mirror map was given
  // The analysis stopped before it was complete (time or memory limit): its figures cover what
  // was done (samples: the samples taken), and partial_reason says what stopped it.
  bool partial = false;
  std::string partial_reason;
  double exact_seconds = 0.0;     // wall-clock time of the exact part
  double sampled_seconds = 0.0;   // ... of the sampling (with per-rule statistics)
  double symmetry_seconds = 0.0;  // ... of the symmetry check

  // The findings that `--strict` turns into a failure: a gap (exact part not proven), dead
  // rules, contradictory overlaps, subsumed rules, unused terms, rules without a mirror image,
  // output asymmetries above tolerance.
  std::size_t findings() const;
};

// The centroid of a term's membership over [minimum, maximum] (midpoint rule, 1000 samples);
// NaN if the range is not finite or the term has no area.
double term_centroid(const Term& term, double minimum, double maximum);

// The whole analysis. The symmetry part runs when `mirror` is given, on `evaluator` or, when
// that is empty, on the compiled engine. Throws std::invalid_argument if the model has no
// active rule or an input without a finite range, CompileError if the engine rejects it.
CoverageReport analyze_coverage(const EngineModel& model, const CoverageOptions& options = {},
                                const MirrorMap* mirror = nullptr, const OutputEvaluator& evaluator = {});

// The quasi-random sequence the sampled part uses: `count` points of the unit cube [0, 1)^dims.
class QuasiRandom {
 public:
  QuasiRandom(std::size_t dims, std::uint64_t seed);
  // The next point, written to `unit` (size dims).
  void next(std::span<double> unit);

 private:
  std::vector<double> alpha_;
  std::vector<double> state_;
};

}  // namespace fuzzynav::fuzzy
