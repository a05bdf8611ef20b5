// SPDX-License-Identifier: GPL-3.0-or-later
// The optimiser drivers on small known problems: every method improves on its start within the
// budget, evaluates the start first, is deterministic for a seed, and refuses what it cannot do.
#include <catch2/catch.hpp>

#include <cmath>

#include "tune/optimiser.hpp"
#include "tune/parameters.hpp"

using namespace fuzzynav::tune;

namespace {

// A shifted, badly scaled ellipsoid with its minimum inside the box, away from the start.
double ellipsoid(const std::vector<double>& x) {
  double f = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double d = x[k] - (0.2 + 0.05 * static_cast<double>(k));
    f += (1.0 + 3.0 * static_cast<double>(k)) * d * d;
  }
  return f;
}

struct Recorded {
  std::vector<std::vector<double>> points;
  std::vector<double> values;
  OptimiserRun run;
  double best() const { return *std::min_element(values.begin(), values.end()); }
};

Recorded optimise(const std::string& method, std::size_t budget, std::uint64_t seed, std::size_t n = 6) {
  Recorded r;
  const std::vector<double> start(n, 0.7);
  OptimiserSettings s{method, budget, 0, seed, 1};
  s = resolve_settings(s, n);
  const BatchFitness fitness = [&](const std::vector<std::vector<double>>& points) {
    std::vector<std::vector<double>> f;
    for (const auto& p : points) {
      r.points.push_back(p);
      r.values.push_back(ellipsoid(p));
      f.push_back({r.values.back()});
    }
    return f;
  };
  r.run = run_optimiser(s, start, fitness, [] { return true; });
  return r;
}

}  // namespace

TEST_CASE("every single-objective method improves on the start within the budget", "[tune][optimiser]") {
  for (const char* method :
       {"cmaes", "xnes", "pso", "sade", "bobyqa", "nelder-mead", "cmaes+bobyqa", "sade+nelder-mead"}) {
    const Recorded r = optimise(method, 400, 1);
    INFO(method << ": best " << r.best() << " of " << r.values.size() << " evaluations, "
                << r.run.stop_reason);
    CHECK(r.points.front() == std::vector<double>(6, 0.7));  // the start is evaluation 0
    CHECK(r.values.size() <= 400);
    CHECK(r.run.evaluations == r.values.size());
    CHECK(r.best() < 0.5 * r.values.front());
    for (const auto& p : r.points)
      for (double x : p) {
        CHECK(x >= 0.0);
        CHECK(x <= 1.0);
      }
  }
  // The model-based local method gets close to the minimum (0 at the centre of the ellipsoid).
  CHECK(optimise("bobyqa", 300, 1).best() < 1e-6);
  CHECK(optimise("cmaes", 1500, 1).best() < 1e-4);
}

TEST_CASE("the same seed gives the same evaluations, another seed others", "[tune][optimiser]") {
  for (const char* method : {"cmaes", "pso", "sade", "xnes"}) {
    const Recorded a = optimise(method, 120, 7), b = optimise(method, 120, 7), c = optimise(method, 120, 8);
    INFO(method);
    CHECK(a.points == b.points);
    CHECK(a.points != c.points);
  }
  CHECK(optimise("bobyqa", 80, 1).points == optimise("bobyqa", 80, 2).points);  // deterministic, no seed
}

TEST_CASE("NSGA-II evaluates whole generations in one batch", "[tune][optimiser]") {
  std::vector<std::size_t> batches;
  const BatchFitness fitness = [&](const std::vector<std::vector<double>>& points) {
    batches.push_back(points.size());
    std::vector<std::vector<double>> f;
    for (const auto& p : points) f.push_back({p[0], (1 - p[0]) * (1 - p[0]) + p[1] * p[1]});
    return f;
  };
  OptimiserSettings s = resolve_settings({"", 200, 0, 3, 2}, 3);
  CHECK(s.method == "nsga2");
  CHECK(s.population == 20);
  const OptimiserRun run = run_optimiser(s, std::vector<double>(3, 0.5), fitness, [] { return true; });
  CHECK(run.evaluations == 200);
  CHECK(batches.size() == 10);
  for (std::size_t b : batches) CHECK(b == 20);
}

TEST_CASE("the hook stops a search (early stopping)", "[tune][optimiser]") {
  int calls = 0;
  std::size_t evaluations = 0;
  const BatchFitness fitness = [&](const std::vector<std::vector<double>>& points) {
    evaluations += points.size();
    std::vector<std::vector<double>> f;
    for (const auto& p : points) f.push_back({ellipsoid(p)});
    return f;
  };
  const OptimiserSettings s = resolve_settings({"cmaes", 1000, 10, 1, 1}, 4);
  const OptimiserRun run =
      run_optimiser(s, std::vector<double>(4, 0.5), fitness, [&] { return ++calls < 3; });
  CHECK(run.stop_reason == "stopped");
  CHECK(evaluations == 30);  // the initial population and two generations
}

TEST_CASE("settings the methods cannot take are usage errors", "[tune][optimiser]") {
  const auto usage = [](OptimiserSettings s, const std::string& text) {
    try {
      resolve_settings(s, 5);
      FAIL("no error for " << s.method);
    } catch (const TuneError& e) {
      CHECK(e.usage);
      CHECK_THAT(e.what(), Catch::Contains(text));
    }
  };
  usage({"cmaes", 0, 0, 1, 1}, "--budget must be at least 1");
  usage({"simplex", 100, 0, 1, 1}, "is not a method");
  usage({"nsga2", 100, 0, 1, 1}, "is for two or more objectives");
  usage({"cmaes", 100, 0, 1, 2}, "optimises one objective");
  usage({"cmaes", 100, 3, 1, 1}, "too small for cmaes");
  usage({"nsga2", 100, 10, 1, 2}, "multiple of 4");
  usage({"pso", 10, 16, 1, 1}, "smaller than pso's population");
  usage({"bobyqa+cmaes", 100, 0, 1, 1}, "a local refinement follows");
  usage({"nsga2+bobyqa", 100, 0, 1, 2}, "a local refinement follows");
  // A small budget shrinks the default population (at least 4 generations where possible).
  CHECK(resolve_settings({"nsga2", 60, 0, 1, 2}, 5).population == 12);
  CHECK(resolve_settings({"cmaes", 30, 0, 1, 1}, 5).population == 6);
}
