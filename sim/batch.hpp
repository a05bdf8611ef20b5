// The batch runner of `fuzzynav bench` (docs/benchmarks.md): every world x controller x floor
// friction of a suite, on several threads, each run scored as the BARN Challenge scores it; the
// runs.jsonl records (one JSON object per line) and what is computed from them (summary.json,
// summary.md); shards, resumption and merging.
//
// Determinism: a run reads only const shared objects (the world's scenario, the vehicle, the
// navigator's prototype) and owns everything it changes (sim/run.hpp), so its metrics depend
// only on its inputs, never on the thread that ran it, the number of threads or the shard. The
// summaries sort the records first, so they are the same bytes for the same set of runs.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dsl/diagnostic.hpp"
#include "fuzzy_engine/evaluator.hpp"
#include "sim/run.hpp"
#include "sim/suite.hpp"
#include "vehicle/params.hpp"

namespace fuzzynav::sim {

// ---------------------------------------------------------------------------------------------
// Scoring

// A run succeeds when the robot reached the goal without a single collision (within the time
// limit: a run that reaches the goal ends there).
bool run_success(const Metrics& metrics);

// The BARN Challenge score: success * t_opt / clip(t, 2 t_opt, 8 t_opt), t the trip time and
// t_opt = optimal path length / nominal speed. A success scores between 1/8 (or less, for a trip
// longer than 8 t_opt) and 1/2 (a trip of at most 2 t_opt); a failure scores 0. With t_opt = 0
// (the start is in the goal disc) a success scores 1/2.
double barn_score(bool success, double trip_time_s, double t_opt_s);

// ---------------------------------------------------------------------------------------------
// Runs

struct BatchRun {
  std::size_t world = 0;  // index into the worlds
  ControllerKind controller = ControllerKind::Dynamic;
  double mu = 0.75;
  std::string key;  // run_key(...)
};

// Friction as written in keys and records: the shortest text that reads back to the same double.
std::string mu_text(double mu);
// "<world id>|<controller>|<mu>": what identifies a run in runs.jsonl, for --resume and merging.
std::string run_key(std::string_view world_id, std::string_view controller, double mu);

// Every world x controller x mu, world by world (controllers, then mu, in the given order).
std::vector<BatchRun> plan_runs(std::span<const SuiteWorld> worlds,
                                std::span<const ControllerKind> controllers, std::span<const double> mu);

// 64-bit FNV-1a (Fowler, Noll, Vo), a stable hash: the same on every platform and run.
std::uint64_t fnv1a64(std::string_view text, std::uint64_t hash = 0xcbf29ce484222325ULL);

// Whether a run belongs to shard `shard` of `shard_count` (1-based): its key's FNV-1a hash
// modulo shard_count is shard - 1. It depends on the run only, so the shards of a suite are the
// same whatever --jobs, the order of the runs, or other runs added to the suite.
bool in_shard(std::string_view key, unsigned shard, unsigned shard_count);

// What every run of a bench shares (const; must outlive the runs).
struct BatchContext {
  const vehicle::Params* vehicle = nullptr;
  const fuzzy::Evaluator* navigator = nullptr;  // the rulebase's evaluator, a prototype: each run clones it
  const nav::Navigator* navigation = nullptr;   // the compiled navigator
  EngineKind engine = EngineKind::Native;
  double nominal_speed = kNominalSpeed;
  // The inputs a run's metrics depend on besides the world (the rulebase file's text, the
  // vehicle parameters, ...): hashed into every run's fingerprint.
  std::string fingerprint_inputs;
};

// The scenario a run simulates: the world's, with the controller, engine and floor friction
// (apply_mu_override) of the run.
Scenario run_scenario(const SuiteWorld& world, const BatchRun& run, const BatchContext& context);

// A hash of everything the run's metrics depend on (its scenario, the context's inputs, the
// nominal speed and optimal path of its score), as 16 hex digits: a record with the same key and
// fingerprint is the same run.
std::string run_fingerprint(const SuiteWorld& world, const BatchRun& run, const BatchContext& context);

// One run, start to end (with its trace when `trace`).
RunResult run_one(const SuiteWorld& world, const BatchRun& run, const BatchContext& context,
                  bool trace = false);

// Runs `runs` on `threads` threads (at least one). `done(i, result)` is called for runs[i] on
// the calling thread only (one writer), in the order the runs finish. A run that throws stops
// the batch: the runs under way finish, no new one starts, and the exception is rethrown here.
// Setting `*stop` also stops it (no exception).
void run_batch(std::span<const SuiteWorld> worlds, std::span<const BatchRun> runs,
               const BatchContext& context, unsigned threads,
               const std::function<void(std::size_t, const RunResult&)>& done,
               const std::atomic<bool>* stop = nullptr);

// ---------------------------------------------------------------------------------------------
// Records (runs.jsonl)

// The JSON line of a finished run (no newline): world, world_index, group, generator,
// difficulty, seed, controller, mu, success, score, optimal_path_length_m, nominal_speed_mps,
// t_opt_s, every metric of metrics.json (sim::metric_fields, flattened), fingerprint.
std::string run_record_line(const SuiteWorld& world, const BatchRun& run, const Metrics& metrics,
                            const BatchContext& context);

// A record read back: what the summaries use, and the line itself.
struct RunRecord {
  std::string world;
  std::size_t world_index = 0;
  std::string group;
  std::string generator;
  std::string difficulty;
  std::string controller;
  double mu = 0.0;
  bool success = false;
  double score = 0.0;
  bool reached_goal = false;
  std::string end_reason;
  long collisions = 0;
  std::optional<double> trip_time_s;
  double final_distance_to_target_m = 0.0;
  std::string fingerprint;
  std::string line;  // as read, without the newline

  std::string key() const { return run_key(world, controller, mu); }
};

// Parses one line; nullopt and a reason when it is not a run record.
std::optional<RunRecord> parse_run_record(std::string_view line, std::string& error);

struct RunsFile {
  std::vector<RunRecord> records;
  std::vector<dsl::Diagnostic> diagnostics;  // FILE:LINE: a line that is not a record, a repeated run
  // A last line without its newline: a run cut short while being written (the bench was killed).
  // It is ignored; `complete_bytes` is where it starts, so an appender can cut it off.
  bool truncated_tail = false;
  std::uintmax_t complete_bytes = 0;
};

// Reads a runs.jsonl file (a missing file is an empty one). Every complete line must be a record
// and every key appear once.
RunsFile read_runs(const std::filesystem::path& file);

// Appends whole lines to runs.jsonl: each line is one write(2) on a file opened with O_APPEND,
// so a kill leaves at most one truncated last line. Not thread-safe: one writer.
class RunsAppender {
 public:
  // Opens (creates) the file; cuts it to `keep_bytes` first when given (dropping a truncated
  // tail). Throws OutputError naming the file.
  explicit RunsAppender(const std::filesystem::path& file,
                        std::optional<std::uintmax_t> keep_bytes = std::nullopt);
  ~RunsAppender();
  RunsAppender(const RunsAppender&) = delete;
  RunsAppender& operator=(const RunsAppender&) = delete;
  void append(std::string_view line);  // adds the newline; throws OutputError
  void sync();                         // fsync: the lines are on disk

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

// Sorted for summaries and merged files: by world index, then controller (kinematic first),
// then friction (highest first).
void sort_records(std::vector<RunRecord>& records);

// ---------------------------------------------------------------------------------------------
// Summaries

struct SummaryInfo {
  std::string suite;  // the suite's name
  double nominal_speed = kNominalSpeed;
};

// The worlds with the lowest mean score over their runs (ties: fewer goals reached, then the
// larger mean final distance to the target, then suite order), at most `count`.
struct WorldRanking {
  std::string world;
  std::size_t world_index = 0;
  double mean_score = 0.0;
  int runs = 0;
  int successes = 0;
};
std::vector<WorldRanking> worst_worlds(std::span<const RunRecord> sorted_records, std::size_t count);

// summary.json: per controller x mu: success, collision, timeout, stuck and diverged rates,
// mean score, trip-time statistics (runs that reached the goal), and the same per difficulty
// and per generator; then the worst worlds. Deterministic for a set of records (wall-clock
// fields are not in it).
std::string summary_json(std::span<const RunRecord> sorted_records, const SummaryInfo& info);
// summary.md: the same as Markdown tables.
std::string summary_markdown(std::span<const RunRecord> sorted_records, const SummaryInfo& info);

}  // namespace fuzzynav::sim
