// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav export c RULEBASE -o DIR [--name NAME] [--float]: the rulebase as dependency-free C99
// (export_c/export_c.hpp, docs/export-c.md). Writes DIR/NAME.h and DIR/NAME.c, each to a
// temporary name first, renamed once both are complete.
#include <CLI/App.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/rulebase_loader.hpp"
#include "apps/version.hpp"
#include "export_c/export_c.hpp"
#include "fuzzy_engine/engine.hpp"
#include "sim/output.hpp"

namespace fuzzynav::app {
namespace {

struct ExportOptions {
  std::string rulebase;
  std::string output;
  std::string name;
  bool single = false;
};

int export_c_files(const ExportOptions& options) {
  if (!options.name.empty() && !export_c::is_c_identifier(options.name))
    throw UsageError{
        "--name '" + options.name +
        "' is not a usable C name (letters, digits and single underscores, starting with a letter, "
        "at most 48 characters, not a C keyword)"};
  const auto rulebase = load_rulebase_or_report(options.rulebase, std::cerr);
  if (!rulebase) return kFailure;
  export_c::Options generate;
  generate.name = options.name.empty()
                      ? export_c::c_identifier(std::filesystem::path(options.rulebase).stem().string())
                      : options.name;
  generate.precision = options.single ? export_c::Precision::Float : export_c::Precision::Double;
  generate.source_file = options.rulebase;
  generate.generator = std::string("fuzzynav ") + kVersion + " (fuzzynav export c)";
  export_c::CFiles files;
  try {
    files = export_c::generate(*rulebase->model, generate);
  } catch (const export_c::ExportError& e) {
    std::cerr << "fuzzynav export c: error: " << options.rulebase << ": " << e.what()
              << "; nothing written\n";
    return kFailure;
  } catch (const fuzzy::CompileError& e) {
    std::cerr << "fuzzynav export c: error: " << options.rulebase << ": " << e.what()
              << "; nothing written\n";
    return kFailure;
  }
  const std::filesystem::path directory = options.output;
  try {
    sim::ensure_directory(directory);
    // Both files complete before either replaces anything.
    sim::AtomicFile header(directory / files.header_name), source(directory / files.source_name);
    header.stream() << files.header;
    source.stream() << files.source;
    header.commit();
    source.commit();
  } catch (const sim::OutputError& e) {
    std::cerr << "fuzzynav export c: error: " << e.what() << "\n";
    return kFailure;
  }
  const fuzzy::EngineModel& model = *rulebase->model;
  std::cout << "wrote " << (directory / files.header_name).string() << " and "
            << (directory / files.source_name).string() << ": " << generate.name << "_evaluate, "
            << model.inputs.size() << " input" << (model.inputs.size() == 1 ? "" : "s") << ", "
            << model.outputs.size() << " output" << (model.outputs.size() == 1 ? "" : "s") << ", "
            << (options.single ? "float" : "double") << " (build: cc -std=c99 -O2 -c " << files.source_name
            << ", link with -lm)\n";
  return kSuccess;
}

const CommandRegistration registration{Command{
    "export", "Compile a rulebase to dependency-free C99 for a microcontroller (export c)", 14,
    [](CLI::App& sub) -> Runner {
      auto options = std::make_shared<ExportOptions>();
      sub.require_subcommand(1);
      CLI::App* c = sub.add_subcommand(
          "c", "DIR/NAME.h and DIR/NAME.c: C99 needing only libm, same outputs as `fuzzynav eval`");
      c->add_option("RULEBASE", options->rulebase, "Rulebase file (.fll, .json, .fis, .fcl)")->required();
      add_output_option(*c, options->output, "Directory to write NAME.h and NAME.c into (created if missing)")
          ->required();
      c->add_option("--name", options->name,
                    "C name of the controller: the files' names and every symbol's prefix (default: the "
                    "rulebase file's stem made a C identifier)");
      c->add_flag("--float", options->single,
                  "Compute in single precision (float) instead of double (docs/export-c.md: accuracy)");
      c->footer(
          "The generated code is yours to use under any terms (see the exception in fuzzynav's LICENSE). "
          "docs/export-c.md shows how to call it from a microcontroller loop and a CMake project.\n"
          "Exit status: 0 written, 1 invalid input or an unwritable directory (nothing written), 2 usage "
          "error.");
      return [options] { return export_c_files(*options); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
