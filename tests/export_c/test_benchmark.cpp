// SPDX-License-Identifier: GPL-3.0-or-later
// export_c::benchmark_exported_c (what `fuzzynav bench-engine --c` runs): the export built by
// the system's C compiler, loaded and timed against the engine. Its timings are reported, not
// tested; tested: that it ran the C on every input (the outputs agree with the engine as the
// differential test requires), its bookkeeping, and the errors.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "dsl/rulebase.hpp"
#include "export_c/benchmark.hpp"
#include "export_c/export_c.hpp"

namespace {

fuzzynav::fuzzy::EngineModel load(const std::string& relative) {
  // (the path through std::filesystem: g++ 12's false -Warray-bounds on std::string's operator+
  // with a literal of the checkout's length, as in tests/tune/common.cpp)
  const auto loaded =
      fuzzynav::dsl::load_rulebase((std::filesystem::path(FUZZYNAV_SOURCE_DIR) / relative).string());
  REQUIRE(loaded.model);
  return *loaded.model;
}

}  // namespace

TEST_CASE("benchmark_exported_c: Function terms and chained inference, timed and compared",
          "[export_c][benchmark]") {
  for (const char* file : {"tests/corpus/fll/fuzzylite_ts_approximation.fll",
                           "tests/corpus/fll/fuzzylite_mamdani_SimpleDimmerChained.fll",
                           "tests/dsl/data/fis/mamdani_prod_sum.fis"}) {
    INFO(file);
    fuzzynav::export_c::CBenchmarkOptions options;
    options.evaluations = 1000;
    options.batch = 100;
    const auto record = fuzzynav::export_c::benchmark_exported_c(load(file), options);
    CHECK(record.evaluations == 1000);
    CHECK(record.batch >= 100);
    CHECK(record.batch <= 1000);
    CHECK(record.c_ns > 0);
    CHECK(record.native_ns > 0);
    CHECK(record.speedup_vs_native == Approx(record.native_ns / record.c_ns));
    // Outputs of range width <= 4 (these files): 1e-12, the differential test's relative bound.
    CHECK(record.max_abs_diff <= 1e-12);
    CHECK(record.nan_mismatches == 0);
    CHECK(record.compiler.find("-std=c99 -O2") != std::string::npos);
  }
}

TEST_CASE("benchmark_exported_c: a compiler that does not run, a model without outputs",
          "[export_c][benchmark]") {
  fuzzynav::export_c::CBenchmarkOptions options;
  options.evaluations = 10;
  options.compiler = "/nonexistent/fuzzynav-test-cc";
  const auto model = load("tests/corpus/fll/fuzzylite_mamdani_SimpleDimmerChained.fll");
  CHECK_THROWS_WITH(fuzzynav::export_c::benchmark_exported_c(model, options),
                    Catch::Contains("/nonexistent/fuzzynav-test-cc") && Catch::Contains("does not run"));
  auto no_outputs = model;
  no_outputs.outputs.clear();
  no_outputs.rule_blocks.clear();
  options.compiler.clear();
  CHECK_THROWS_AS(fuzzynav::export_c::benchmark_exported_c(no_outputs, options),
                  fuzzynav::export_c::ExportError);
  // Nothing left behind in the temporary directory.
  std::size_t left = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    left += entry.path().filename().string().rfind("fuzzynav_bench_c_" + std::to_string(::getpid()), 0) == 0;
  CHECK(left == 0);
}
