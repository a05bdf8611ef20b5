// SPDX-License-Identifier: GPL-3.0-or-later
#include "corpus.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <variant>

#include "../fuzzy_engine/random_model.hpp"
#include "dsl/rulebase.hpp"
#include "fuzzy_engine/engine.hpp"

namespace fuzzynav::test {
namespace fz = fuzzynav::fuzzy;

std::vector<Case> file_cases(std::size_t rows, std::uint64_t seed) {
  std::vector<std::filesystem::path> files;
  for (const char* folder : {"/rulebases", "/tests/dsl/data/valid", "/tests/dsl/data/fis",
                             "/tests/corpus/fll", "/tests/corpus/fcl", "/tests/corpus/fis"})
    for (const auto& entry : std::filesystem::directory_iterator(std::string(FUZZYNAV_SOURCE_DIR) + folder))
      if (dsl::format_from_extension(entry.path())) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  Rng rng(seed);
  std::vector<Case> cases;
  for (const auto& file : files) {
    dsl::LoadResult loaded = dsl::load_rulebase(file);
    if (!loaded.model) continue;  // (every file of the corpus loads: checked by the caller's count)
    Case c{file.lexically_relative(FUZZYNAV_SOURCE_DIR).string(), std::move(*loaded.model), {}};
    for (std::size_t r = 0; r < rows; ++r) c.inputs.push_back(random_inputs(rng, c.model));
    cases.push_back(std::move(c));
  }
  return cases;
}

namespace {

// A random engine made a valid MATLAB-semantics model: General activation, one connective per
// rule, Sugeno outputs with constant and linear terms only (what compile_matlab accepts).
fz::EngineModel as_matlab(fz::EngineModel model, Rng& rng) {
  model.semantics = fz::Semantics::Matlab;
  for (fz::RuleBlock& block : model.rule_blocks) {
    block.activation.reset();
    for (fz::Rule& rule : block.rules) {
      auto first = fz::AntecedentNode::Kind::Proposition;
      for (const fz::AntecedentNode& node : rule.antecedent)
        if (node.kind != fz::AntecedentNode::Kind::Proposition &&
            first == fz::AntecedentNode::Kind::Proposition)
          first = node.kind;
      for (fz::AntecedentNode& node : rule.antecedent)
        if (node.kind != fz::AntecedentNode::Kind::Proposition) node.kind = first;
    }
  }
  for (fz::OutputVariable& out : model.outputs) {
    const bool sugeno = out.defuzzifier && (out.defuzzifier->kind == fz::DefuzzifierKind::WeightedAverage ||
                                            out.defuzzifier->kind == fz::DefuzzifierKind::WeightedSum);
    if (!sugeno) continue;
    for (fz::Term& term : out.terms)
      if (!std::holds_alternative<fz::Constant>(term.shape) &&
          !std::holds_alternative<fz::Linear>(term.shape))
        term.shape = fz::Constant{std::uniform_real_distribution<double>(out.minimum, out.maximum)(rng)};
  }
  return model;
}

}  // namespace

std::vector<Case> random_cases(std::size_t count, std::uint64_t seed, bool matlab, bool functions,
                               bool chained) {
  Rng rng(seed);
  std::vector<Case> cases;
  RandomEngineOptions options;
  options.functions = functions && !matlab;
  options.chained = chained && !matlab;
  while (cases.size() < count) {
    fz::EngineModel model = random_engine(rng, options);
    if (matlab) model = as_matlab(std::move(model), rng);
    try {
      (void)fz::compile(model);
    } catch (const fz::CompileError&) {
      continue;  // (the fuzzylite generator's engines all compile; a derived MATLAB one may not)
    }
    Case c{std::string(matlab              ? "random MATLAB engine #"
                       : options.functions ? (options.chained ? "random Function+chained engine #"
                                                              : "random Function engine #")
                       : options.chained   ? "random chained engine #"
                                           : "random engine #") +
               std::to_string(cases.size()) + " (seed " + std::to_string(seed) + ")",
           std::move(model),
           {}};
    for (int r = 0; r < 12; ++r) c.inputs.push_back(random_inputs(rng, c.model));
    cases.push_back(std::move(c));
  }
  return cases;
}

bool agree(double c, double engine, double width, double relative) {
  if (std::isnan(c) || std::isnan(engine)) return std::isnan(c) && std::isnan(engine);
  if (c == engine) return true;
  const double scale = std::max(std::fabs(engine), std::isfinite(width) && width > 0 ? width : 1.0);
  return std::fabs(c - engine) <= relative * scale;
}

std::vector<std::vector<double>> engine_outputs(const Case& c) {
  const fz::Engine engine = fz::compile(c.model);
  fz::Workspace workspace(engine);
  std::vector<std::vector<double>> outputs;
  for (const auto& inputs : c.inputs) {
    std::vector<double> out(engine.output_count());
    fz::evaluate(engine, inputs, workspace, out);
    outputs.push_back(std::move(out));
  }
  return outputs;
}

namespace {

// An exact C literal of an input value.
std::string c_value(double v) {
  if (std::isnan(v)) return "NAN";
  if (std::isinf(v)) return v > 0 ? "INFINITY" : "-INFINITY";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", v);
  return buffer;
}

void write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

CRun run_exported(const std::vector<Case>& cases, const std::filesystem::path& directory,
                  const CCompiler& compiler, const std::vector<std::string>& flags,
                  export_c::Precision precision, bool portable) {
  CRun run;
  std::vector<std::filesystem::path> sources;
  std::string driver = "#include <math.h>\n#include <stdio.h>\n\n";
  std::string main_body;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    export_c::Options options;
    options.name = "m" + std::to_string(k);
    options.precision = precision;
    options.source_file = c.label;
    const export_c::CFiles files = export_c::generate(c.model, options);
    write(directory / files.header_name, files.header);
    write(directory / files.source_name, files.source);
    const std::string& n = options.name;
    const std::size_t ins = c.model.inputs.size(), outs = c.model.outputs.size();
    if (portable) {
      std::string upper = n;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      driver += "#define " + upper + "_PORTABLE 1\n";
    }
    driver += "#include \"" + files.source_name + "\"\n";
    driver += "static const double " + n + "_in[" + std::to_string(c.inputs.size()) + "][" +
              std::to_string(ins) + "] = {\n";
    for (const auto& row : c.inputs) {
      driver += "  {";
      for (std::size_t i = 0; i < row.size(); ++i) driver += (i ? ", " : "") + c_value(row[i]);
      driver += "},\n";
    }
    driver += "};\n";
    driver += "static void run_" + n + "(void)\n{\n  " + n + "_state state;\n  double out[" +
              std::to_string(outs) + "];\n  int r, o, status;\n  " + n + "_init(&state);\n";
    driver += "  for (r = 0; r < " + std::to_string(c.inputs.size()) + "; ++r) {\n";
    driver += "    status = " + n + "_evaluate_state(&state, " + n + "_in[r], out);\n";
    driver += "    printf(\"%d\", status);\n";
    driver += "    for (o = 0; o < " + std::to_string(outs) + "; ++o) printf(\" %a\", out[o]);\n";
    driver += "    printf(\"\\n\");\n  }\n";
    driver += "  " + n + "_evaluate(" + n + "_in[" + std::to_string(c.inputs.size() - 1) + "], out);\n";
    driver += "  printf(\"fresh\");\n";
    driver += "  for (o = 0; o < " + std::to_string(outs) + "; ++o) printf(\" %a\", out[o]);\n";
    driver += "  printf(\"\\n\");\n}\n\n";
    main_body += "  run_" + n + "();\n";
  }
  driver += "int main(void)\n{\n" + main_body + "  return 0;\n}\n";
  write(directory / "driver.c", driver);
  // One translation unit (every generated file's names carry its own prefix): compiling 400
  // files as one is 2-13 times cheaper than one by one (clang's start-up dominates).
  sources.push_back(directory / "driver.c");

  const std::filesystem::path program = directory / "driver";
  const ProcessResult built = compile_c(compiler, sources, program, flags);
  if (built.exit_code != 0) {
    run.error =
        compiler.path + " failed (" + std::to_string(built.exit_code) + "):\n" + built.err.substr(0, 6000);
    return run;
  }
  const ProcessResult ran = run_process({program.string()});
  if (ran.exit_code != 0) {
    run.error = "the driver failed (" + std::to_string(ran.exit_code) + "): " + ran.err;
    return run;
  }
  std::istringstream lines(ran.out);
  for (const Case& c : cases) {
    std::vector<int> status;
    std::vector<std::vector<double>> outputs;
    std::string line;
    for (std::size_t r = 0; r <= c.inputs.size(); ++r) {
      if (!std::getline(lines, line)) {
        run.error = "the driver printed fewer lines than expected";
        return run;
      }
      std::istringstream fields(line);
      std::string first;
      fields >> first;
      std::vector<double> values;
      for (std::string v; fields >> v;) values.push_back(std::strtod(v.c_str(), nullptr));
      if (r < c.inputs.size()) {
        status.push_back(std::stoi(first));
        outputs.push_back(values);
      } else {
        run.fresh.push_back(values);
      }
    }
    run.status.push_back(status);
    run.outputs.push_back(outputs);
  }
  return run;
}

}  // namespace fuzzynav::test
