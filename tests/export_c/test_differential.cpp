// SPDX-License-Identifier: GPL-3.0-or-later
// The exported C against the engine, on the whole differential corpus, built with gcc and with
// clang under -std=c99 -pedantic -Wall -Wextra -Werror (issue 17).
//
// Environment, for a wider sweep than CI's:
//   FUZZYNAV_EXPORT_ENGINES=N  random fuzzylite engines per compiler (default 100, 30 in the
//                              sanitizer build; a third as many MATLAB ones besides)
//   FUZZYNAV_EXPORT_SEED=S     their generator's seed (default 20240611; clang's run takes S + 2,
//                              so that the two compilers see different engines)
//   FUZZYNAV_EXPORT_KEEP=1     keep the generated files (in TMPDIR/fuzzynav_export_c_PID)
//   FUZZYNAV_TEST_GCC, FUZZYNAV_TEST_CLANG  the compilers to use
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <variant>

#include "../fuzzy_engine/random_model.hpp"
#include "corpus.hpp"
#include "fuzzy_engine/engine.hpp"

namespace fz = fuzzynav::fuzzy;
using namespace fuzzynav::test;

namespace {

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::strtoull(value, nullptr, 10) : fallback;
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("fuzzynav_export_c_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// FUZZYNAV_EXPORT_KEEP=1 keeps the generated files (printed) for a look.
struct Cleanup {
  ~Cleanup() {
    if (env_or("FUZZYNAV_EXPORT_KEEP", 0) != 0) return;
    std::error_code ignored;
    std::filesystem::remove_all(
        std::filesystem::temp_directory_path() / ("fuzzynav_export_c_" + std::to_string(::getpid())),
        ignored);
  }
} cleanup;

#ifdef FUZZYNAV_TEST_SANITIZED
constexpr std::uint64_t kDefaultEngines = 30;
#else
constexpr std::uint64_t kDefaultEngines = 100;
#endif

// The corpus: every file, the random fuzzylite engines, the random MATLAB ones. The C compile
// is what costs (gcc -O2: ~70 ms per random engine, so the default keeps this test near 10 s);
// a wider sweep goes through FUZZYNAV_EXPORT_ENGINES.
// Whether the model reads an output in an antecedent (chained inference).
bool chained(const fz::EngineModel& model) {
  for (const fz::RuleBlock& block : model.rule_blocks)
    for (const fz::Rule& rule : block.rules)
      for (const fz::Proposition& p : rule.propositions)
        if (p.kind == fz::VariableKind::Output) return true;
  return false;
}

// Whether some proposition reads an output's activation degree: an enabled output, a term (not
// `any`, which is a constant, nor a disabled output, which reads 0).
bool reads_activation(const fz::EngineModel& model) {
  for (const fz::RuleBlock& block : model.rule_blocks)
    for (const fz::Rule& rule : block.rules)
      for (const fz::Proposition& p : rule.propositions) {
        if (p.kind != fz::VariableKind::Output || p.term == fz::kNoTerm) continue;
        if (!p.hedges.empty() && p.hedges.back() == fz::Hedge::Any) continue;
        if (model.outputs[static_cast<std::size_t>(p.variable)].enabled) return true;
      }
  return false;
}

bool has_function(const fz::EngineModel& model) {
  for (const fz::InputVariable& in : model.inputs)
    for (const fz::Term& term : in.terms)
      if (std::holds_alternative<fz::Function>(term.shape)) return true;
  for (const fz::OutputVariable& out : model.outputs)
    for (const fz::Term& term : out.terms)
      if (std::holds_alternative<fz::Function>(term.shape)) return true;
  return false;
}

// The file cases, each of which the exporter must write: it supports everything the engine
// does (Function terms, chained inference included); a refusal (ExportError) fails the test.
std::vector<Case> exportable(std::vector<Case> cases, std::size_t& refused) {
  std::vector<Case> kept;
  for (Case& c : cases) {
    fuzzynav::export_c::Options options;
    options.name = "probe";
    try {
      (void)fuzzynav::export_c::generate(c.model, options);
    } catch (const fuzzynav::export_c::ExportError& e) {
      FAIL_CHECK(c.label << ": refused: " << e.what());
      ++refused;
      continue;
    }
    kept.push_back(std::move(c));
  }
  return kept;
}

std::vector<Case> corpus(std::uint64_t seed_offset) {
  const std::uint64_t seed = env_or("FUZZYNAV_EXPORT_SEED", 20240611) + seed_offset;
  const std::uint64_t engines = env_or("FUZZYNAV_EXPORT_ENGINES", kDefaultEngines);
  std::size_t refused = 0;
  std::vector<Case> cases = exportable(file_cases(200, seed), refused);
  std::size_t functions = 0, chains = 0;
  for (const Case& c : cases) {
    functions += has_function(c.model);
    chains += chained(c.model);
  }
  WARN("export c: " << cases.size() << " files exported (" << functions << " with Function terms, " << chains
                    << " with chained inference), " << refused << " refused");
  CHECK(refused == 0);
  CHECK(cases.size() > 100);  // rulebases/, tests/dsl/data, tests/corpus: most files are exported
  CHECK(functions > 0);       // the corpus's Function-term files are exported, not refused
  CHECK(chains > 0);          // and its chained ones
  for (Case& c : random_cases(engines, seed, false)) cases.push_back(std::move(c));
  for (Case& c : random_cases(engines / 3, seed + 1, true)) cases.push_back(std::move(c));
  // Random Function terms over x, the inputs and the outputs (every operator and function), and
  // random chained inference (30 % of the propositions over outputs), alone and together.
  for (Case& c : random_cases(engines / 3, seed + 2, false, true)) cases.push_back(std::move(c));
  for (Case& c : random_cases(engines / 3, seed + 3, false, false, true)) cases.push_back(std::move(c));
  for (Case& c : random_cases(engines / 5, seed + 4, false, true, true)) cases.push_back(std::move(c));
  return cases;
}

std::string describe(const Case& c, std::size_t row, std::size_t output, double ours, double engine) {
  std::ostringstream out;
  out.precision(17);
  out << c.label << ", row " << row << ", output " << c.model.outputs[output].name << ": C " << ours
      << ", engine " << engine << "\ninputs:";
  for (double x : c.inputs[row]) out << ' ' << x;
  return out.str();
}

// Every output of every case within 1e-12 of the engine (relative to the output's scale: the
// larger of |value| and the range width). The C code performs the engine's operations in the
// engine's order except the Centroid's sums of the common Maximum/Minimum case, which it splits
// into partial sums (the SIMD kernels: the engine's own blocking, so mostly bit-identical; the
// portable C: 4 partial sums): those differ from the engine's by a few ulps of the sums (~1e-16
// relative to the range), far inside 1e-12; everything else is bit-identical.
void check(const std::vector<Case>& cases, const CRun& run, double relative) {
  if (!run.error.empty()) FAIL(run.error);
  REQUIRE(run.outputs.size() == cases.size());
  std::size_t compared = 0, finite = 0, identical = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const auto expected = engine_outputs(c);
    for (std::size_t r = 0; r < c.inputs.size(); ++r) {
      bool nan_input = false;
      for (double x : c.inputs[r]) nan_input = nan_input || std::isnan(x);
      if (run.status[k][r] != (nan_input ? 1 : 0))
        FAIL(c.label << ", row " << r << ": status " << run.status[k][r]);
      for (std::size_t o = 0; o < expected[r].size(); ++o) {
        const double width = c.model.outputs[o].maximum - c.model.outputs[o].minimum;
        ++compared;
        finite += !std::isnan(expected[r][o]);
        identical += run.outputs[k][r][o] == expected[r][o] ||
                     (std::isnan(run.outputs[k][r][o]) && std::isnan(expected[r][o]));
        if (!agree(run.outputs[k][r][o], expected[r][o], width, relative))
          FAIL(describe(c, r, o, run.outputs[k][r][o], expected[r][o]));
      }
    }
    // NAME_evaluate starts from a fresh state: the engine's value for the last row alone.
    const fz::Engine engine = fz::compile(c.model);
    fz::Workspace workspace(engine);
    std::vector<double> fresh(engine.output_count());
    fz::evaluate(engine, c.inputs.back(), workspace, fresh);
    for (std::size_t o = 0; o < fresh.size(); ++o)
      if (!agree(run.fresh[k][o], fresh[o], c.model.outputs[o].maximum - c.model.outputs[o].minimum,
                 relative))
        FAIL(c.label << ": NAME_evaluate (fresh state), output " << o << ": " << run.fresh[k][o] << " vs "
                     << fresh[o]);
  }
  INFO(compared << " values compared, " << finite << " finite, " << identical << " bit-identical");
  CHECK(finite > compared / 2);  // mostly numbers, not NaN = NaN
  WARN("export c: " << compared << " outputs compared (" << finite << " finite), " << identical
                    << " bit-identical to the engine");
}

// The generated code is built as users build it: gcc at -O2 with the SIMD kernels, clang at -O1
// with the portable C; under the sanitizer build, with AddressSanitizer and UBSan on the C code too.
void differential(const std::string& family) {
  const auto compiler = find_c_compiler(family);
  if (!compiler) {
    WARN("SKIPPED: no " << family << " found (set FUZZYNAV_TEST_" << (family == "gcc" ? "GCC" : "CLANG")
                        << "; scripts/install-deps installs it)");
    return;
  }
  const std::vector<Case> cases = corpus(family == "gcc" ? 0 : 2);
  CHECK(cases.size() > 10);
  std::vector<std::string> flags{family == "gcc" ? "-O2" : "-O1"};
#ifdef FUZZYNAV_TEST_SANITIZED
  flags.insert(flags.end(), {"-fsanitize=address,undefined", "-fno-sanitize-recover=undefined"});
#endif
  // gcc builds the SIMD Centroid kernels (SSE2, AVX where the CPU has it), clang the portable
  // C99 (NAME_PORTABLE), so that both paths are compared with the engine.
  const CRun run = run_exported(cases, scratch(family), *compiler, flags,
                                fuzzynav::export_c::Precision::Double, family == "clang");
  check(cases, run, 1e-12);
}

}  // namespace

TEST_CASE("export c: the corpus built with gcc agrees with the engine", "[export_c][differential]") {
  differential("gcc");
}

TEST_CASE("export c: the corpus built with clang agrees with the engine", "[export_c][differential]") {
  differential("clang");
}

TEST_CASE("export c: Function terms and chained inference are exported", "[export_c]") {
  Rng rng(99);
  int functions = 0, chains = 0;
  for (int k = 0; k < 60; ++k) {
    RandomEngineOptions random;
    random.functions = k % 3 != 1;
    random.chained = k % 3 != 0;
    const fz::EngineModel model = random_engine(rng, random);
    fuzzynav::export_c::Options options;
    options.name = "chained";
    fuzzynav::export_c::CFiles files;
    REQUIRE_NOTHROW(files = fuzzynav::export_c::generate(model, options));
    // A proposition over an output reads a running activation degree r<o>_<t>, declared with a
    // "chained: " comment (and only then).
    CHECK(reads_activation(model) == (files.source.find("chained: ") != std::string::npos));
    functions += has_function(model);
    chains += chained(model);
  }
  CHECK(functions > 5);
  CHECK(chains > 5);
}

// --float: the files of the corpus in single precision against the engine (double). Float
// carries ~7 digits (epsilon 1.2e-7); each membership degree and the centroid's sums over up to
// a few hundred samples round at that level, so the typical output error is ~1e-7..1e-6 of the
// output's range. A few inputs lie where a rule's degree crosses a threshold (an activation
// threshold, a Binary edge, the 1e-6 tolerance of fuzzylite's comparisons) or where a Mamdani
// output is barely activated (the centroid of a few tiny values), and there one rounding can
// move the output far: the bounds below are on the 99th percentile, which those cannot reach,
// and on the median; the maximum is reported (docs/export-c.md records these figures).
TEST_CASE("export c --float: accuracy against the engine", "[export_c][differential][float]") {
  const auto compiler = find_c_compiler("gcc");
  if (!compiler) {
    WARN("SKIPPED: no gcc found");
    return;
  }
  std::size_t refused = 0;
  const std::vector<Case> cases = exportable(file_cases(100, 20240612), refused);
  const CRun run =
      run_exported(cases, scratch("float"), *compiler, {"-O2"}, fuzzynav::export_c::Precision::Float);
  if (!run.error.empty()) FAIL(run.error);
  std::vector<double> errors;
  std::size_t nan_mismatch = 0;
  double worst = 0.0;
  std::string worst_label;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto expected = engine_outputs(cases[k]);
    for (std::size_t r = 0; r < expected.size(); ++r)
      for (std::size_t o = 0; o < expected[r].size(); ++o) {
        const double e = expected[r][o], c = run.outputs[k][r][o];
        if (std::isnan(e) || std::isnan(c)) {
          nan_mismatch += std::isnan(e) != std::isnan(c);
          continue;
        }
        const double width = cases[k].model.outputs[o].maximum - cases[k].model.outputs[o].minimum;
        const double scale = std::max(std::fabs(e), std::isfinite(width) && width > 0 ? width : 1.0);
        const double error = std::fabs(c - e) / scale;
        errors.push_back(error);
        if (error > worst) {
          worst = error;
          worst_label = cases[k].label + ", output " + cases[k].model.outputs[o].name;
        }
      }
  }
  REQUIRE(errors.size() > 1000);
  std::sort(errors.begin(), errors.end());
  const double p50 = errors[errors.size() / 2], p99 = errors[errors.size() * 99 / 100];
  WARN("export c --float: " << errors.size() << " outputs, error relative to the range: median " << p50
                            << ", 99th percentile " << p99 << ", max " << worst << " (" << worst_label
                            << "); " << nan_mismatch << " NaN mismatches");
  // Measured: median 1.6e-8, 99th percentile 6.1e-7 (gcc 12, x86-64); the bounds leave 60x / 16x.
  CHECK(p50 < 1e-6);
  CHECK(p99 < 1e-5);
  // NaN where the engine gives NaN (NaN inputs, nothing activated): float does not change that
  // except at a degree that rounds to or from 0; allow a handful in thousands.
  CHECK(nan_mismatch * 200 < errors.size());
}
