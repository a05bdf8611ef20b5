// SPDX-License-Identifier: GPL-3.0-or-later
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/output.hpp"

using namespace fuzzynav::sim;
namespace fs = std::filesystem;

namespace {
fs::path fresh_directory(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("fuzzynav_test_output_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}
}  // namespace

TEST_CASE("an atomic file appears only on commit", "[output]") {
  const fs::path dir = fresh_directory("commit");
  const fs::path target = dir / "a.txt";
  {
    AtomicFile file(target);
    file.stream() << "hello";
    CHECK_FALSE(fs::exists(target));
    file.commit();
  }
  CHECK(slurp(target) == "hello");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);  // no temporary left
}

TEST_CASE("an abandoned atomic file leaves an existing target untouched", "[output]") {
  const fs::path dir = fresh_directory("abandon");
  const fs::path target = dir / "a.txt";
  write_file_atomic(target, "old");
  {
    AtomicFile file(target);
    file.stream() << "new, half written";
  }  // no commit: as if the run failed
  CHECK(slurp(target) == "old");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
}

TEST_CASE("writing into a missing directory fails with the file's name", "[output]") {
  const fs::path target = fresh_directory("missing") / "no" / "such" / "a.txt";
  REQUIRE_THROWS_AS(write_file_atomic(target, "x"), OutputError);
  try {
    write_file_atomic(target, "x");
  } catch (const OutputError& e) {
    CHECK(std::string(e.what()).find("a.txt") != std::string::npos);
  }
}

TEST_CASE("ensure_directory creates parents and rejects a file in the way", "[output]") {
  const fs::path dir = fresh_directory("ensure");
  ensure_directory(dir / "x" / "y");
  CHECK(fs::is_directory(dir / "x" / "y"));
  write_file_atomic(dir / "file", "");
  CHECK_THROWS_AS(ensure_directory(dir / "file"), OutputError);
}
