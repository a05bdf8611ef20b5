// SPDX-License-Identifier: GPL-3.0-or-later
// The parameter model and the search space: names, bounds, globs, the constraints every decoded
// candidate keeps (a property test over random rulebases and random points) and the mirror ties.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "../fuzzy_engine/random_model.hpp"
#include "common.hpp"
#include "fuzzy_engine/coverage.hpp"
#include "fuzzy_engine/engine.hpp"
#include "dsl/mirror.hpp"
#include "tune/mirror.hpp"
#include "tune/parameters.hpp"

using namespace fuzzynav;
using tune::ParameterSpace;
using tune::SpaceOptions;
using tune::TuneError;

namespace {

const fuzzy::EngineModel& paper() {
  static const fuzzy::EngineModel model = test::load_model("rulebases/rodic_mester.fll");
  return model;
}

std::vector<std::string> free_names(const ParameterSpace& space) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < space.parameters().size(); ++i)
    if (space.is_free(i)) names.push_back(space.parameters()[i].name);
  return names;
}

std::vector<double> random_unit(std::mt19937_64& random, std::size_t n) {
  std::vector<double> u(n);
  // Mostly inside the box, some outside (decode clamps), a few exactly on its faces.
  for (double& x : u) {
    const int kind = std::uniform_int_distribution<int>(0, 9)(random);
    x = kind == 0   ? -0.5
        : kind == 1 ? 1.5
        : kind == 2 ? 0.0
                    : std::uniform_real_distribution<double>(0, 1)(random);
  }
  return u;
}

// The position a term is ordered by (as ParameterSpace orders them): the start's order of the
// Gaussian means of the paper's navigator.
std::vector<double> gaussian_means(const fuzzy::EngineModel& m, std::size_t output) {
  std::vector<double> means;
  for (const fuzzy::Term& t : m.outputs[output].terms)
    means.push_back(std::get<fuzzy::Gaussian>(t.shape).mean);
  return means;
}

}  // namespace

TEST_CASE("parameters are named VARIABLE.TERM.PARAMETER in fuzzylite's snake_case, then rule.N.weight",
          "[tune][parameters]") {
  const std::vector<tune::Parameter> p = tune::list_parameters(paper());
  // 19 terms: 18 Gaussians (mean, sd, height) and one GaussianProduct (4 + height); 13 rules.
  CHECK(p.size() == 18 * 3 + 5 + 13);
  CHECK(p.front().name == "course.RIGHT.mean");
  CHECK(p[1].name == "course.RIGHT.standard_deviation");
  CHECK(p[2].name == "course.RIGHT.height");
  const auto has = [&](const std::string& name) {
    return std::any_of(p.begin(), p.end(), [&](const tune::Parameter& x) { return x.name == name; });
  };
  CHECK(has("proximityFwd.NEAR.standard_deviation"));
  CHECK(has("motion.FORWARD.mean_b"));
  CHECK(has("motion.FORWARD.standard_deviation_a"));
  CHECK(has("speed.HIGH.mean"));
  CHECK(p.back().name == "rule.13.weight");
  CHECK(tune::parameter_listing(std::span(p).first(1)) == "course.RIGHT.mean -1.57 -1.57 0\n");
}

TEST_CASE("default bounds: inside the range, within --bounds of the range width, positive widths",
          "[tune][parameters]") {
  for (double fraction : {0.5, 0.1, 2.0}) {
    for (const tune::Parameter& p : tune::list_parameters(paper(), fraction)) {
      INFO(p.name << " " << p.value << " [" << p.lower << ", " << p.upper << "] fraction " << fraction);
      CHECK(p.lower <= p.value);
      CHECK(p.value <= p.upper);
      if (p.kind == tune::ParameterKind::Location) {
        const bool input = p.site.owner == tune::ParameterSite::Owner::Input;
        const auto& range = input ? std::pair{paper().inputs[p.site.variable].minimum,
                                              paper().inputs[p.site.variable].maximum}
                                  : std::pair{paper().outputs[p.site.variable].minimum,
                                              paper().outputs[p.site.variable].maximum};
        CHECK(p.lower >= range.first);
        CHECK(p.upper <= range.second);
        // 1e-12: the bounds are v -+ fraction * width, computed in doubles.
        CHECK(p.upper - p.value <= fraction * (range.second - range.first) + 1e-12);
      }
      if (p.kind == tune::ParameterKind::Width) CHECK(p.lower > 0);
      if (p.kind == tune::ParameterKind::Membership || p.kind == tune::ParameterKind::Weight) {
        CHECK(p.lower >= 0);
        CHECK(p.upper <= 1);
      }
    }
  }
}

TEST_CASE("free and fix globs (--free, --fix): the default frees every MF parameter, not heights or weights",
          "[tune][parameters]") {
  const ParameterSpace all(paper(), {});
  for (const std::string& name : free_names(all)) {
    CHECK(name.find(".height") == std::string::npos);
    CHECK(name.rfind("rule.", 0) != 0);
  }
  CHECK(all.free_count() == 18 * 2 + 4);

  const ParameterSpace speed(paper(), {0.5, {"speed.*"}, {"*.height"}, false});
  CHECK(speed.free_count() == 10);
  for (const std::string& name : free_names(speed)) CHECK(name.rfind("speed.", 0) == 0);

  const ParameterSpace near(paper(), {0.5, {"*.NEAR.*"}, {"*.height", "proximityBck.*"}, false});
  CHECK(free_names(near) ==
        std::vector<std::string>{"proximityFwd.NEAR.mean", "proximityFwd.NEAR.standard_deviation",
                                 "proximityRgt.NEAR.mean", "proximityRgt.NEAR.standard_deviation",
                                 "proximityLft.NEAR.mean", "proximityLft.NEAR.standard_deviation"});
  const ParameterSpace weights(paper(), {0.5, {"rule.*"}, {}, false});
  CHECK(weights.free_count() == 13);
}

TEST_CASE("bad specs: a glob that matches nothing, nothing left to tune, a bad fraction",
          "[tune][parameters]") {
  try {
    ParameterSpace(paper(), {0.5, {"sped.*"}, {}, false});
    FAIL("no error");
  } catch (const TuneError& e) {
    CHECK_FALSE(e.usage);  // does not fit the rulebase: invalid input (exit 1)
    CHECK_THAT(e.what(), Catch::Contains("--free 'sped.*' matches no parameter") &&
                             Catch::Contains("did you mean 'speed.*'?"));
  }
  try {
    ParameterSpace(paper(), {0.5, {"speed.*"}, {"speed.*"}, false});
    FAIL("no error");
  } catch (const TuneError& e) {
    CHECK_FALSE(e.usage);
    CHECK_THAT(e.what(), Catch::Contains("nothing to tune"));
  }
  try {
    ParameterSpace(paper(), {0.0, {}, {}, false});
    FAIL("no error");
  } catch (const TuneError& e) {
    CHECK(e.usage);  // the command line's own mistake: exit 2
  }
  CHECK_THROWS_AS(ParameterSpace(paper(), {0.5, {""}, {}, false}), TuneError);
  CHECK_THROWS_WITH(ParameterSpace(paper(), {0.5, {}, {}, true}),
                    Catch::Contains("--mirror needs a mirror map"));
}

TEST_CASE("decode is the identity on the start, and encode inverts it", "[tune][parameters]") {
  const ParameterSpace space(paper(), {});
  const std::vector<double> values = space.decode(space.start_unit());
  CHECK(values == space.start_values());  // exactly: the start is evaluation 0
  CHECK_FALSE(space.violation(values));
  const std::vector<double> unit = space.encode(values);
  for (std::size_t k = 0; k < unit.size(); ++k) CHECK(unit[k] == Approx(space.start_unit()[k]).margin(1e-12));
}

TEST_CASE("property: every decoded candidate keeps every constraint and compiles",
          "[tune][parameters][property]") {
  std::mt19937_64 random(20240601);
  std::size_t spaces = 0, candidates = 0;
  // The paper's navigator with every parameter free (weights and heights too), then random rulebases.
  std::vector<fuzzy::EngineModel> models{paper()};
  test::Rng rng(7);
  for (int k = 0; k < 60; ++k) models.push_back(test::random_engine(rng));
  for (const fuzzy::EngineModel& model : models) {
    std::optional<ParameterSpace> space;
    try {
      space.emplace(model, SpaceOptions{0.5, {"*"}, {}, false});
    } catch (const TuneError& e) {
      continue;  // a random model with nothing tunable (every range infinite, ...)
    }
    ++spaces;
    for (int c = 0; c < 200; ++c) {
      const std::vector<double> values = space->decode(random_unit(random, space->dimension()));
      const std::optional<std::string> violation = space->violation(values);
      INFO("model " << model.name << ": " << violation.value_or(""));
      REQUIRE_FALSE(violation);
      const fuzzy::EngineModel candidate = space->model_for(values);
      REQUIRE_NOTHROW(fuzzy::compile(candidate));
      ++candidates;
    }
  }
  CHECK(spaces >= 40);
  // The paper's terms keep their order along each output.
  const ParameterSpace space(paper(), {0.5, {"speed.*", "yawrate.*"}, {}, false});
  for (int c = 0; c < 500; ++c) {
    const fuzzy::EngineModel m = space.model_for(space.decode(random_unit(random, space.dimension())));
    for (std::size_t o = 0; o < 2; ++o) {
      const std::vector<double> means = gaussian_means(m, o);
      CHECK(std::is_sorted(means.begin(), means.end()));
    }
    for (const fuzzy::OutputVariable& v : m.outputs)
      for (const fuzzy::Term& t : v.terms) {
        const auto& g = std::get<fuzzy::Gaussian>(t.shape);
        CHECK(g.standard_deviation > 0);
        CHECK(g.mean >= v.minimum);
        CHECK(g.mean <= v.maximum);
      }
  }
  CHECK(candidates > 8000);
}

TEST_CASE("a triangle keeps a <= b <= c and the terms of a variable keep their order", "[tune][parameters]") {
  fuzzy::EngineModel m = test::load_model("tests/tune/data/mirror_shapes.json");
  const ParameterSpace space(m, {0.5, {"x.*"}, {"*.height"}, false});
  std::mt19937_64 random(3);
  for (int c = 0; c < 2000; ++c) {
    const fuzzy::EngineModel t = space.model_for(space.decode(random_unit(random, space.dimension())));
    const auto& x = t.inputs[0].terms;
    const auto& left = std::get<fuzzy::Triangle>(x[1].shape);
    const auto& centre = std::get<fuzzy::Trapezoid>(x[2].shape);
    const auto& right = std::get<fuzzy::Triangle>(x[3].shape);
    REQUIRE(left.vertex_a <= left.vertex_b);
    REQUIRE(left.vertex_b <= left.vertex_c);
    REQUIRE(centre.vertex_a <= centre.vertex_b);
    REQUIRE(centre.vertex_b <= centre.vertex_c);
    REQUIRE(centre.vertex_c <= centre.vertex_d);
    // Peaks in the start's order: LEFT's peak, CENTRE's core, RIGHT's peak.
    REQUIRE(left.vertex_b <= centre.vertex_b);
    REQUIRE(centre.vertex_c <= right.vertex_b);
    const auto& sshape = std::get<fuzzy::SShape>(x[4].shape);
    REQUIRE(sshape.start <= sshape.end);
  }
}

TEST_CASE("mirror ties keep the rulebase symmetric: coverage's symmetry check passes on every candidate",
          "[tune][parameters][mirror]") {
  const fuzzy::EngineModel start = test::load_model("tests/tune/data/mirror_shapes.json");
  std::string error;
  const std::optional<fuzzy::MirrorMap> mirror = dsl::declared_mirror(start, error);
  REQUIRE(mirror);
  const ParameterSpace space(start, {0.5, {"*"}, {}, true});
  CHECK(space.mirrored());
  CHECK(space.mirror_description() == "x -> -x, l <-> r, u -> -u");
  // Tied pairs share a coordinate: fewer coordinates than free parameters.
  CHECK(space.dimension() < space.free_count());
  std::mt19937_64 random(11);
  fuzzy::CoverageOptions options;
  options.samples = 2000;
  options.symmetry_samples = 4000;
  options.box_budget = 2000;
  for (int c = 0; c < 40; ++c) {
    const std::vector<double> values = space.decode(random_unit(random, space.dimension()));
    INFO(space.violation(values).value_or(""));
    REQUIRE_FALSE(space.violation(values));
    const fuzzy::EngineModel m = space.model_for(values);
    const fuzzy::SymmetryReport structure = fuzzy::structural_symmetry(m, *mirror);
    CHECK(structure.unmirrored_terms.empty());
    CHECK(structure.unmirrored_rules.empty());
    const fuzzy::CoverageReport report = fuzzy::analyze_coverage(m, options, &*mirror);
    REQUIRE(report.symmetry);
    for (const fuzzy::SymmetryResult& s : report.symmetry->outputs)
      CHECK(s.relative <= options.symmetry_tolerance);
  }
  // Without the ties the same random points break the symmetry (the check can fail).
  const ParameterSpace untied(start, {0.5, {"*"}, {}, false});
  bool broken = false;
  for (int c = 0; c < 5 && !broken; ++c) {
    const fuzzy::EngineModel m = untied.model_for(untied.decode(random_unit(random, untied.dimension())));
    const fuzzy::SymmetryReport structure = fuzzy::structural_symmetry(m, *mirror);
    broken = !structure.unmirrored_terms.empty();
  }
  CHECK(broken);
}

TEST_CASE("mirror ties on the paper's navigator: the asymmetric rules 9 and 10 are a warning",
          "[tune][mirror]") {
  const fuzzy::EngineModel json = test::load_model("rulebases/rodic_mester.json");
  const ParameterSpace space(json, {0.5, {}, {}, true});
  REQUIRE(space.warnings().size() == 1);
  CHECK_THAT(space.warnings()[0], Catch::Contains("rules 1/9, 1/10 have no mirror image"));
  const auto index = [&](const std::string& name) {
    for (std::size_t i = 0; i < space.parameters().size(); ++i)
      if (space.parameters()[i].name == name) return i;
    FAIL("no parameter " << name);
    return std::size_t{0};
  };
  std::mt19937_64 random(5);
  for (int c = 0; c < 100; ++c) {
    const std::vector<double> v = space.decode(random_unit(random, space.dimension()));
    CHECK(v[index("course.LEFT.mean")] == -v[index("course.RIGHT.mean")]);
    CHECK(v[index("course.LEFT.standard_deviation")] == v[index("course.RIGHT.standard_deviation")]);
    CHECK(v[index("course.STRAIGHT.mean")] == 0.0);  // its own negative: pinned
    CHECK(v[index("proximityLft.NEAR.standard_deviation")] ==
          v[index("proximityRgt.NEAR.standard_deviation")]);
    CHECK(v[index("yawrate.TURNLEFT.mean")] == -v[index("yawrate.TURNRIGHT.mean")]);
  }
  CHECK_FALSE(space.is_free(index("course.STRAIGHT.mean")));
}
