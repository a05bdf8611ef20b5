#include "sim/batch.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/detail/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"
#include "sim/output.hpp"
#include "sim/run_output.hpp"

namespace fuzzynav::sim {

using Json = nlohmann::ordered_json;

bool run_success(const Metrics& m) {
  return m.reached_goal && m.end_reason == EndReason::GoalReached && m.collisions == 0;
}

double barn_score(bool success, double trip_time_s, double t_opt_s) {
  if (!success) return 0.0;
  if (!(t_opt_s > 0.0)) return 0.5;
  return t_opt_s / std::clamp(trip_time_s, 2.0 * t_opt_s, 8.0 * t_opt_s);
}

std::string mu_text(double mu) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, mu);
  return std::string(buffer, result.ptr);
}

std::string run_key(std::string_view world_id, std::string_view controller, double mu) {
  return std::string(world_id) + "|" + std::string(controller) + "|" + mu_text(mu);
}

std::vector<BatchRun> plan_runs(std::span<const SuiteWorld> worlds,
                                std::span<const ControllerKind> controllers, std::span<const double> mu) {
  std::vector<BatchRun> runs;
  for (std::size_t w = 0; w < worlds.size(); ++w)
    for (ControllerKind controller : controllers)
      for (double m : mu) runs.push_back({w, controller, m, run_key(worlds[w].id, name_of(controller), m)});
  return runs;
}

std::uint64_t fnv1a64(std::string_view text, std::uint64_t hash) {
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

bool in_shard(std::string_view key, unsigned shard, unsigned shard_count) {
  if (shard_count <= 1) return true;
  return fnv1a64(key) % shard_count == shard - 1;
}

Scenario run_scenario(const SuiteWorld& world, const BatchRun& run, const BatchContext& context) {
  Scenario scenario = world.scenario;
  scenario.controller = run.controller;
  scenario.engine = context.engine;
  apply_mu_override(scenario, run.mu);
  return scenario;
}

namespace {

std::string hex(std::uint64_t value) {
  char buffer[17];
  for (int i = 15; i >= 0; --i) {
    buffer[i] = "0123456789abcdef"[value & 0xf];
    value >>= 4;
  }
  buffer[16] = '\0';
  return buffer;
}

double t_opt_of(const SuiteWorld& world, const BatchContext& context) {
  return world.optimal_path_length_m / context.nominal_speed;
}

}  // namespace

std::string run_fingerprint(const SuiteWorld& world, const BatchRun& run, const BatchContext& context) {
  Scenario scenario = run_scenario(world, run, context);
  scenario.rulebase.clear();  // the files' contents are in fingerprint_inputs, their paths do not matter
  scenario.vehicle.clear();
  scenario.navigator.clear();
  std::uint64_t hash = fnv1a64(to_json_text(scenario));
  hash = fnv1a64(context.fingerprint_inputs, hash);
  hash = fnv1a64(mu_text(context.nominal_speed) + "|" + mu_text(world.optimal_path_length_m), hash);
  return hex(hash);
}

RunResult run_one(const SuiteWorld& world, const BatchRun& run, const BatchContext& context, bool trace) {
  const Scenario scenario = run_scenario(world, run, context);
  const World geometry(scenario);
  RunSetup setup;
  setup.scenario = &scenario;
  setup.world = &geometry;
  setup.vehicle = context.vehicle;
  setup.navigator = context.navigator;
  setup.navigation = context.navigation;
  RunOptions options;
  options.record_trace = trace;
  options.regions = regions_from_metadata(scenario);
  return sim::run(setup, options);
}

void run_batch(std::span<const SuiteWorld> worlds, std::span<const BatchRun> runs,
               const BatchContext& context, unsigned threads,
               const std::function<void(std::size_t, const RunResult&)>& done,
               const std::atomic<bool>* stop) {
  struct Finished {
    std::size_t index;
    RunResult result;
  };
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<Finished> finished;
  std::exception_ptr failure;
  std::atomic<bool> abort{false};
  std::atomic<std::size_t> next{0};
  unsigned running = 0;

  auto worker = [&] {
    for (;;) {
      if (abort || (stop && *stop)) break;
      const std::size_t i = next++;
      if (i >= runs.size()) break;
      try {
        RunResult result = run_one(worlds[runs[i].world], runs[i], context, false);
        const std::lock_guard lock(mutex);
        finished.push_back({i, std::move(result)});
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        abort = true;
      }
      ready.notify_one();
    }
    const std::lock_guard lock(mutex);
    --running;
    ready.notify_one();
  };

  const unsigned count =
      std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(runs.size(), 1))));
  std::vector<std::thread> pool;
  running = count;
  for (unsigned t = 0; t < count; ++t) pool.emplace_back(worker);
  // The calling thread is the one writer: it hands each finished run to `done`.
  std::exception_ptr writer_failure;
  for (;;) {
    std::unique_lock lock(mutex);
    ready.wait(lock, [&] { return !finished.empty() || running == 0; });
    if (finished.empty() && running == 0) break;
    Finished item = std::move(finished.front());
    finished.pop_front();
    lock.unlock();
    if (writer_failure) continue;  // drain without writing once the writer failed
    try {
      done(item.index, item.result);
    } catch (...) {
      writer_failure = std::current_exception();
      abort = true;
    }
  }
  for (std::thread& t : pool) t.join();
  if (writer_failure) std::rethrow_exception(writer_failure);
  if (failure) std::rethrow_exception(failure);
}

// ---------------------------------------------------------------------------------------------

namespace {

Json metric_json(const MetricValue& value) {
  return std::visit(
      [](const auto& v) -> Json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::nullptr_t>)
          return nullptr;
        else
          return v;
      },
      value);
}

Json number_or_null(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

}  // namespace

std::string run_record_line(const SuiteWorld& world, const BatchRun& run, const Metrics& metrics,
                            const BatchContext& context) {
  const double t_opt = t_opt_of(world, context);
  const bool success = run_success(metrics);
  Json line = Json::object();
  line["world"] = world.id;
  line["world_index"] = world.index;
  line["group"] = world.group;
  line["generator"] = world.generator;
  line["difficulty"] = world.difficulty;
  line["seed"] = world.seed ? Json(*world.seed) : Json(nullptr);
  line["controller"] = std::string(name_of(run.controller));
  line["mu"] = run.mu;
  line["success"] = success;
  line["score"] = barn_score(success, metrics.trip_time_s, t_opt);
  line["optimal_path_length_m"] = world.optimal_path_length_m;
  line["nominal_speed_mps"] = context.nominal_speed;
  line["t_opt_s"] = number_or_null(t_opt);
  for (const MetricField& field : metric_fields(metrics)) {
    if (field.name == "controller") continue;  // already there
    line[field.name] = metric_json(field.value);
  }
  line["fingerprint"] = run_fingerprint(world, run, context);
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::optional<RunRecord> parse_run_record(std::string_view text, std::string& error) {
  // The shared front end: a line nested deeper than common::kMaxJsonDepth is refused before
  // nlohmann-json parses it (each line is a document of its own).
  auto parsed = common::detail::parse_json<Json>(text, "");
  if (!parsed.ok()) {
    error = parsed.error->message;
    return std::nullopt;
  }
  const Json& json = *parsed.document;
  if (!json.is_object()) {
    error = "not a run record (a JSON object)";
    return std::nullopt;
  }
  RunRecord r;
  auto missing = [&](const char* name, const char* what) {
    error = std::string("not a run record: \"") + name + "\" must be " + what;
    return std::nullopt;
  };
  auto string = [&](const char* name, std::string& out) {
    const auto found = json.find(name);
    if (found == json.end() || !found->is_string()) return false;
    out = found->get<std::string>();
    return true;
  };
  auto number = [&](const char* name, double& out) {
    const auto found = json.find(name);
    if (found == json.end() || !found->is_number()) return false;
    out = found->get<double>();
    return std::isfinite(out);
  };
  if (!string("world", r.world) || r.world.empty()) return missing("world", "a string");
  if (!string("controller", r.controller)) return missing("controller", "a string");
  if (!number("mu", r.mu)) return missing("mu", "a number");
  if (!number("score", r.score)) return missing("score", "a number");
  if (!string("fingerprint", r.fingerprint)) return missing("fingerprint", "a string");
  if (!string("end_reason", r.end_reason)) return missing("end_reason", "a string");
  string("group", r.group);
  string("generator", r.generator);
  string("difficulty", r.difficulty);
  const auto index = json.find("world_index");
  if (index == json.end() || !index->is_number_unsigned()) return missing("world_index", "a whole number");
  r.world_index = index->get<std::size_t>();
  const auto success = json.find("success");
  if (success == json.end() || !success->is_boolean()) return missing("success", "true or false");
  r.success = success->get<bool>();
  const auto reached = json.find("reached_goal");
  if (reached == json.end() || !reached->is_boolean()) return missing("reached_goal", "true or false");
  r.reached_goal = reached->get<bool>();
  const auto collisions = json.find("collisions");
  if (collisions == json.end() || !collisions->is_number_integer())
    return missing("collisions", "a whole number");
  r.collisions = collisions->get<long>();
  double trip = 0.0;
  if (number("trip_time_s", trip)) r.trip_time_s = trip;
  number("final_distance_to_target_m", r.final_distance_to_target_m);
  r.line = std::string(text);
  return r;
}

RunsFile read_runs(const std::filesystem::path& file) {
  RunsFile result;
  std::error_code error;
  if (!std::filesystem::exists(file, error)) return result;
  common::TextFile read = common::read_text_file(file, common::kMaxRunsFileBytes, "runs file");
  if (!read.ok()) {
    result.diagnostics.push_back(std::move(*read.error));
    return result;
  }
  const std::string& text = read.text;
  std::map<std::string, int> lines_of_keys;
  std::size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    ++line_number;
    if (end == std::string::npos) {  // no newline: cut short by a kill
      result.truncated_tail = true;
      break;
    }
    const std::string_view line(text.data() + start, end - start);
    result.complete_bytes = end + 1;
    start = end + 1;
    if (line.empty()) continue;
    std::string reason;
    std::optional<RunRecord> record = parse_run_record(line, reason);
    if (!record) {
      result.diagnostics.push_back({file.string(), line_number, 1, dsl::Severity::Error, reason,
                                    std::string(line.substr(0, 200)), ""});
      continue;
    }
    const auto [it, inserted] = lines_of_keys.emplace(record->key(), line_number);
    if (!inserted) {
      result.diagnostics.push_back(
          {file.string(), line_number, 1, dsl::Severity::Error,
           "run " + record->key() + " is already on line " + std::to_string(it->second),
           std::string(line.substr(0, 200)), ""});
      continue;
    }
    result.records.push_back(std::move(*record));
  }
  return result;
}

RunsAppender::RunsAppender(const std::filesystem::path& file, std::optional<std::uintmax_t> keep_bytes)
    : file_(file) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(file.string() + ": cannot open for appending: " + std::strerror(errno));
  if (keep_bytes && ::ftruncate(fd_, static_cast<off_t>(*keep_bytes)) != 0) {
    const int saved = errno;
    ::close(fd_);
    fd_ = -1;
    throw OutputError(file.string() + ": cannot cut off the truncated last line: " + std::strerror(saved));
  }
}

RunsAppender::~RunsAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void RunsAppender::append(std::string_view line) {
  std::string whole(line);
  whole += '\n';
  std::size_t written = 0;
  while (written < whole.size()) {
    const ssize_t n = ::write(fd_, whole.data() + written, whole.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw OutputError(file_.string() + ": cannot append a run: " + std::strerror(errno));
    written += static_cast<std::size_t>(n);
  }
}

void RunsAppender::sync() {
  if (::fsync(fd_) != 0)
    throw OutputError(file_.string() + ": cannot write to disk: " + std::strerror(errno));
}

namespace {

int controller_rank(const std::string& name) {
  int rank = 0;
  for (const auto& [n, kind] : controller_names()) {
    if (n == name) return rank;
    ++rank;
  }
  return rank;
}

}  // namespace

void sort_records(std::vector<RunRecord>& records) {
  std::sort(records.begin(), records.end(), [](const RunRecord& a, const RunRecord& b) {
    if (a.world_index != b.world_index) return a.world_index < b.world_index;
    if (a.world != b.world) return a.world < b.world;
    const int ca = controller_rank(a.controller), cb = controller_rank(b.controller);
    if (ca != cb) return ca < cb;
    if (a.controller != b.controller) return a.controller < b.controller;
    return a.mu > b.mu;
  });
}

// ---------------------------------------------------------------------------------------------

namespace {

struct Tally {
  int runs = 0, successes = 0, goals = 0, collided = 0, timeouts = 0, stuck = 0, diverged = 0;
  double score_sum = 0.0;
  std::vector<double> trip_times;  // runs that reached the goal

  void add(const RunRecord& r) {
    ++runs;
    successes += r.success ? 1 : 0;
    goals += r.reached_goal ? 1 : 0;
    collided += r.collisions > 0 ? 1 : 0;
    timeouts += r.end_reason == "time_limit" ? 1 : 0;
    stuck += r.end_reason == "stuck" ? 1 : 0;
    diverged += r.end_reason == "diverged" ? 1 : 0;
    score_sum += r.score;
    if (r.reached_goal && r.trip_time_s) trip_times.push_back(*r.trip_time_s);
  }
  double rate(int count) const { return runs > 0 ? static_cast<double>(count) / runs : 0.0; }
  double mean_score() const { return runs > 0 ? score_sum / runs : 0.0; }
};

// Rounded for the summaries (to 6 decimals): the files stay readable and the same for the same
// records (the sums run in sorted order already; this also hides nothing beyond 1e-6).
double round6(double value) { return std::round(value * 1e6) / 1e6; }

Json trip_statistics(std::vector<double> times) {
  Json stats = Json::object();
  stats["count"] = times.size();
  if (times.empty()) {
    for (const char* key : {"mean", "std", "min", "median", "p90", "max"}) stats[key] = nullptr;
    return stats;
  }
  std::sort(times.begin(), times.end());
  double sum = 0.0;
  for (double t : times) sum += t;
  const double mean = sum / static_cast<double>(times.size());
  double squares = 0.0;
  for (double t : times) squares += (t - mean) * (t - mean);
  // Quantiles by linear interpolation between order statistics.
  auto quantile = [&](double q) {
    const double position = q * static_cast<double>(times.size() - 1);
    const std::size_t low = static_cast<std::size_t>(std::floor(position));
    const std::size_t high = std::min(low + 1, times.size() - 1);
    return times[low] + (position - static_cast<double>(low)) * (times[high] - times[low]);
  };
  stats["mean"] = round6(mean);
  stats["std"] = round6(times.size() > 1 ? std::sqrt(squares / static_cast<double>(times.size() - 1)) : 0.0);
  stats["min"] = round6(times.front());
  stats["median"] = round6(quantile(0.5));
  stats["p90"] = round6(quantile(0.9));
  stats["max"] = round6(times.back());
  return stats;
}

void add_tally(Json& j, const Tally& t) {
  j["runs"] = t.runs;
  j["successes"] = t.successes;
  j["success_rate"] = round6(t.rate(t.successes));
  j["goal_rate"] = round6(t.rate(t.goals));
  j["collision_rate"] = round6(t.rate(t.collided));
  j["timeout_rate"] = round6(t.rate(t.timeouts));
  j["stuck_rate"] = round6(t.rate(t.stuck));
  j["diverged_rate"] = round6(t.rate(t.diverged));
  j["mean_score"] = round6(t.mean_score());
}

struct Configuration {
  std::string controller;
  double mu = 0.0;
  Tally all;
  std::vector<std::pair<std::string, Tally>> by_difficulty;  // in order of first appearance
  std::vector<std::pair<std::string, Tally>> by_generator;
};

Tally& bucket(std::vector<std::pair<std::string, Tally>>& buckets, const std::string& name) {
  for (auto& [n, t] : buckets)
    if (n == name) return t;
  buckets.emplace_back(name, Tally{});
  return buckets.back().second;
}

std::vector<Configuration> configurations(std::span<const RunRecord> records) {
  std::vector<Configuration> configs;
  for (const RunRecord& r : records) {
    auto it = std::find_if(configs.begin(), configs.end(), [&](const Configuration& c) {
      return c.controller == r.controller && c.mu == r.mu;
    });
    if (it == configs.end()) {
      configs.push_back({r.controller, r.mu, {}, {}, {}});
      it = configs.end() - 1;
    }
    it->all.add(r);
    bucket(it->by_difficulty, r.difficulty).add(r);
    bucket(it->by_generator, r.generator).add(r);
  }
  std::sort(configs.begin(), configs.end(), [](const Configuration& a, const Configuration& b) {
    const int ca = controller_rank(a.controller), cb = controller_rank(b.controller);
    if (ca != cb) return ca < cb;
    if (a.controller != b.controller) return a.controller < b.controller;
    return a.mu > b.mu;
  });
  return configs;
}

std::vector<std::string> bucket_names(std::span<const RunRecord> records, bool difficulty) {
  std::vector<std::string> names;
  for (const RunRecord& r : records) {
    const std::string& name = difficulty ? r.difficulty : r.generator;
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

std::string percent(double rate) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f %%", 100.0 * rate);
  return buffer;
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace

std::vector<WorldRanking> worst_worlds(std::span<const RunRecord> records, std::size_t count) {
  struct Entry {
    WorldRanking ranking;
    double score_sum = 0.0;
    double distance_sum = 0.0;
  };
  std::vector<Entry> entries;
  for (const RunRecord& r : records) {
    auto it = std::find_if(entries.begin(), entries.end(),
                           [&](const Entry& e) { return e.ranking.world == r.world; });
    if (it == entries.end()) {
      entries.push_back({{r.world, r.world_index, 0.0, 0, 0}, 0.0, 0.0});
      it = entries.end() - 1;
    }
    ++it->ranking.runs;
    it->ranking.successes += r.success ? 1 : 0;
    it->score_sum += r.score;
    it->distance_sum += r.final_distance_to_target_m;
  }
  for (Entry& e : entries) e.ranking.mean_score = round6(e.score_sum / e.ranking.runs);
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    if (a.ranking.mean_score != b.ranking.mean_score) return a.ranking.mean_score < b.ranking.mean_score;
    if (a.ranking.successes != b.ranking.successes) return a.ranking.successes < b.ranking.successes;
    const double da = a.distance_sum / a.ranking.runs, db = b.distance_sum / b.ranking.runs;
    if (da != db) return da > db;
    return a.ranking.world_index < b.ranking.world_index;
  });
  std::vector<WorldRanking> worst;
  for (std::size_t i = 0; i < entries.size() && i < count; ++i) worst.push_back(entries[i].ranking);
  return worst;
}

std::string summary_json(std::span<const RunRecord> records, const SummaryInfo& info) {
  Json summary = Json::object();
  summary["suite"] = info.suite;
  std::vector<std::string> worlds;
  for (const RunRecord& r : records)
    if (worlds.empty() || worlds.back() != r.world) worlds.push_back(r.world);
  summary["worlds"] = worlds.size();
  summary["runs"] = records.size();
  summary["nominal_speed_mps"] = info.nominal_speed;
  summary["score"] =
      "success * t_opt / clip(t, 2 t_opt, 8 t_opt), t_opt = optimal_path_length_m / nominal_speed_mps";
  Json list = Json::array();
  for (const Configuration& c : configurations(records)) {
    Json j = Json::object();
    j["controller"] = c.controller;
    j["mu"] = c.mu;
    add_tally(j, c.all);
    j["trip_time_s"] = trip_statistics(c.all.trip_times);
    for (const auto& [name, buckets] :
         {std::pair{"by_difficulty", &c.by_difficulty}, std::pair{"by_generator", &c.by_generator}}) {
      Json group = Json::array();
      for (const auto& [bucket_name, tally] : *buckets) {
        Json b = Json::object();
        b[std::string(name) == "by_difficulty" ? "difficulty" : "generator"] = bucket_name;
        add_tally(b, tally);
        b["mean_trip_time_s"] = trip_statistics(tally.trip_times)["mean"];
        group.push_back(std::move(b));
      }
      j[name] = std::move(group);
    }
    list.push_back(std::move(j));
  }
  summary["configurations"] = std::move(list);
  Json worst = Json::array();
  for (const WorldRanking& w : worst_worlds(records, 10)) {
    Json j = Json::object();
    j["world"] = w.world;
    j["mean_score"] = w.mean_score;
    j["successes"] = w.successes;
    j["runs"] = w.runs;
    worst.push_back(std::move(j));
  }
  summary["worst_worlds"] = std::move(worst);
  return summary.dump(2) + "\n";
}

std::string summary_markdown(std::span<const RunRecord> records, const SummaryInfo& info) {
  const std::vector<Configuration> configs = configurations(records);
  std::ostringstream md;
  md << "# Benchmark summary: " << info.suite << "\n\n";
  md << records.size()
     << " runs. Score (BARN): success * t_opt / clip(t, 2 t_opt, 8 t_opt), t_opt = optimal path "
     << "length / " << mu_text(info.nominal_speed) << " m/s; success = goal reached without a collision.\n\n";
  md << "| controller | mu | runs | success | collision | timeout | stuck | diverged | mean score | trip "
        "time mean "
        "[s] | median | p90 | max |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Configuration& c : configs) {
    const Json trips = trip_statistics(c.all.trip_times);
    auto stat = [&](const char* key) {
      return trips[key].is_null() ? std::string("-") : fixed(trips[key].get<double>(), 1);
    };
    md << "| " << c.controller << " | " << mu_text(c.mu) << " | " << c.all.runs << " | "
       << percent(c.all.rate(c.all.successes)) << " | " << percent(c.all.rate(c.all.collided)) << " | "
       << percent(c.all.rate(c.all.timeouts)) << " | " << percent(c.all.rate(c.all.stuck)) << " | "
       << percent(c.all.rate(c.all.diverged)) << " | " << fixed(c.all.mean_score(), 3) << " | "
       << stat("mean") << " | " << stat("median") << " | " << stat("p90") << " | " << stat("max") << " |\n";
  }
  for (const bool difficulty : {true, false}) {
    md << "\n## Success rate and mean score by " << (difficulty ? "difficulty" : "generator") << "\n\n";
    md << "| " << (difficulty ? "difficulty" : "generator");
    for (const Configuration& c : configs) md << " | " << c.controller << " mu " << mu_text(c.mu);
    md << " |\n|---";
    for (std::size_t i = 0; i < configs.size(); ++i) md << "|---:";
    md << "|\n";
    for (const std::string& name : bucket_names(records, difficulty)) {
      md << "| " << name;
      for (const Configuration& c : configs) {
        const auto& buckets = difficulty ? c.by_difficulty : c.by_generator;
        const auto it =
            std::find_if(buckets.begin(), buckets.end(), [&](const auto& b) { return b.first == name; });
        if (it == buckets.end())
          md << " | -";
        else
          md << " | " << percent(it->second.rate(it->second.successes)) << ", "
             << fixed(it->second.mean_score(), 3);
      }
      md << " |\n";
    }
  }
  md << "\n## Worst worlds\n\n| world | mean score | successes |\n|---|---:|---:|\n";
  for (const WorldRanking& w : worst_worlds(records, 10))
    md << "| " << w.world << " | " << fixed(w.mean_score, 3) << " | " << w.successes << " / " << w.runs
       << " |\n";
  return md.str();
}

}  // namespace fuzzynav::sim
