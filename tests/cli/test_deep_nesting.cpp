// SPDX-License-Identifier: GPL-3.0-or-later
// Every command that reads JSON, fed 100 000 levels of nesting (issue 10 follow-up): each must
// refuse the file with exit status 1, naming it and the depth limit, without a signal, quickly
// and in bounded memory. Before the shared reader (common/detail/json.hpp), `drive --vehicle`
// died of a stack overflow in nlohmann's dump() and `test-mf` grew to 3 GB and crashed (docs/
// architecture.md).
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/limits.hpp"
#include "run.hpp"

namespace fs = std::filesystem;
using fuzzynav::test::fuzzynav_path;
using fuzzynav::test::source_dir;

namespace {

constexpr int kDepth = 100'000;

// A bound far above what refusing a 200 kB file needs (about 25 MB; sanitizer builds about 3x),
// and far below what the old test-mf reader reached on these files (3 GB, then a crash).
constexpr long kMaxResidentKiB = 512 * 1024;
// CPU seconds a command may take before the kernel stops it (SIGXCPU fails the test); the
// refusals take milliseconds, the old test-mf reader 13 to 40 s.
constexpr rlim_t kCpuSeconds = 30;

struct Outcome {
  int exit_code = -1;
  int signal = 0;
  long max_resident_kib = 0;
  std::string err;
};

// Runs fuzzynav in the source tree with stdout discarded and stderr kept, under a CPU limit,
// and reports its peak resident memory (wait4's ru_maxrss). run.hpp's helper cannot do the last
// two, so this file forks on its own.
Outcome run_measured(const std::vector<std::string>& args, const fs::path& err_file) {
  std::vector<std::string> storage{fuzzynav_path()};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (null < 0 || err < 0 || ::chdir(source_dir().c_str()) != 0) ::_exit(127);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(err, 2);
    const rlimit cpu{kCpuSeconds, kCpuSeconds};
    ::setrlimit(RLIMIT_CPU, &cpu);
    ::execv(storage[0].c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  REQUIRE(::wait4(pid, &status, 0, &usage) == pid);
  Outcome outcome;
  if (WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  outcome.max_resident_kib = usage.ru_maxrss;  // KiB on Linux
  std::ifstream in(err_file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  outcome.err = text.str();
  return outcome;
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

std::string nested() { return std::string(kDepth, '[') + std::string(kDepth, ']'); }

fs::path fresh_directory() {
  const fs::path dir =
      fs::temp_directory_path() / ("fuzzynav_test_deep_nesting_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The refusal every command must give: exit 1 without a signal, the file named at the line and
// column of the first level beyond the limit, the limit named, and no crash text.
void check_refused(const Outcome& r, const fs::path& file, int line) {
  INFO("stderr: " << r.err.substr(0, 2000));
  CHECK(r.signal == 0);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find(file.string() + ":" + std::to_string(line) + ":") != std::string::npos);
  CHECK(r.err.find("JSON nested deeper than " + std::to_string(fuzzynav::common::kMaxJsonDepth) +
                   " levels (the limit)") != std::string::npos);
  CHECK(r.err.find("Sanitizer") == std::string::npos);
  CHECK(r.err.find("terminate called") == std::string::npos);
  CHECK(r.max_resident_kib < kMaxResidentKiB);
}

}  // namespace

TEST_CASE("deep nesting: every JSON reader refuses 100000 levels with exit 1, naming the file and limit",
          "[cli][deep-nesting]") {
  const fs::path work = fresh_directory();
  const fs::path out = work / "out";
  const fs::path err = work / "stderr.txt";
  const std::string rulebase = source_dir() + "/rulebases/rodic_mester.fll";

  // Each file puts the nesting where its reader would walk or print it; the second line holds it.
  struct Case {
    std::string name;
    std::string file_name;
    std::string text;
    std::vector<std::string> args;  // "FILE" stands for the file
  };
  const std::vector<Case> cases = {
      {"validate a JSON rulebase", "rulebase.json", "{\n\"inputs\": " + nested() + "}", {"validate", "FILE"}},
      {"convert a JSON rulebase",
       "rulebase.json",
       "{\"name\": \"x\",\n\"properties\": {\"a\": " + nested() + "}}",
       {"convert", "FILE", (out / "x.fll").string()}},
      {"run a scenario",
       "scenario.json",
       "{\"start\": {\"x\": 0, \"y\": 0},\n\"metadata\": " + nested() + "}",
       {"run", "FILE", "--out", out.string()}},
      {"drive --vehicle",
       "vehicle.json",
       "{\"integration\":\n{\"integrator\": " + nested() + "}}",
       {"drive", "FILE", "--wheels", "10,10", "--time", "0.2", "--out", out.string()}},
      {"generate --vehicle",
       "vehicle.json",
       "{\"geometry\":\n{\"wheel_radius\": " + nested() + "}}",
       {"generate", "room", "--seed", "1", "--vehicle", "FILE", "-o", (out / "world.json").string()}},
      {"test-mf expectations",
       "expect.json",
       "{\"cases\":\n" + nested() + "}",
       {"test-mf", rulebase, "FILE"}},
      {"bench on a suite",
       "suite.json",
       "{\"name\": \"deep\",\n\"groups\": " + nested() + "}",
       {"bench", "FILE", "--jobs", "1", "--quiet", "--out", out.string()}},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      const fs::path file = work / c.file_name;
      write_text(file, c.text);
      std::vector<std::string> args = c.args;
      for (std::string& a : args)
        if (a == "FILE") a = file.string();
      const Outcome r = run_measured(args, err);
      check_refused(r, file, 2);
      CHECK_FALSE(fs::exists(out / "trace.csv"));
      CHECK_FALSE(fs::exists(out / "world.json"));
      CHECK_FALSE(fs::exists(out / "x.fll"));
    }
  }
  fs::remove_all(work);
}

TEST_CASE("deep nesting: bench-merge refuses a bench.json or a runs.jsonl line nested 100000 deep",
          "[cli][deep-nesting]") {
  const fs::path work = fresh_directory();
  const fs::path err = work / "stderr.txt";
  const fs::path a = work / "a", b = work / "b", out = work / "merged";
  fs::create_directories(a);
  fs::create_directories(b);
  // A manifest with every field bench writes (apps/cmd_bench.cpp, read_manifest).
  const std::string manifest =
      R"({"suite": "s.json", "suite_name": "s", "suite_fingerprint": "0", "inputs_fingerprint": "0",
          "rulebase": "r.fll", "engine": "native", "controllers": ["kinematic"], "mu": [0.5], "shard": null})";

  SECTION("bench.json") {
    write_text(a / "bench.json", "{\"suite\": \"s.json\",\n\"extra\": " + nested() + "}");
    write_text(a / "runs.jsonl", "");
    write_text(b / "bench.json", manifest);
    write_text(b / "runs.jsonl", "");
    const Outcome r = run_measured({"bench-merge", a.string(), b.string(), "--out", out.string()}, err);
    check_refused(r, a / "bench.json", 2);
  }
  SECTION("runs.jsonl") {
    write_text(a / "bench.json", manifest);
    write_text(a / "runs.jsonl", "\n{\"world\": " + nested() + "}\n");  // line 2 (an empty line is skipped)
    write_text(b / "bench.json", manifest);
    write_text(b / "runs.jsonl", "");
    const Outcome r = run_measured({"bench-merge", a.string(), b.string(), "--out", out.string()}, err);
    check_refused(r, a / "runs.jsonl", 2);
  }
  CHECK_FALSE(fs::exists(out / "runs.jsonl"));
  fs::remove_all(work);
}
