// SPDX-License-Identifier: GPL-3.0-or-later
// The optimisers of `fuzzynav tune --method NAME` (docs/tuning.md), from libraries:
//   pagmo2 (libpagmo-dev): cmaes (default with one objective), xnes, pso (pagmo's generational
//   pso_gen, which evaluates a whole swarm in one batch), sade, and nsga2 (default with two or
//   more objectives, batch-evaluated through pagmo's member_bfe);
//   NLopt (libnlopt-cxx-dev): bobyqa and nelder-mead, on their own from the start or as a local
//   refinement after a global one: "cmaes+bobyqa" gives the global method 80 % of the budget
//   and refines its best point with the rest.
// pagmo and NLopt stay inside optimiser.cpp and local_search.cpp; this header is light.
//
// Every method searches the unit box [0, 1]^n (ParameterSpace's coordinates) and minimises.
// Evaluations go through `BatchFitness` in batches (a generation, or one point at a time where
// the method is sequential), so the caller can record, resume and parallelise them. The same
// seed and inputs give the same sequence of evaluations, whatever the caller's thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fuzzynav::tune {

// "cmaes", "xnes", "pso", "sade", "bobyqa", "nelder-mead" (one objective), "nsga2" (several).
std::span<const std::string_view> single_objective_methods();
std::span<const std::string_view> multi_objective_methods();
std::span<const std::string_view> local_methods();  // "bobyqa", "nelder-mead"

struct OptimiserSettings {
  std::string method;          // a name above, or GLOBAL+LOCAL; empty: cmaes / nsga2
  std::size_t budget = 0;      // objective evaluations, at most
  std::size_t population = 0;  // 0: the method's default (see default_population)
  std::uint64_t seed = 1;
  std::size_t objectives = 1;
};

// The method, filled in (the default for the objective count), and checked against the
// dimension: TuneError(usage) for an unknown method, a multi-objective method with one
// objective or the reverse, a population the method cannot take (CMA-ES and xNES need 5,
// SADE 7, NSGA-II a multiple of 4 of at least 8), a budget smaller than the population.
OptimiserSettings resolve_settings(OptimiserSettings settings, std::size_t dimension);

// The population a method uses by default for n coordinates: CMA-ES's and xNES's
// 4 + floor(3 ln n) (at least 5), 16 for PSO and SADE, 20 for NSGA-II; smaller where the
// budget would allow fewer than 4 generations (never below the method's minimum).
std::size_t default_population(std::string_view method, std::size_t dimension, std::size_t budget);

// Unit-box points -> objective vectors to minimise (finite: map NaN to a large value first).
using BatchFitness =
    std::function<std::vector<std::vector<double>>(const std::vector<std::vector<double>>& points)>;
// Called after each generation (pagmo) or each `population` evaluations (NLopt); false stops.
using GenerationHook = std::function<bool()>;

struct OptimiserRun {
  std::string method;  // as resolved
  std::size_t population = 0;
  std::size_t generations = 0;  // evolved after the initial population
  std::size_t evaluations = 0;
  // "budget" (spent), "converged" (the method's own tolerance), "stopped" (the hook: early
  // stopping on validation), "budget (a generation would not fit)".
  std::string stop_reason;
};

// Runs `settings` (resolved) from `start` (in the unit box; the first evaluated point).
OptimiserRun run_optimiser(const OptimiserSettings& settings, std::span<const double> start,
                           const BatchFitness& fitness, const GenerationHook& hook);

// The NLopt part (local_search.cpp): `method` "bobyqa" or "nelder-mead" from `start`, at most
// `budget` evaluations, one objective. Returns the evaluations made; `stopped` is set when the
// hook stopped it.
std::size_t run_local_search(std::string_view method, std::span<const double> start, std::size_t budget,
                             std::size_t hook_every, const BatchFitness& fitness, const GenerationHook& hook,
                             bool& stopped);

}  // namespace fuzzynav::tune
