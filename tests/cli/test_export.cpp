// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav export c (issue 17) as a user runs it: the paper's navigator written, compiled with
// the strictest C99 flags and run, agreeing with `fuzzynav eval`; what is refused and the
// usage errors, with nothing left behind.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "run.hpp"

using fuzzynav::test::fresh_directory;
using fuzzynav::test::run_fuzzynav;

namespace {

const std::vector<std::string> kInputs{"course=0.3",       "proximityFwd=3", "proximityBck=3",
                                       "proximityRgt=0.4", "proximityLft=3", "motion=1"};

double output_of(const std::string& text, const std::string& name) {
  const auto at = text.find(name + " = ");
  REQUIRE(at != std::string::npos);
  return std::strtod(text.c_str() + at + name.size() + 3, nullptr);
}

}  // namespace

TEST_CASE("export c: the paper's navigator compiles as strict C99 and agrees with eval", "[export]") {
  const auto dir = fresh_directory("export", "rodic");
  const auto r = run_fuzzynav({"export", "c", "rulebases/rodic_mester.fll", "-o", dir.string()});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("rodic_mester.h") != std::string::npos);
  REQUIRE(std::filesystem::exists(dir / "rodic_mester.h"));
  REQUIRE(std::filesystem::exists(dir / "rodic_mester.c"));
  {
    std::ofstream driver(dir / "main.c");
    driver << "#include <stdio.h>\n#include \"rodic_mester.h\"\n"
              "int main(void)\n{\n  const double in[RODIC_MESTER_INPUT_COUNT] = {0.3, 3, 3, 0.4, 3, 1};\n"
              "  double out[RODIC_MESTER_OUTPUT_COUNT];\n  int s = rodic_mester_evaluate(in, out);\n"
              "  printf(\"speed = %.17g\\nyawrate = %.17g\\n\", out[0], out[1]);\n  return s;\n}\n";
  }
  const std::string cc = std::system("command -v gcc >/dev/null 2>&1") == 0 ? "gcc" : "cc";
  const std::string build = cc + " -std=c99 -pedantic -Wall -Wextra -Werror -O1 -o " +
                            (dir / "nav").string() + " " + (dir / "main.c").string() + " " +
                            (dir / "rodic_mester.c").string() + " -lm > " + (dir / "cc.log").string() +
                            " 2>&1";
  const int built = std::system(build.c_str());
  if (built != 0) {
    std::ifstream log(dir / "cc.log");
    std::stringstream text;
    text << log.rdbuf();
    FAIL(build << "\n" << text.str());
  }
  REQUIRE(std::system(((dir / "nav").string() + " > " + (dir / "c.txt").string()).c_str()) == 0);
  std::ifstream c_out(dir / "c.txt");
  std::stringstream c_text;
  c_text << c_out.rdbuf();
  std::vector<std::string> eval_args{"eval", "rulebases/rodic_mester.fll"};
  eval_args.insert(eval_args.end(), kInputs.begin(), kInputs.end());
  const auto eval = run_fuzzynav(eval_args);
  REQUIRE(eval.exit_code == 0);
  for (const char* name : {"speed", "yawrate"}) {
    const double c = output_of(c_text.str(), name), engine = output_of(eval.out, name);
    INFO(name << ": C " << c << ", eval " << engine);
    CHECK(std::abs(c - engine) <= 1e-12 * std::max(1.0, std::abs(engine)));  // issue 17's bound
  }
}

// fuzzylite's approximation example: Function terms over an input (sin(inputX)/inputX) and over
// outputs declared before (fabs(outputFx-trueFx)), which `eval` (a fresh engine) and
// NAME_evaluate (a fresh state) evaluate alike.
TEST_CASE("export c: Function terms over inputs and outputs agree with eval", "[export]") {
  const auto dir = fresh_directory("export", "function");
  const std::string file = "tests/corpus/fll/fuzzylite_ts_approximation.fll";
  const auto r = run_fuzzynav({"export", "c", file, "-o", dir.string(), "--name", "approx"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  {
    std::ofstream driver(dir / "main.c");
    driver << "#include <stdio.h>\n#include \"approx.h\"\n"
              "int main(void)\n{\n  const double in[APPROX_INPUT_COUNT] = {3.7};\n"
              "  double out[APPROX_OUTPUT_COUNT];\n  int s = approx_evaluate(in, out);\n"
              "  printf(\"outputFx = %.17g\\ntrueFx = %.17g\\ndiffFx = %.17g\\n\", out[0], out[1], out[2]);\n"
              "  return s;\n}\n";
  }
  const std::string cc = std::system("command -v gcc >/dev/null 2>&1") == 0 ? "gcc" : "cc";
  const std::string build = cc + " -std=c99 -pedantic -Wall -Wextra -Werror -O1 -o " +
                            (dir / "approx").string() + " " + (dir / "main.c").string() + " " +
                            (dir / "approx.c").string() + " -lm > " + (dir / "cc.log").string() + " 2>&1";
  if (std::system(build.c_str()) != 0) {
    std::ifstream log(dir / "cc.log");
    std::stringstream text;
    text << log.rdbuf();
    FAIL(build << "\n" << text.str());
  }
  REQUIRE(std::system(((dir / "approx").string() + " > " + (dir / "c.txt").string()).c_str()) == 0);
  std::ifstream c_out(dir / "c.txt");
  std::stringstream c_text;
  c_text << c_out.rdbuf();
  const auto eval = run_fuzzynav({"eval", file, "inputX=3.7"});
  REQUIRE(eval.exit_code == 0);
  for (const char* name : {"outputFx", "trueFx", "diffFx"}) {
    const double c = output_of(c_text.str(), name), engine = output_of(eval.out, name);
    INFO(name << ": C " << c << ", eval " << engine);
    CHECK(std::isfinite(engine));
    CHECK(std::abs(c - engine) <= 1e-12 * std::max(1.0, std::abs(engine)));  // issue 17's bound
  }
}

TEST_CASE("export c: --name, --float, the default name from the stem", "[export]") {
  const auto dir = fresh_directory("export", "names");
  auto r = run_fuzzynav(
      {"export", "c", "rulebases/rodic_mester.fll", "--output", dir.string(), "--name", "nav", "--float"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream header(dir / "nav.h");
  std::stringstream text;
  text << header.rdbuf();
  CHECK(text.str().find("#define NAV_INPUT_COUNT 6") != std::string::npos);
  CHECK(text.str().find("int nav_evaluate(const double inputs[NAV_INPUT_COUNT]") != std::string::npos);
  CHECK(text.str().find("single precision") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "nav.c"));
}

TEST_CASE("export c: refusals and usage errors leave no file", "[export]") {
  const auto dir = fresh_directory("export", "refused");
  // Chained inference is exported (the differential test compares it with the engine); the
  // refusals below leave nothing in `dir`, so it goes elsewhere.
  const auto chained_dir = fresh_directory("export", "chained");
  auto r = run_fuzzynav({"export", "c", "tests/corpus/fll/fuzzylite_mamdani_SimpleDimmerChained.fll", "-o",
                         chained_dir.string()});
  CHECK(r.exit_code == 0);
  CHECK(std::filesystem::exists(chained_dir / "fuzzylite_mamdani_SimpleDimmerChained.c"));
  // A name C cannot use, an unknown language, no output directory: usage errors (2).
  r = run_fuzzynav({"export", "c", "rulebases/rodic_mester.fll", "-o", dir.string(), "--name", "int"});
  CHECK(r.exit_code == 2);
  r = run_fuzzynav({"export", "cobol", "rulebases/rodic_mester.fll", "-o", dir.string()});
  CHECK(r.exit_code == 2);
  r = run_fuzzynav({"export", "c", "rulebases/rodic_mester.fll"});
  CHECK(r.exit_code == 2);
  // A rulebase with an error: 1, positioned.
  std::ofstream(dir / "bad.fll") << "Engine: bad\nInputVariable: x\n  range: 1 0\n";
  r = run_fuzzynav({"export", "c", (dir / "bad.fll").string(), "-o", dir.string()});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("bad.fll:") != std::string::npos);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files += entry.path().extension() != ".fll";
  CHECK(files == 0);
}

// bench-engine --c: the exported C timed against the engine in the same run (export_c/benchmark).
// Timings are reported, not tested; what is tested is that the C ran, agrees with the engine and
// that the ratios are the ones the fields say they are.
TEST_CASE("bench-engine --c: the exported C against the engine and fuzzylite", "[export][bench_engine]") {
  auto r = run_fuzzynav({"bench-engine", "rulebases/rodic_mester.fll", "--c", "--json", "--n", "400"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto one = nlohmann::json::parse(r.out);
  CHECK(one["c_ns_per_eval"].get<double>() > 0);
  CHECK(one["c_native_ns_per_eval"].get<double>() > 0);
  CHECK(one["c_speedup_vs_native"].get<double>() ==
        Approx(one["c_native_ns_per_eval"].get<double>() / one["c_ns_per_eval"].get<double>()));
  CHECK(one["c_speedup_vs_fuzzylite"].get<double>() ==
        Approx(one["speedup"].get<double>() * one["c_speedup_vs_native"].get<double>()));
  // The outputs (range width ~1-3) as in the differential test: within 1e-12, NaN for NaN.
  CHECK(one["c_max_abs_diff"].get<double>() <= 1e-12);
  CHECK(one["c_nan_mismatches"].get<long>() == 0);
  CHECK_FALSE(one["c_compiler"].get<std::string>().empty());

  // Several files (a Function-term file, a chained one, a .fis): a record each and the summary.
  r = run_fuzzynav({"bench-engine", "tests/corpus/fll/fuzzylite_ts_approximation.fll",
                    "tests/corpus/fll/fuzzylite_mamdani_SimpleDimmerChained.fll",
                    "tests/dsl/data/fis/sugeno_wtaver.fis", "--c", "--json", "--n", "300"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto many = nlohmann::json::parse(r.out);
  REQUIRE(many["records"].size() == 3);
  for (const auto& record : many["records"]) {
    CHECK(record["c_ns_per_eval"].get<double>() > 0);
    CHECK(record["c_max_abs_diff"].get<double>() <= 1e-12);
  }
  CHECK(many["c_min_speedup_vs_native"].get<double>() <= many["c_median_speedup_vs_native"].get<double>());
  CHECK(many["c_nan_mismatches"].get<long>() == 0);

  // Without --c nothing of it.
  r = run_fuzzynav({"bench-engine", "rulebases/rodic_mester.fll", "--json", "--n", "200"});
  REQUIRE(r.exit_code == 0);
  CHECK_FALSE(nlohmann::json::parse(r.out).contains("c_ns_per_eval"));
  // The text form names the C line.
  r = run_fuzzynav({"bench-engine", "rulebases/rodic_mester.fll", "--c", "--n", "200"});
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("exported C:") != std::string::npos);
}
