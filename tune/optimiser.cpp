// SPDX-License-Identifier: GPL-3.0-or-later
// The pagmo2 drivers (the only translation unit that includes pagmo's headers).
#include "tune/optimiser.hpp"

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "tune/parameters.hpp"

namespace fuzzynav::tune {

namespace {

constexpr std::string_view kSingle[] = {"cmaes", "xnes", "pso", "sade", "bobyqa", "nelder-mead"};
constexpr std::string_view kMulti[] = {"nsga2"};
constexpr std::string_view kLocal[] = {"bobyqa", "nelder-mead"};

bool is_local(std::string_view m) { return m == "bobyqa" || m == "nelder-mead"; }

std::size_t minimum_population(std::string_view m) {
  if (m == "cmaes" || m == "xnes") return 5;
  if (m == "sade") return 7;
  if (m == "nsga2") return 8;
  if (m == "pso") return 2;
  return 1;
}

std::string join(std::span<const std::string_view> names) {
  std::string text;
  for (std::string_view n : names) text += (text.empty() ? "" : ", ") + std::string(n);
  return text;
}

// A 32-bit seed for pagmo from --seed (splitmix64, so that nearby seeds differ in every bit).
unsigned pagmo_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<unsigned>((z ^ (z >> 31)) & 0xffffffffULL);
}

// pagmo's user-defined problem: the unit box, the caller's batch fitness.
struct UnitBoxProblem {
  const BatchFitness* function = nullptr;
  std::size_t dimension = 1;
  std::size_t objectives = 1;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return (*function)({x}).front(); }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& xs) const {
    std::vector<std::vector<double>> points;
    for (std::size_t i = 0; i + dimension <= xs.size(); i += dimension)
      points.emplace_back(xs.begin() + static_cast<long>(i), xs.begin() + static_cast<long>(i + dimension));
    pagmo::vector_double flat;
    for (const std::vector<double>& f : (*function)(points)) flat.insert(flat.end(), f.begin(), f.end());
    return flat;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dimension, 0.0), pagmo::vector_double(dimension, 1.0)};
  }
  pagmo::vector_double::size_type get_nobj() const { return objectives; }
  std::string get_name() const { return "fuzzynav rulebase tuning"; }
};

pagmo::algorithm make_algorithm(std::string_view m, std::size_t dimension, unsigned seed) {
  // The initial step: a perturbation of about 0.3 of the box in length, whatever the dimension
  // (each coordinate 0.3 / sqrt(n)): the search starts near the start, a designed rulebase.
  const double sigma0 = 0.3 / std::sqrt(static_cast<double>(std::max<std::size_t>(dimension, 1)));
  if (m == "cmaes")
    // One generation per evolve() call, memory kept between calls; no stop on a flat
    // population (closed-loop objectives have plateaus); bounds enforced.
    return pagmo::algorithm{pagmo::cmaes(1u, -1, -1, -1, -1, sigma0, 0.0, 1e-9, true, true, seed)};
  if (m == "xnes") return pagmo::algorithm{pagmo::xnes(1u, -1, -1, -1, sigma0, 0.0, 1e-9, true, true, seed)};
  if (m == "sade") return pagmo::algorithm{pagmo::sade(1u, 2u, 1u, 0.0, 0.0, true, seed)};
  if (m == "pso") {
    pagmo::pso_gen pso(1u, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, true, seed);
    pso.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
    return pagmo::algorithm{pso};
  }
  if (m == "nsga2") {
    pagmo::nsga2 nsga2(1u, 0.95, 10.0, 1.0 / static_cast<double>(std::max<std::size_t>(dimension, 1)), 50.0,
                       seed);
    nsga2.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
    return pagmo::algorithm{nsga2};
  }
  throw std::logic_error("unknown pagmo method");
}

}  // namespace

std::span<const std::string_view> single_objective_methods() { return kSingle; }
std::span<const std::string_view> multi_objective_methods() { return kMulti; }
std::span<const std::string_view> local_methods() { return kLocal; }

std::size_t default_population(std::string_view m, std::size_t dimension, std::size_t budget) {
  std::size_t p = 1;
  if (m == "cmaes" || m == "xnes")
    p = 4 + static_cast<std::size_t>(
                std::floor(3.0 * std::log(static_cast<double>(std::max<std::size_t>(dimension, 1)))));
  else if (m == "pso" || m == "sade")
    p = 16;
  else if (m == "nsga2")
    p = 20;
  else
    return 2 * dimension + 1;  // NLopt: BOBYQA's interpolation set; the hook's interval
  // At least 4 generations after the initial one where the budget allows it.
  p = std::min(p, std::max<std::size_t>(budget / 5, 1));
  if (m == "nsga2") p -= p % 4;
  return std::max(p, minimum_population(m));
}

OptimiserSettings resolve_settings(OptimiserSettings s, std::size_t dimension) {
  if (s.budget == 0) throw TuneError(true, "--budget must be at least 1 evaluation");
  if (s.method.empty()) s.method = s.objectives > 1 ? "nsga2" : "cmaes";
  const std::size_t plus = s.method.find('+');
  const std::string global = s.method.substr(0, plus);
  const std::string local = plus == std::string::npos ? "" : s.method.substr(plus + 1);
  const auto known = [](std::span<const std::string_view> list, std::string_view m) {
    return std::find(list.begin(), list.end(), m) != list.end();
  };
  const bool multi = known(kMulti, global);
  if (!multi && !known(kSingle, global))
    throw TuneError(true, "--method '" + s.method + "' is not a method; one objective: " + join(kSingle) +
                              " (or GLOBAL+bobyqa / GLOBAL+nelder-mead); several: " + join(kMulti));
  if (plus != std::string::npos && (!known(kLocal, local) || is_local(global) || multi))
    throw TuneError(true, "--method '" + s.method +
                              "': a local refinement follows a global single-objective method, e.g. "
                              "cmaes+bobyqa or pso+nelder-mead");
  if (multi && s.objectives < 2)
    throw TuneError(true,
                    "--method " + global + " is for two or more objectives; with one, use " + join(kSingle));
  if (!multi && s.objectives > 1)
    throw TuneError(true, "--method " + global + " optimises one objective; with " +
                              std::to_string(s.objectives) + ", use " + join(kMulti));
  const std::size_t global_budget = local.empty() ? s.budget : s.budget - s.budget / 5;
  if (s.population == 0) {
    s.population = default_population(global, dimension, global_budget);
  } else if (is_local(global)) {
    // NLopt has no population: --population is the interval of the validation checks.
  } else {
    if (s.population < minimum_population(global))
      throw TuneError(true, "--population " + std::to_string(s.population) + " is too small for " + global +
                                " (at least " + std::to_string(minimum_population(global)) + ")");
    if (global == "nsga2" && s.population % 4 != 0)
      throw TuneError(true,
                      "--population " + std::to_string(s.population) + ": NSGA-II needs a multiple of 4");
  }
  if (!is_local(global) && global_budget < s.population)
    throw TuneError(true, "--budget " + std::to_string(s.budget) + " is smaller than " + global +
                              "'s population of " + std::to_string(s.population) + " (" +
                              (local.empty() ? "" : "80 % of the budget goes to it; ") +
                              "raise --budget or lower --population)");
  return s;
}

OptimiserRun run_optimiser(const OptimiserSettings& s, std::span<const double> start,
                           const BatchFitness& fitness, const GenerationHook& hook) {
  const std::size_t n = start.size();
  OptimiserRun run;
  run.method = s.method;
  run.population = s.population;
  const std::size_t plus = s.method.find('+');
  const std::string global = s.method.substr(0, plus);
  const std::string local = plus == std::string::npos ? "" : s.method.substr(plus + 1);

  // Counting wrapper; remembers the best point for a local refinement (one objective).
  std::vector<double> best_x(start.begin(), start.end());
  double best_f = std::numeric_limits<double>::infinity();
  const BatchFitness counted = [&](const std::vector<std::vector<double>>& points) {
    std::vector<std::vector<double>> f = fitness(points);
    run.evaluations += points.size();
    if (s.objectives == 1)
      for (std::size_t i = 0; i < points.size(); ++i)
        if (f[i][0] < best_f) {
          best_f = f[i][0];
          best_x = points[i];
        }
    return f;
  };

  if (is_local(global)) {
    // The start first: NLopt's BOBYQA moves its first point off a bound (and the start often
    // lies on one), so the start's cost is measured here.
    counted({std::vector<double>(start.begin(), start.end())});
    bool stopped = s.budget <= 1 || !hook();
    if (!stopped) run_local_search(global, start, s.budget - 1, s.population, counted, hook, stopped);
    run.stop_reason = stopped ? "stopped" : run.evaluations >= s.budget ? "budget" : "converged";
    return run;
  }

  const std::size_t global_budget = local.empty() ? s.budget : s.budget - s.budget / 5;
  pagmo::problem problem{UnitBoxProblem{&counted, n, s.objectives}};
  pagmo::population population(problem, 0u, pagmo_seed(s.seed, 1));
  // The start, then points near it (normal, 0.3 / sqrt(n) per coordinate, clamped) and
  // points anywhere in the box, alternately (a seeded generator of our own: the same on every
  // run), evaluated as one batch. Near points let the population methods refine a designed
  // rulebase; uniform ones keep them exploring.
  std::vector<std::vector<double>> initial{std::vector<double>(start.begin(), start.end())};
  std::mt19937_64 random(s.seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0,
                                          0.3 / std::sqrt(static_cast<double>(std::max<std::size_t>(n, 1))));
  while (initial.size() < s.population) {
    std::vector<double> x(n);
    const bool near = initial.size() % 2 == 1;
    for (std::size_t k = 0; k < n; ++k)
      x[k] = near ? std::clamp(start[k] + normal(random), 0.0, 1.0) : uniform(random);
    initial.push_back(std::move(x));
  }
  const std::vector<std::vector<double>> initial_f = counted(initial);
  for (std::size_t i = 0; i < initial.size(); ++i) population.push_back(initial[i], initial_f[i]);

  pagmo::algorithm algorithm = make_algorithm(global, n, pagmo_seed(s.seed, 2));
  run.stop_reason = "budget";
  bool stop = !hook();
  while (!stop) {
    if (run.evaluations + s.population > global_budget) {
      if (run.evaluations < global_budget && local.empty())
        run.stop_reason = "budget (a generation would not fit)";
      break;
    }
    const std::size_t before = run.evaluations;
    population = algorithm.evolve(population);
    if (run.evaluations == before) {
      run.stop_reason = "converged";
      break;
    }
    ++run.generations;
    if (!hook()) {
      run.stop_reason = "stopped";
      stop = true;
    }
  }
  if (!local.empty() && !stop) {
    bool stopped = false;
    const std::size_t remaining = s.budget - run.evaluations;
    if (remaining > 0) {
      run_local_search(local, best_x, remaining, default_population(local, n, remaining), counted, hook,
                       stopped);
      run.stop_reason = stopped ? "stopped" : run.evaluations >= s.budget ? "budget" : "converged";
    }
  }
  return run;
}

}  // namespace fuzzynav::tune
