// The corpus test: every public rulebase file in tests/corpus/ (SOURCES.md names the origin and
// licence of each) loads without an error and evaluates, row by row in sequence, to the
// reference outputs that the tool owning its format made: fuzzylite 6 for FLL and FCL
// (make_references.cpp), Octave's fuzzy-logic-toolkit 0.4.6 evalfis for .fis (generate_fis.m).
#include <catch2/catch.hpp>

#include <cmath>

#include "corpus.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/engine.hpp"

namespace {
using namespace fuzzynav;
const std::filesystem::path kCorpus = std::filesystem::path(FUZZYNAV_SOURCE_DIR) / "tests/corpus";

// Agreement: both NaN, or within 1e-9 of the output's range width (of 1 for an empty or
// infinite range). The engines sum in other orders (fuzzylite one running sum, ours blocks;
// Octave's trapz), which moves the last bits; 1e-9 x width is the bound the differential tests
// use, far above that noise and far below any real difference.
bool agree(double ours, double theirs, double width) {
  if (std::isnan(ours) || std::isnan(theirs)) return std::isnan(ours) && std::isnan(theirs);
  const double scale = std::isfinite(width) && width > 0 ? width : 1.0;
  return ours == theirs || std::fabs(ours - theirs) <= 1e-9 * scale;
}
}  // namespace

TEST_CASE("corpus: every file loads and evaluates as the tool that owns its format", "[corpus]") {
  const auto files = corpus::rulebase_files(kCorpus);
  int checked = 0, rows = 0, values = 0, finite = 0;
  int by_format[3] = {0, 0, 0};
  for (const auto& path : files) {
    INFO(path.string());
    const dsl::LoadResult loaded = dsl::load_rulebase(path);
    INFO(dsl::format(loaded.diagnostics));
    REQUIRE(loaded.model);
    REQUIRE(std::filesystem::exists(corpus::reference_of(path)));
    const corpus::Table reference = corpus::read_csv(corpus::reference_of(path));
    const fuzzy::EngineModel& model = *loaded.model;
    const std::size_t ni = model.inputs.size(), no = model.outputs.size();
    REQUIRE(reference.header.size() == ni + no);
    // (.fis names may be renamed into FLL names: compared for FLL and FCL only.)
    if (path.extension() != ".fis")
      for (std::size_t i = 0; i < ni; ++i) CHECK(reference.header[i] == model.inputs[i].name);
    const fuzzy::Engine engine = fuzzy::compile(model);
    fuzzy::Workspace workspace(engine);
    std::vector<double> outputs(no);
    for (std::size_t r = 0; r < reference.rows.size(); ++r) {
      const auto& row = reference.rows[r];
      REQUIRE(row.size() == ni + no);
      fuzzy::evaluate(engine, std::span<const double>(row.data(), ni), workspace, outputs);
      for (std::size_t o = 0; o < no; ++o) {
        const double theirs = row[ni + o];
        INFO("row " << r + 1 << ", output " << model.outputs[o].name << ": ours " << outputs[o]
                    << ", reference " << theirs);
        CHECK(agree(outputs[o], theirs, model.outputs[o].maximum - model.outputs[o].minimum));
        ++values;
        finite += !std::isnan(theirs);
      }
      ++rows;
    }
    ++checked;
    ++by_format[path.extension() == ".fll" ? 0 : path.extension() == ".fcl" ? 1 : 2];
  }
  // The corpus is there, in every format, and its references are mostly numbers.
  CHECK(by_format[0] >= 30);
  CHECK(by_format[1] >= 10);
  CHECK(by_format[2] >= 15);
  CHECK(rows >= checked * 50);
  CHECK(finite > values * 3 / 4);
}

// MATLAB files that Octave's toolkit refuses to evaluate (its parameter checks: trapmf with
// equal vertices, gbellmf with a fractional b; its readfis's fixed line order), which MATLAB
// reads: they load, compile and evaluate to numbers; no tool here makes references for them.
TEST_CASE("corpus: files without a reference (Octave refuses them) load and evaluate", "[corpus]") {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kCorpus / "load_only")) {
    if (entry.path().extension() != ".fis" && entry.path().extension() != ".fcl" &&
        entry.path().extension() != ".fll")
      continue;
    INFO(entry.path().string());
    const dsl::LoadResult loaded = dsl::load_rulebase(entry.path());
    INFO(dsl::format(loaded.diagnostics));
    REQUIRE(loaded.model);
    const fuzzy::Engine engine = fuzzy::compile(*loaded.model);
    fuzzy::Workspace workspace(engine);
    std::vector<double> outputs(engine.output_count());
    int finite = 0;
    const auto rows = corpus::input_rows(*loaded.model, 20);
    for (const auto& row : rows) {
      fuzzy::evaluate(engine, row, workspace, outputs);
      for (double v : outputs) finite += std::isfinite(v);
    }
    CHECK(finite > 0);
    ++files;
  }
  CHECK(files >= 5);
}
