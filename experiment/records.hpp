// SPDX-License-Identifier: GPL-3.0-or-later
// The records of an experiment (runs.jsonl, docs/benchmarks.md): the BARN score of a run, the key
// that identifies a run (world, controller, floor friction), shards, and the records read back,
// appended and sorted. What bench, bench-merge, sweep, bench-diff and tune share about runs.jsonl.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dsl/diagnostic.hpp"
#include "sim/run.hpp"

namespace fuzzynav::experiment {

// ---------------------------------------------------------------------------------------------
// Scoring

// A run succeeds when the robot reached the goal without a single collision (within the time
// limit: a run that reaches the goal ends there).
bool run_success(const sim::Metrics& metrics);
// The same from a record's fields.
bool run_success(bool reached_goal, std::string_view end_reason, long collisions);

// The BARN Challenge score: success * t_opt / clip(t, 2 t_opt, 8 t_opt), t the trip time and
// t_opt = optimal path length / nominal speed. A success scores between 1/8 (or less, for a trip
// longer than 8 t_opt) and 1/2 (a trip of at most 2 t_opt); a failure scores 0. With t_opt = 0
// (the start is in the goal disc) a success scores 1/2.
double barn_score(bool success, double trip_time_s, double t_opt_s);

// ---------------------------------------------------------------------------------------------
// Keys, hashes, shards

// Friction as written in keys and records: the shortest text that reads back to the same double.
std::string mu_text(double mu);
// "<world id>|<controller>|<mu>": what identifies a run in runs.jsonl, for --resume and merging.
std::string run_key(std::string_view world_id, std::string_view controller, double mu);

// 64-bit FNV-1a (Fowler, Noll, Vo), a stable hash: the same on every platform and run.
std::uint64_t fnv1a64(std::string_view text, std::uint64_t hash = 0xcbf29ce484222325ULL);
// A hash as 16 lower-case hex digits.
std::string hex16(std::uint64_t value);

// Whether a run belongs to shard `shard` of `shard_count` (1-based): its key's FNV-1a hash
// modulo shard_count is shard - 1. It depends on the run only, so the shards of a suite are the
// same whatever --jobs, the order of the runs, or other runs added to the suite.
bool in_shard(std::string_view key, unsigned shard, unsigned shard_count);

// The controller of a name in records ("kinematic", "dynamic"); nullopt for another.
std::optional<sim::ControllerKind> controller_kind(std::string_view name);

// The rank of a controller name in records and tables: kinematic, dynamic, then any other.
int controller_rank(std::string_view controller);

// ---------------------------------------------------------------------------------------------
// Records (runs.jsonl)

// A record read back: what the summaries use, and the line itself.
struct RunRecord {
  std::string world;
  std::size_t world_index = 0;
  std::string group;
  std::string generator;
  std::string difficulty;
  std::optional<std::uint64_t> seed;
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

// A record's line without the fields that depend on the wall clock (wall_time_s,
// real_time_factor, cpu_time_s), as compact JSON: two lines with the same text are the same run
// with the same results.
std::string comparable_record(std::string_view line);

struct RunsFile {
  std::vector<RunRecord> records;
  std::vector<dsl::Diagnostic> diagnostics;  // FILE:LINE: a line that is not a record, a conflict
  // Lines that repeat a run with the same results (wall-clock fields aside): kept once. Two
  // writers racing on one directory before it was locked could leave them (issue 19).
  std::size_t duplicates = 0;
  // A last line without its newline: a run cut short while being written (the bench was killed).
  // It is ignored; `complete_bytes` is where it starts, so an appender can cut it off.
  bool truncated_tail = false;
  std::uintmax_t complete_bytes = 0;
};

// Reads a runs.jsonl file (a missing file is an empty one). Every complete line must be a record;
// a run that appears twice must have the same results both times (then it is kept once).
RunsFile read_runs(const std::filesystem::path& file);

// Appends whole lines to runs.jsonl: each line is one write(2) on a file opened with O_APPEND,
// so a kill leaves at most one truncated last line. Not thread-safe: one writer.
class RunsAppender {
 public:
  // Opens (creates) the file; cuts it to `keep_bytes` first when given (dropping a truncated
  // tail). Throws sim::OutputError naming the file.
  explicit RunsAppender(const std::filesystem::path& file,
                        std::optional<std::uintmax_t> keep_bytes = std::nullopt);
  ~RunsAppender();
  RunsAppender(const RunsAppender&) = delete;
  RunsAppender& operator=(const RunsAppender&) = delete;
  void append(std::string_view line);  // adds the newline; throws sim::OutputError
  void sync();                         // fsync: the lines are on disk

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

// Sorted for summaries and merged files: by world index, then controller (kinematic first),
// then friction (highest first).
void sort_records(std::vector<RunRecord>& records);

// The lines of the records, each with its newline (runs.jsonl's content).
std::string records_text(const std::vector<RunRecord>& records);

}  // namespace fuzzynav::experiment
