// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav bench-engine: its report's fields and the agreement it measures (its timings are
// reported, not tested: speed targets live in the command's output and docs/performance.md).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "run.hpp"

using fuzzynav::test::run_fuzzynav;

TEST_CASE("bench-engine --json reports timings, speedup and the engines' agreement", "[cli][bench-engine]") {
  const auto r = run_fuzzynav({"bench-engine", "rulebases/rodic_mester.fll", "--json", "--n", "400"});
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["evaluations"].get<long>() == 400);
  CHECK(doc["native_ns_per_eval"].get<double>() > 0.0);
  CHECK(doc["fuzzylite_ns_per_eval"].get<double>() > 0.0);
  CHECK(doc["speedup"].get<double>() ==
        Approx(doc["fuzzylite_ns_per_eval"].get<double>() / doc["native_ns_per_eval"].get<double>()));
  // The bound on the difference between the two engines.
  CHECK(doc["max_abs_diff"].get<double>() <= 1e-9);
  CHECK(doc["nan_mismatches"].get<long>() == 0);
}

TEST_CASE("bench-engine text output and errors", "[cli][bench-engine]") {
  const auto r = run_fuzzynav({"bench-engine", "rulebases/rodic_mester.fll", "--n", "200"});
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("speedup:") != std::string::npos);
  CHECK(r.out.find("max_abs_diff:") != std::string::npos);
  CHECK(run_fuzzynav({"bench-engine", "rulebases/rodic_mester.fll", "--n", "0"}).exit_code == 2);
  const auto missing = run_fuzzynav({"bench-engine", "no/such.fll"});
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("no/such.fll") != std::string::npos);
}

TEST_CASE("bench-engine: a negative seed is a usage error, not a wrapped one", "[cli][bench-engine]") {
  const auto r = run_fuzzynav({"bench-engine", "rulebases/rodic_mester.fll", "--seed", "-1", "--n", "10"});
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("fuzzynav bench-engine: error: --seed: must be a whole number >= 0, got -1") !=
        std::string::npos);
}
