// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav convert IN OUT: converts a rulebase between FLL, JSON, .fis and FCL (formats from the
// extensions). A conversion the output format cannot express exactly is refused, naming what
// would be lost; the output is written to a temporary file and renamed, so a failed run leaves
// no partial file and an existing OUT untouched.
#include <CLI/App.hpp>

#include <iostream>
#include <memory>
#include <string>

#include "apps/command.hpp"
#include "dsl/rulebase.hpp"
#include "sim/output.hpp"

namespace fuzzynav::app {
namespace {

struct ConvertOptions {
  std::string input;
  std::string output;
};

dsl::Format format_of(const std::string& file) {
  const auto format = dsl::format_from_extension(file);
  if (!format)
    throw UsageError{"cannot tell the format of '" + file +
                     "' from its extension (expected .fll, .json, .fis or .fcl)"};
  return *format;
}

int convert(const ConvertOptions& options) {
  const dsl::Format from = format_of(options.input);
  const dsl::Format to = format_of(options.output);
  dsl::LoadResult loaded = dsl::load_rulebase(options.input, from);
  std::cerr << dsl::format(loaded.diagnostics);
  if (!loaded.model) {
    std::cerr << "fuzzynav convert: error: " << options.input
              << " is not a valid rulebase; nothing written\n";
    return kFailure;
  }
  dsl::WriteResult written = dsl::write_rulebase(*loaded.model, to);
  for (dsl::Diagnostic& d : written.diagnostics) d.file = options.output;
  std::cerr << dsl::format(written.diagnostics);
  if (!written.text) {
    std::cerr << "fuzzynav convert: error: refusing to convert " << options.input << " ("
              << dsl::name_of(from) << ") to " << options.output << " (" << dsl::name_of(to)
              << "): the conversion would lose what is "
              << "named above; nothing written\n";
    return kFailure;
  }
  try {
    sim::write_file_atomic(options.output, *written.text);
  } catch (const sim::OutputError& e) {
    std::cerr << "fuzzynav convert: error: " << e.what() << "\n";
    return kFailure;
  }
  std::cout << options.input << " (" << dsl::name_of(from) << ") -> " << options.output << " ("
            << dsl::name_of(to) << ")\n";
  return kSuccess;
}

Runner setup_convert(CLI::App& sub) {
  auto options = std::make_shared<ConvertOptions>();
  sub.add_option("IN", options->input, "Rulebase to read (.fll, .json, .fis, .fcl)")->required();
  sub.add_option("OUT", options->output, "Rulebase to write (.fll, .json, .fis, .fcl)")->required();
  sub.footer(
      "The formats come from the extensions. Exit status: 0 converted, 1 invalid input or a lossy "
      "conversion (nothing written), 2 usage error.");
  return [options] { return convert(*options); };
}

const CommandRegistration registration{Command{
    "convert", "Convert a rulebase between FLL, JSON, .fis and FCL (refuses what the target cannot express)",
    11, setup_convert}};

}  // namespace
}  // namespace fuzzynav::app
