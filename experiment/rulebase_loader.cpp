// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/rulebase_loader.hpp"

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "fuzzy_engine/engine.hpp"
#include "dsl/rulebase.hpp"

namespace fuzzynav::experiment {
namespace {

dsl::Diagnostic error(const std::string& file, std::string message) {
  dsl::Diagnostic d;
  d.file = file;
  d.message = std::move(message);
  return d;
}

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

LoadedRulebase load_rulebase(const std::string& path) {
  LoadedRulebase result;
  result.path = path;
  result.format = extension_of(path);
  dsl::LoadResult loaded = dsl::load_rulebase(path);
  result.diagnostics = std::move(loaded.diagnostics);
  result.model = std::move(loaded.model);
  result.text = std::move(loaded.text);  // the bytes the model was read from, read once
  return result;
}

std::optional<LoadedRulebase> load_rulebase_or_report(const std::string& path, std::ostream& err,
                                                      bool compile_check) {
  LoadedRulebase loaded = load_rulebase(path);
  if (loaded.model && compile_check) {
    try {
      (void)fuzzy::compile(*loaded.model);
    } catch (const fuzzy::CompileError& e) {
      loaded.diagnostics.push_back(error(path, e.what()));
      loaded.model.reset();
    }
  }
  err << dsl::format(loaded.diagnostics);
  if (!loaded.model || dsl::has_errors(loaded.diagnostics)) return std::nullopt;
  return loaded;
}

}  // namespace fuzzynav::experiment
