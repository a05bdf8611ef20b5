// SPDX-License-Identifier: GPL-3.0-or-later
// The tunable parameters of a rulebase (`fuzzynav tune --list-parameters`, docs/tuning.md) and
// the search space over them: which ones are free (--free / --fix globs), their bounds
// (--bounds), the constraints every candidate keeps, and the mirror ties (--mirror).
//
// Names are VARIABLE.TERM.PARAMETER with fuzzylite's parameter names in snake_case (the field
// names of fuzzy_engine/model.hpp: `speed.HIGH.mean`, `proximityFwd.NEAR.standard_deviation`,
// `x.A.vertex_b`, `x.A.height`; Discrete `x_1, y_1, ...`; Linear `coefficient_1, ...,
// constant`) and `rule.N.weight` (N counts the rules of every block from 1, in file order).
//
// Constraints by construction: the optimisers search a unit box, one coordinate per free
// parameter (or per mirror pair), and `ParameterSpace::decode` turns any point of R^n into
// parameter values that satisfy every constraint:
//   - each parameter inside its bounds (inside its variable's range for locations, positive for
//     widths, the sign kept for slopes, [0, 1] for heights and weights);
//   - each term's own parameter order as the start has it (a triangle's a <= b <= c, a ramp's
//     direction, a Discrete term's abscissae), each step at least kMinExtent of the range (or
//     the start's step, if smaller): no term collapses to a point;
//   - the terms of a variable in the order of their positions (a Gaussian's mean, a triangle's
//     peak, a trapezoid's core ends ...) as the start has them, as far apart (kMinExtent);
//   - with a mirror map, the mirror image of every parameter equal to the mirrored parameter
//     (course.LEFT.mean == -course.RIGHT.mean), so coverage's symmetry check passes.
// decode is: coordinates -> values (mirror ties share a coordinate) -> clamp into the bounds
// (propagated along the order constraints, so that they are consistent) -> one forward pass
// over the order constraints in topological order (x_j = max(x_j, x_i + gap) for every
// x_i + gap <= x_j)
// -> with a mirror, the average of the point and its mirror image (the constraint set is
// convex and mirror-invariant, so the average is feasible and symmetric) -> rounding to 6
// significant decimals of the variable's range (monotone and odd, so order and symmetry stay)
// -> the bounds again. It is the identity on the start and continuous everywhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fuzzy_engine/model.hpp"

namespace fuzzynav::tune {

// What is wrong with a tuning request. `usage` errors are the command line's own (exit status
// 2: a malformed glob, a bounds fraction out of range); the others do not fit the rulebase or
// the data (exit status 1: a glob that matches no parameter, nothing left to tune, --mirror
// without a mirror map or on an asymmetric rulebase).
// The smallest extent a search gives a term: a width (standard deviation, ...) or a step of a
// term's own order (a triangle's b - a, ...) is at least this fraction of the variable's range
// width, unless the start's is smaller (then the start's). Narrower terms are all but invisible
// to the coverage and symmetry checks, which sample the range.
inline constexpr double kMinExtent = 0.01;

struct TuneError : std::runtime_error {
  TuneError(bool usage_error, const std::string& message) : std::runtime_error(message), usage(usage_error) {}
  bool usage;
};

enum class ParameterKind : std::uint8_t {
  Location,     // a position on the variable's axis: inside its range
  Width,        // a standard deviation or width: positive
  Slope,        // a sigmoid's or bell's slope: keeps its sign, scaled by (1 +- fraction)
  Membership,   // a height or a Discrete ordinate: inside [0, 1]
  Coefficient,  // a Linear coefficient: +- fraction x max(|value|, 1)
  Weight,       // a rule weight: inside [0, 1]
};
std::string_view name_of(ParameterKind kind);

// Where a parameter lives in a model.
struct ParameterSite {
  enum class Owner : std::uint8_t { Input, Output, Rule };
  Owner owner = Owner::Input;
  std::size_t variable = 0;  // Input/Output: the variable's index; Rule: the rule block's index
  std::size_t term = 0;      // Input/Output: the term's index; Rule: the rule's index in its block
  std::size_t slot = 0;      // the index in the term's parameter list (height last)
};

struct Parameter {
  std::string name;
  double value = 0.0;  // in the model
  // The search bounds: within `fraction` of the range width around the value (see ParameterKind)
  // and inside the range. Equal for a parameter that cannot move (not finite, a zero slope ...).
  double lower = 0.0;
  double upper = 0.0;
  ParameterKind kind = ParameterKind::Location;
  ParameterSite site;
  // The variable's range width (1 for weights; NaN when the range is not finite): the scale of
  // the bounds, of the rounding and of the mirror-image tolerance.
  double scale = 1.0;
  // Heights and rule weights are listed but only free when a --free glob names them; every
  // other parameter is an MF parameter, free by default.
  bool mf_parameter = true;
};

// Every parameter of the model: inputs then outputs, each variable's terms in order, each
// term's parameters in fuzzylite's order then its height (types with one); then the rule
// weights. `bounds_fraction` is --bounds (> 0).
std::vector<Parameter> list_parameters(const fuzzy::EngineModel& model, double bounds_fraction = 0.5);

// The `--list-parameters` text: one line per parameter, NAME VALUE LOWER UPPER.
std::string parameter_listing(std::span<const Parameter> parameters);

// Reads / writes one parameter of a model (its site must exist in that model).
double read_parameter(const fuzzy::EngineModel& model, const ParameterSite& site);
void write_parameter(fuzzy::EngineModel& model, const ParameterSite& site, double value);

// Whether `name` matches the glob `pattern` (fnmatch: `*`, `?`, `[...]`; `*` also matches dots).
bool glob_matches(std::string_view pattern, std::string_view name);

struct SpaceOptions {
  double bounds_fraction = 0.5;
  std::vector<std::string> free;  // globs; empty: every MF parameter (not heights, not weights)
  std::vector<std::string> fix;   // globs applied after `free`
  bool mirror = false;            // tie mirrored parameters through properties.mirror
};

class ParameterSpace {
 public:
  // Throws TuneError (see there).
  ParameterSpace(const fuzzy::EngineModel& model, const SpaceOptions& options);

  const fuzzy::EngineModel& base() const { return base_; }
  // Every parameter of list_parameters, with the bounds the search uses (the --bounds ones,
  // made consistent with the order constraints and the mirror).
  const std::vector<Parameter>& parameters() const { return parameters_; }
  bool is_free(std::size_t parameter) const { return free_[parameter]; }
  std::size_t free_count() const;
  // The search's coordinates: one per free parameter, or one per mirror pair.
  std::size_t dimension() const { return groups_.size(); }
  // The name of coordinate k (its first parameter's).
  const std::string& coordinate_name(std::size_t k) const;
  // The start (the rulebase as given) in the unit box.
  const std::vector<double>& start_unit() const { return start_unit_; }
  // The start's parameter values.
  const std::vector<double>& start_values() const { return start_values_; }
  // Whether a mirror map ties parameters.
  bool mirrored() const { return !mirror_.empty(); }
  // The mirror map's description, e.g. "course -> -course, proximityRgt <-> proximityLft".
  const std::string& mirror_description() const { return mirror_text_; }
  // What the user should know about the space (e.g. rules without a mirror image).
  const std::vector<std::string>& warnings() const { return warnings_; }
  // The order constraints: value[lower] + gap <= value[upper].
  struct OrderConstraint {
    std::size_t lower, upper;
    double gap;
  };
  const std::vector<OrderConstraint>& order_constraints() const { return edges_; }

  // Any point (coordinates outside [0, 1] are clamped) -> one value per parameter, feasible.
  void decode(std::span<const double> unit, std::span<double> values) const;
  std::vector<double> decode(std::span<const double> unit) const;
  // The coordinates of feasible values (the inverse of decode on its image, up to rounding).
  std::vector<double> encode(std::span<const double> values) const;
  // The base model with `values` written into it.
  fuzzy::EngineModel model_for(std::span<const double> values) const;
  void apply(std::span<const double> values, fuzzy::EngineModel& model) const;

  // The first constraint `values` violates, or nullopt (for tests and checks).
  std::optional<std::string> violation(std::span<const double> values) const;

 private:
  struct Member {
    std::size_t parameter;
    double sign;  // value = sign * the group's representative value
  };
  struct Group {
    std::vector<Member> members;  // members[0] is the representative (sign 1)
    double lower, upper;          // of the representative
    double start;                 // the representative's start value
  };
  fuzzy::EngineModel base_;
  std::vector<Parameter> parameters_;
  std::vector<bool> free_;
  std::vector<Group> groups_;
  std::vector<double> start_unit_;
  std::vector<double> start_values_;
  std::vector<double> rounding_scale_;  // 10^decimals per parameter; 0: not rounded
  std::vector<OrderConstraint> edges_;
  // The forward pass: parameters in topological order, each with its predecessors.
  std::vector<std::size_t> order_;
  std::vector<std::size_t> predecessor_start_;                // CSR over order_ positions
  std::vector<std::pair<std::size_t, double>> predecessors_;  // (parameter, gap)
  // Mirror image of each parameter (index, sign); empty without a mirror.
  std::vector<std::pair<std::size_t, double>> mirror_;
  std::string mirror_text_;
  std::vector<std::string> warnings_;
};

}  // namespace fuzzynav::tune
