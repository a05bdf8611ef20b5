#include "corpus.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

namespace fuzzynav::corpus {

std::vector<std::filesystem::path> rulebase_files(const std::filesystem::path& root) {
  std::vector<std::filesystem::path> files;
  for (const char* directory : {"fll", "fcl", "fis"}) {
    const auto folder = root / directory;
    if (!std::filesystem::exists(folder)) continue;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      const std::string extension = entry.path().extension().string();
      if (extension == ".fll" || extension == ".fcl" || extension == ".fis") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::filesystem::path reference_of(const std::filesystem::path& rulebase) {
  auto path = rulebase;
  path.replace_extension(".reference.csv");
  return path;
}

std::vector<std::vector<double>> input_rows(const fuzzy::EngineModel& model, std::size_t count) {
  std::mt19937_64 rng(20240611);
  std::vector<std::vector<double>> rows;
  const auto bounds = [](const fuzzy::InputVariable& in) {
    double lo = in.minimum, hi = in.maximum;
    if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) lo = -1.0, hi = 1.0;
    return std::pair{lo, hi};
  };
  for (double t : {0.0, 0.5, 1.0}) {
    std::vector<double> row;
    for (const auto& in : model.inputs) {
      const auto [lo, hi] = bounds(in);
      row.push_back(t == 1.0 ? hi : lo + t * (hi - lo));
    }
    rows.push_back(std::move(row));
  }
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<double> row;
    for (const auto& in : model.inputs) {
      const auto [lo, hi] = bounds(in);
      row.push_back(lo == hi ? lo : std::uniform_real_distribution<double>(lo, hi)(rng));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

Table read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  Table table;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::stringstream cells(line);
    std::string cell;
    std::vector<double> row;
    while (std::getline(cells, cell, ',')) {
      if (header)
        table.header.push_back(cell);
      else
        row.push_back(cell == "nan" || cell == "NaN" ? std::nan("") : std::stod(cell));
    }
    if (!header) table.rows.push_back(std::move(row));
    header = false;
  }
  return table;
}

void write_csv(const std::filesystem::path& path, const Table& table) {
  std::ofstream out(path);
  for (std::size_t i = 0; i < table.header.size(); ++i) out << (i ? "," : "") << table.header[i];
  out << "\n";
  char buffer[40];
  for (const auto& row : table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (std::isnan(row[i]))
        std::snprintf(buffer, sizeof buffer, "nan");
      else
        std::snprintf(buffer, sizeof buffer, "%.17g", row[i]);
      out << (i ? "," : "") << buffer;
    }
    out << "\n";
  }
}

}  // namespace fuzzynav::corpus
