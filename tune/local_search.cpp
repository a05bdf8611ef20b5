// SPDX-License-Identifier: GPL-3.0-or-later
// The NLopt drivers: BOBYQA (Powell's derivative-free bound-constrained quadratic model) and
// Nelder-Mead, both deterministic, on the unit box.
#include <nlopt.hpp>

#include <algorithm>
#include <exception>
#include <limits>

#include "tune/optimiser.hpp"

namespace fuzzynav::tune {

namespace {

struct Callback {
  const BatchFitness* fitness = nullptr;
  const GenerationHook* hook = nullptr;
  nlopt::opt* optimiser = nullptr;
  std::size_t hook_every = 1;
  std::size_t budget = 0;
  std::size_t evaluations = 0;
  bool stopped = false;
  std::exception_ptr failure;
};

double objective(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto& c = *static_cast<Callback*>(data);
  if (c.failure || c.stopped || c.evaluations >= c.budget) {
    c.optimiser->force_stop();
    return std::numeric_limits<double>::max();
  }
  double f = std::numeric_limits<double>::max();
  try {
    f = (*c.fitness)({x}).front().front();
    ++c.evaluations;
    if (c.evaluations % c.hook_every == 0 && !(*c.hook)()) {
      c.stopped = true;
      c.optimiser->force_stop();
    }
  } catch (...) {
    c.failure = std::current_exception();
    c.optimiser->force_stop();
  }
  return f;
}

}  // namespace

std::size_t run_local_search(std::string_view method, std::span<const double> start, std::size_t budget,
                             std::size_t hook_every, const BatchFitness& fitness, const GenerationHook& hook,
                             bool& stopped) {
  const unsigned n = static_cast<unsigned>(start.size());
  nlopt::opt optimiser(method == "bobyqa" ? nlopt::LN_BOBYQA : nlopt::LN_NELDERMEAD, n);
  Callback callback;
  callback.fitness = &fitness;
  callback.hook = &hook;
  callback.optimiser = &optimiser;
  callback.hook_every = std::max<std::size_t>(hook_every, 1);
  callback.budget = budget;
  optimiser.set_lower_bounds(std::vector<double>(n, 0.0));
  optimiser.set_upper_bounds(std::vector<double>(n, 1.0));
  optimiser.set_min_objective(objective, &callback);
  optimiser.set_maxeval(static_cast<int>(std::min<std::size_t>(budget, 1u << 30)));
  optimiser.set_xtol_rel(1e-8);
  // A tenth of the box: the first steps stay near the start (or the global method's best).
  optimiser.set_initial_step(std::vector<double>(n, 0.1));
  std::vector<double> x(start.begin(), start.end());
  double best = 0.0;
  try {
    optimiser.optimize(x, best);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
    // Converged as far as doubles allow: what NLopt found is kept (it was evaluated).
  } catch (const std::exception&) {
    if (!callback.failure) throw;
  }
  if (callback.failure) std::rethrow_exception(callback.failure);
  stopped = callback.stopped;
  return callback.evaluations;
}

}  // namespace fuzzynav::tune
