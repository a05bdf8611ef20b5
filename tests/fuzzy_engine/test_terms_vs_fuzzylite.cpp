// SPDX-License-Identifier: GPL-3.0-or-later
// Every term type against fuzzylite's own membership functions, at random parameters and at
// the points where the branches of the definitions meet.
#include <catch2/catch.hpp>
#include <fl/Headers.h>

#include <cmath>
#include <sstream>

#include "fuzzy_engine/fuzzylite_bridge.hpp"
#include "fuzzy_engine/membership.hpp"
#include "fuzzy_engine/names.hpp"
#include "random_model.hpp"

namespace fz = fuzzynav::fuzzy;
using fuzzynav::test::Rng;

namespace {

// Bit-identical, or both NaN: the definitions use the same operations in the same order as
// fuzzylite, so the engine's rule degrees match fuzzylite's to the last bit (which matters:
// e.g. fuzzylite's Tsukamoto value of a ZShape near degree 1 amplifies a 1-ulp difference
// of the degree to 1e-8).
bool same_value(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return a == b;
}

fz::EngineModel one_term_model(const fz::TermShape& shape) {
  fz::EngineModel model;
  fz::InputVariable in;
  in.name = "x";
  in.minimum = 0.0;
  in.maximum = 1.0;
  in.terms.push_back(fz::Term{"T", shape});
  model.inputs.push_back(in);
  return model;
}

}  // namespace

TEST_CASE("every membership function equals fuzzylite's at random parameters and branch points",
          "[terms][fuzzylite]") {
  fl::fuzzylite::setDecimals(17);  // full precision in failure messages
  Rng rng(20240611);
  int compared = 0;
  for (int i = 0; i < 3000; ++i) {
    const double lo = std::uniform_real_distribution<double>(-5, 5)(rng);
    const double hi = lo + std::uniform_real_distribution<double>(0.1, 10)(rng);
    const fz::TermShape shape = fuzzynav::test::random_shape(rng, lo, hi);
    const auto fl_engine = fz::fuzzylite_from_model(one_term_model(shape));
    const fl::Term* fl_term = fl_engine->getInputVariable(0)->getTerm(0);
    for (double x : fuzzynav::test::characteristic_points(rng, shape, lo, hi)) {
      const double ours = fz::membership(shape, x);
      const double theirs = fl_term->membership(x);
      ++compared;
      if (!same_value(ours, theirs)) {
        std::ostringstream what;
        what.precision(17);
        what << fl_term->toString() << " at x=" << x << ": ours " << ours << ", fuzzylite " << theirs;
        FAIL(what.str());
      }
    }
  }
  CHECK(compared > 100000);
}
