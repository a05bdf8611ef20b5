// SPDX-License-Identifier: GPL-3.0-or-later
#include "export_c/benchmark.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <vector>

#include "export_c/export_c.hpp"
#include "fuzzy_engine/engine.hpp"

extern char** environ;

namespace fuzzynav::export_c {
namespace {

namespace fs = std::filesystem;

double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e9 + static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Runs argv (no shell), its stdout and stderr into `log`; the exit status, or -1 if it did not
// start or ended by a signal.
int run(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log_path = log.string();
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& file, std::size_t limit) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  if (s.size() > limit) s = s.substr(0, limit) + "\n[...]";
  return s;
}

// A scratch directory of its own, removed with everything in it.
struct Scratch {
  fs::path dir;
  // mkdtemp: a fresh directory only this process can use (mode 0700, a name no one could have
  // taken before), so nobody else can place or swap the library that is compiled and loaded.
  Scratch() {
    std::string pattern = (fs::temp_directory_path() / "fuzzynav_bench_c_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw CBenchmarkError("cannot create a scratch directory in " + fs::temp_directory_path().string() +
                            ": " + std::strerror(errno));
    dir = pattern;
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

std::string find_compiler(const std::string& requested, const fs::path& scratch) {
  std::vector<std::string> candidates;
  if (!requested.empty()) {
    candidates.push_back(requested);
  } else {
    if (const char* cc = std::getenv("CC"); cc != nullptr && *cc != '\0') candidates.push_back(cc);
    candidates.insert(candidates.end(), {"cc", "gcc", "clang"});
  }
  for (const std::string& c : candidates)
    if (run({c, "--version"}, scratch / "version.log") == 0) return c;
  throw CBenchmarkError(requested.empty() ? "no C compiler found (tried $CC, cc, gcc, clang): set CC"
                                          : "the C compiler '" + requested + "' does not run");
}

// The functions the shared object adds around the export, so that the timed loop over a batch
// runs in C (no call through a pointer per evaluation) and the state's size stays the C's.
constexpr const char* kWrapper =
    "#include <stdlib.h>\n"
    "#include \"fzbench.h\"\n"
    "void *fzbench_bench_new(void);\n"
    "void fzbench_bench_free(void *state);\n"
    "int fzbench_bench_run(void *state, const double *inputs, double *outputs, long count);\n"
    "void *fzbench_bench_new(void)\n{\n"
    "  fzbench_state *s = (fzbench_state *)malloc(sizeof *s);\n"
    "  if (s != NULL) fzbench_init(s);\n"
    "  return s;\n}\n"
    "void fzbench_bench_free(void *state) { free(state); }\n"
    "int fzbench_bench_run(void *state, const double *inputs, double *outputs, long count)\n{\n"
    "  long k;\n  int status = 0;\n"
    "  for (k = 0; k < count; ++k)\n"
    "    status |= fzbench_evaluate_state((fzbench_state *)state, inputs + k * FZBENCH_INPUT_COUNT,\n"
    "                                     outputs + k * FZBENCH_OUTPUT_COUNT);\n"
    "  return status;\n}\n";

struct Library {
  void* handle = nullptr;
  explicit Library(const fs::path& file) {
    handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      throw CBenchmarkError("cannot load the compiled export: " + std::string(why ? why : "dlopen failed"));
    }
  }
  ~Library() { dlclose(handle); }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  template <typename F>
  F symbol(const char* name) const {
    void* p = dlsym(handle, name);
    if (p == nullptr) throw CBenchmarkError(std::string("the compiled export lacks ") + name);
    return reinterpret_cast<F>(p);
  }
};

}  // namespace

CBenchmarkRecord benchmark_exported_c(const fuzzy::EngineModel& model, const CBenchmarkOptions& options) {
  CBenchmarkRecord record;
  Options export_options;
  export_options.name = "fzbench";
  export_options.source_file = model.name;
  export_options.generator = "fuzzynav bench-engine --c";
  const CFiles files = generate(model, export_options);  // ExportError, fuzzy::CompileError
  const fuzzy::Engine engine = fuzzy::compile(model);
  fuzzy::Workspace workspace(engine);

  const Scratch scratch;
  record.compiler = find_compiler(options.compiler, scratch.dir);
  std::ofstream(scratch.dir / files.header_name, std::ios::binary) << files.header;
  std::ofstream(scratch.dir / files.source_name, std::ios::binary) << files.source;
  std::ofstream(scratch.dir / "fzbench_bench.c", std::ios::binary) << kWrapper;
  const fs::path object = scratch.dir / "fzbench.so";
  const std::vector<std::string> argv{record.compiler,
                                      "-std=c99",
                                      "-O2",
                                      "-fPIC",
                                      "-shared",
                                      "-o",
                                      object.string(),
                                      (scratch.dir / files.source_name).string(),
                                      (scratch.dir / "fzbench_bench.c").string(),
                                      "-lm"};
  if (run(argv, scratch.dir / "cc.log") != 0)
    throw CBenchmarkError("'" + record.compiler + " -std=c99 -O2 -fPIC -shared' failed on the export:\n" +
                          slurp(scratch.dir / "cc.log", 4000));
  record.compiler += " -std=c99 -O2";
  const Library library(object);
  using New = void* (*)();
  using Free = void (*)(void*);
  using Run = int (*)(void*, const double*, double*, long);
  const auto c_new = library.symbol<New>("fzbench_bench_new");
  const auto c_free = library.symbol<Free>("fzbench_bench_free");
  const auto c_run = library.symbol<Run>("fzbench_bench_run");
  void* state = c_new();
  if (state == nullptr) throw CBenchmarkError("out of memory");
  struct FreeState {
    Free f;
    void* s;
    ~FreeState() { f(s); }
  } free_state{c_free, state};

  // The inputs as fuzzy::benchmark_against_fuzzylite draws them (the same seed gives the same).
  const std::size_t inputs = engine.input_count(), outputs = engine.output_count();
  std::mt19937_64 rng(options.seed);
  const auto n = static_cast<std::size_t>(std::max<long>(1, options.evaluations));
  record.evaluations = static_cast<long>(n);
  std::vector<double> x(n * inputs);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < inputs; ++i) {
      double lo = model.inputs[i].minimum, hi = model.inputs[i].maximum;
      if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) lo = -1.0, hi = 1.0;
      x[k * inputs + i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
  std::vector<double> c_out(n * outputs), native_out(n * outputs);

  // Batches sized as bench-engine's (a native batch >= 50 us, at least five batches), from an
  // untimed warm-up of the engine (its workspace reset after).
  constexpr double kBatchNs = 50'000.0;
  const auto min_batch = static_cast<std::size_t>(std::max<long>(1, options.batch));
  std::size_t batch = min_batch;
  {
    const std::size_t warm = std::min<std::size_t>(n, 2048);
    const double w0 = thread_cpu_ns();
    for (std::size_t k = 0; k < warm; ++k)
      fuzzy::evaluate(engine, std::span<const double>(x.data() + k * inputs, inputs), workspace,
                      std::span<double>(native_out.data() + k * outputs, outputs));
    const double per_eval = (thread_cpu_ns() - w0) / static_cast<double>(warm);
    workspace.reset();
    if (per_eval > 0) batch = std::max(batch, static_cast<std::size_t>(std::ceil(kBatchNs / per_eval)));
    batch = std::min(batch, std::max<std::size_t>(min_batch, n / 5));
  }
  record.batch = static_cast<long>(batch);

  using Clock = std::chrono::steady_clock;
  std::vector<double> c_ns, native_ns, c_wall, native_wall;
  for (std::size_t begin = 0; begin < n; begin += batch) {
    const std::size_t end = std::min(n, begin + batch);
    const double count = static_cast<double>(end - begin);
    const double c0 = thread_cpu_ns();
    const auto t0 = Clock::now();
    (void)c_run(state, x.data() + begin * inputs, c_out.data() + begin * outputs,
                static_cast<long>(end - begin));
    const auto t1 = Clock::now();
    const double c1 = thread_cpu_ns();
    for (std::size_t k = begin; k < end; ++k)
      fuzzy::evaluate(engine, std::span<const double>(x.data() + k * inputs, inputs), workspace,
                      std::span<double>(native_out.data() + k * outputs, outputs));
    const auto t2 = Clock::now();
    const double c2 = thread_cpu_ns();
    c_ns.push_back((c1 - c0) / count);
    native_ns.push_back((c2 - c1) / count);
    c_wall.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / count);
    native_wall.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / count);
  }
  for (std::size_t k = 0; k < n * outputs; ++k) {
    const double a = c_out[k], b = native_out[k];
    if (std::isnan(a) || std::isnan(b)) {
      record.nan_mismatches += std::isnan(a) != std::isnan(b);
      continue;
    }
    record.max_abs_diff = std::max(record.max_abs_diff, a == b ? 0.0 : std::fabs(a - b));
  }
  record.c_ns = median(c_ns);
  record.native_ns = median(native_ns);
  record.c_wall_ns = median(c_wall);
  record.native_wall_ns = median(native_wall);
  record.speedup_vs_native = record.c_ns > 0 ? record.native_ns / record.c_ns : 0.0;
  return record;
}

}  // namespace fuzzynav::export_c
