// SPDX-License-Identifier: GPL-3.0-or-later
// The feature catalogue at work: what NavigatorState::step computes from an observation, the
// clamping to the rulebase's ranges, and the paper's arithmetic (the course as the adapter of
// issue 8 computed it).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "dsl/rulebase.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "nav/geometry.hpp"
#include "nav/navigator.hpp"
#include "nav/state.hpp"

using namespace fuzzynav;
using Catch::Detail::Approx;

namespace {

constexpr double kTight = 1e-12;  // pure trigonometry on exact inputs

// A rulebase that reads whatever the features give it: nine inputs of wide ranges.
const char* kProbe = R"(Engine: probe
InputVariable: bearing
  range: -1.000 1.000
  lock-range: true
  term: ANY Triangle -10 0 10
InputVariable: target
  range: -4.000 4.000
  term: ANY Triangle -10 0 10
InputVariable: gap
  range: 0.000 2.000
  term: ANY Triangle -10 0 10
InputVariable: far
  range: 0.000 100.000
  term: ANY Triangle -10 0 10
InputVariable: u
  range: -1.000 1.000
  term: ANY Triangle -10 0 10
InputVariable: v
  range: -5.000 5.000
  term: ANY Triangle -10 0 10
InputVariable: r
  range: -5.000 5.000
  term: ANY Triangle -10 0 10
InputVariable: last
  range: -5.000 5.000
  term: ANY Triangle -10 0 10
InputVariable: raw
  range: 0.000 1.000
  term: ANY Triangle -10 0 10
OutputVariable: go
  range: -1.000 1.000
  defuzzifier: Centroid 100
  aggregation: Maximum
  default: 0.000
  term: UP Triangle 0.4 0.5 0.6
OutputVariable: turn
  range: -1.000 1.000
  defuzzifier: Centroid 100
  aggregation: Maximum
  default: 0.000
  term: LEFT Triangle 0.1 0.2 0.3
RuleBlock:
  conjunction: Minimum
  implication: Minimum
  activation: General
  rule: if bearing is ANY and gap is ANY then go is UP and turn is LEFT
)";

const char* kProbeNavigator = R"({
  "name": "probe",
  "inputs": {
    "bearing": {"feature": "goal_bearing"},
    "target": {"feature": "target_bearing", "clamp": false},
    "gap": {"feature": "sector", "centre": 0.5, "cone_width": 0.2, "rays": 3, "range": 1.5, "nothing_seen": 2},
    "far": "goal_distance",
    "u": "forward_speed",
    "v": "lateral_speed",
    "r": "yaw_rate",
    "last": {"feature": "previous_output", "output": "turn"},
    "raw": {"feature": "target_distance", "clamp": false}
  },
  "outputs": {"speed": "go", "yaw_rate": "turn"}
})";

struct Probe {
  fuzzy::EngineModel model;
  nav::Navigator navigator;
  Probe() {
    dsl::LoadResult loaded = dsl::parse_rulebase(kProbe, dsl::Format::Fll, "probe.fll");
    INFO(dsl::format(loaded.diagnostics));
    REQUIRE(loaded.model);
    model = std::move(*loaded.model);
    nav::NavigatorLoad spec = nav::parse_navigator(kProbeNavigator, "probe.json");
    INFO(common::format(spec.diagnostics));
    REQUIRE(spec.ok());
    nav::NavigatorBind bound = nav::bind_navigator(*spec.spec, model, "probe.fll");
    INFO(common::format(bound.diagnostics));
    REQUIRE(bound.navigator);
    navigator = std::move(*bound.navigator);
  }
  std::unique_ptr<nav::NavigatorState> state(nav::RunContext context = {}) const {
    return std::make_unique<nav::NavigatorState>(navigator, fuzzy::make_evaluator("native", model), context);
  }
};

}  // namespace

TEST_CASE("angles wrap into the half-open interval from -pi (excluded) to pi (included)", "[features]") {
  CHECK(nav::wrap_angle(0.5) == Approx(0.5).margin(kTight));
  CHECK(nav::wrap_angle(std::numbers::pi) == Approx(std::numbers::pi).margin(kTight));
  CHECK(nav::wrap_angle(-std::numbers::pi) == Approx(std::numbers::pi).margin(kTight));
  CHECK(nav::wrap_angle(3 * std::numbers::pi / 2) == Approx(-std::numbers::pi / 2).margin(kTight));
  CHECK(nav::wrap_angle(-7.0) == Approx(-7.0 + 2 * std::numbers::pi).margin(kTight));
}

TEST_CASE("a bearing is the point's azimuth relative to the heading, positive to the left", "[features]") {
  CHECK(nav::bearing_to({0, 0, 0}, {5, 0}) == Approx(0.0).margin(kTight));
  CHECK(nav::bearing_to({0, 0, 0}, {5, 5}) == Approx(std::numbers::pi / 4).margin(kTight));
  CHECK(nav::bearing_to({0, 0, 0}, {5, -5}) == Approx(-std::numbers::pi / 4).margin(kTight));
  CHECK(nav::bearing_to({1, 1, std::numbers::pi / 2}, {0, 1}) == Approx(std::numbers::pi / 2).margin(kTight));
  // Heading 3 rad, point in direction -3 rad: -6 rad, wrapped to 2 pi - 6.
  CHECK(nav::bearing_to({0, 0, 3.0}, {std::cos(-3.0), std::sin(-3.0)}) ==
        Approx(2 * std::numbers::pi - 6.0).margin(1e-9));
  CHECK(nav::bearing_to({2, 2, 1.0}, {2, 2}) == 0.0);
}

TEST_CASE("a sector left out of a navigator takes the scenario's sensors", "[features]") {
  const nav::SectorGeometry defaults{0.0, 0.5, 7, 2.0, 3.0};
  nav::SectorSpec spec;
  spec.centre = 1.0;
  spec.rays = 3;
  const nav::SectorGeometry g = nav::resolve(spec, defaults);
  CHECK(g.centre == 1.0);
  CHECK(g.cone_width == 0.5);
  CHECK(g.rays == 3);
  CHECK(g.range == 2.0);
  CHECK(g.nothing_seen == 3.0);
}

TEST_CASE("every feature computes what the catalogue says, clamped to its input's range", "[features]") {
  const Probe probe;
  nav::RunContext context;
  context.target = {-3.0, 4.0};
  auto state = probe.state(context);
  REQUIRE(state->sectors().size() == 1);
  CHECK(state->sectors()[0].rays == 3);
  CHECK(state->sectors()[0].range == 1.5);

  const double sectors[] = {0.7};
  nav::Observation o;
  o.pose = {0.0, 0.0, 0.0};
  o.forward_speed = 2.5;  // beyond u's range [-1, 1]
  o.lateral_speed = 0.25;
  o.yaw_rate = -0.5;
  o.sectors = sectors;
  const nav::Command first = state->step(o);
  const auto in = state->inputs();               // model order: bearing target gap far u v r last raw
  const double bearing = std::atan2(4.0, -3.0);  // 2.21 rad
  CHECK(state->features()[0] == Approx(bearing).margin(kTight));
  CHECK(in[0] == 1.0);  // clamped to bearing's range [-1, 1]
  CHECK(state->features()[1] == Approx(bearing).margin(kTight));
  CHECK(in[1] == state->features()[1]);  // clamp: false
  CHECK(in[2] == 0.7);
  CHECK(in[3] == Approx(5.0).margin(kTight));
  CHECK(in[4] == 1.0);  // 2.5 clamped
  CHECK(in[5] == 0.25);
  CHECK(in[6] == -0.5);
  CHECK(in[7] == 0.0);                                // no previous step
  CHECK(in[8] == Approx(5.0).margin(kTight));         // clamp: false, beyond [0, 1]
  CHECK(first.speed == Approx(0.5).margin(1e-9));     // the centroid of UP
  CHECK(first.yaw_rate == Approx(0.2).margin(1e-9));  // of LEFT
  CHECK(state->goal() == context.target);
  CHECK(state->mode() == nav::NavMode::Track);

  state->step(o);
  CHECK(state->inputs()[7] == Approx(first.yaw_rate).margin(kTight));  // the previous turn command
}
