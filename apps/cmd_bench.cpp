// fuzzynav bench SUITE --out DIR: every world x controller x mu of a benchmark suite, in parallel,
// one JSON line per run appended to DIR/runs.jsonl, then DIR/summary.json, DIR/summary.md and
// DIR/report.html (docs/benchmarks.md).
#include "apps/cmd_bench.hpp"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "apps/navigator_loader.hpp"
#include "common/detail/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"
#include "report/html_report.hpp"
#include "report/map.hpp"
#include "report/plot.hpp"
#include "sim/output.hpp"
#include "sim/run_output.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::app {

namespace {

using Json = nlohmann::ordered_json;

std::string hex(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

std::optional<sim::ControllerKind> controller_kind(const std::string& name) {
  for (const auto& [n, kind] : sim::controller_names())
    if (n == name) return kind;
  return std::nullopt;
}

}  // namespace

void apply_integrator(sim::SuiteWorlds& worlds, const BenchInputs& inputs) {
  if (!inputs.integrator) return;
  for (sim::SuiteWorld& world : worlds.worlds) world.scenario.timing.integrator = *inputs.integrator;
}

std::unique_ptr<BenchInputs> load_bench_inputs(const std::string& suite_path, const std::string& rulebase,
                                               const std::string& engine, std::ostream& err,
                                               const std::string& integrator) {
  auto inputs = std::make_unique<BenchInputs>();
  sim::SuiteLoad load = sim::load_suite(suite_path);
  err << dsl::format(load.diagnostics);
  if (!load.suite) return nullptr;
  inputs->suite = std::move(*load.suite);
  inputs->suite_path = absolute_path(suite_path);
  if (!rulebase.empty()) inputs->suite.rulebase = absolute_path(rulebase);

  std::optional<LoadedNavigator> loaded =
      load_navigator({suite_path, "suite", inputs->suite.vehicle, inputs->suite.rulebase, engine}, err);
  if (!loaded) return nullptr;
  inputs->vehicle = std::move(loaded->vehicle);
  inputs->rulebase = std::move(loaded->rulebase);
  inputs->navigator = std::move(loaded->navigator);
  inputs->footprint = sim::footprint_of(inputs->vehicle);
  const std::string backend = loaded->engine;
  sim::BatchContext& c = inputs->context;
  c.vehicle = &inputs->vehicle;
  c.navigator = inputs->navigator.get();
  c.binding = loaded->binding;
  for (const auto& [name, kind] : sim::engine_names())
    if (name == backend) c.engine = kind;
  c.nominal_speed = inputs->suite.nominal_speed;
  std::ifstream rulebase_file(inputs->rulebase.path, std::ios::binary);  // any format, byte for byte
  std::ostringstream rulebase_text;
  rulebase_text << rulebase_file.rdbuf();
  c.fingerprint_inputs = "rulebase\n" + rulebase_text.str() + "\nvehicle\n" +
                         vehicle::params_to_json(inputs->vehicle, "vehicle") + "\nengine " + backend;
  for (const auto& [name, kind] : sim::integrator_names())
    if (name == integrator) inputs->integrator = kind;
  return inputs;
}

BenchManifest make_manifest(const BenchInputs& inputs, const std::vector<std::string>& controllers,
                            const std::vector<double>& mu, const std::string& shard) {
  BenchManifest m;
  m.suite_path = inputs.suite_path;
  m.suite_name = inputs.suite.name;
  m.suite_fingerprint = hex(sim::fnv1a64(inputs.suite.text));
  m.inputs_fingerprint = hex(sim::fnv1a64(inputs.context.fingerprint_inputs + "\nnominal speed " +
                                          sim::mu_text(inputs.suite.nominal_speed)));
  m.rulebase_path = inputs.rulebase.path;
  m.engine = std::string(sim::name_of(inputs.context.engine));
  m.controllers = controllers;
  m.mu = mu;
  m.shard = shard;
  if (inputs.integrator) m.integrator = std::string(sim::name_of(*inputs.integrator));
  return m;
}

std::string manifest_json(const BenchManifest& m) {
  Json j = Json::object();
  j["suite"] = m.suite_path;
  j["suite_name"] = m.suite_name;
  j["suite_fingerprint"] = m.suite_fingerprint;
  j["inputs_fingerprint"] = m.inputs_fingerprint;
  j["rulebase"] = m.rulebase_path;
  j["engine"] = m.engine;
  j["controllers"] = m.controllers;
  j["mu"] = m.mu;
  j["shard"] = m.shard.empty() ? Json(nullptr) : Json(m.shard);
  j["integrator"] = m.integrator.empty() ? Json(nullptr) : Json(m.integrator);
  if (!m.merged_from.empty()) j["merged_from"] = m.merged_from;
  return j.dump(2) + "\n";
}

std::optional<BenchManifest> read_manifest(const std::filesystem::path& directory, std::string& error) {
  const std::filesystem::path file = directory / "bench.json";
  // The diagnostic as one message for the caller to print (it adds the newline).
  const auto report = [&](const common::Diagnostic& d) {
    error = common::format(d);
    while (!error.empty() && error.back() == '\n') error.pop_back();
    return std::nullopt;
  };
  std::error_code exists_error;
  if (!std::filesystem::exists(file, exists_error)) {
    error =
        file.string() + ": error: missing: " + directory.string() + " is not the output of fuzzynav bench";
    return std::nullopt;
  }
  // The shared readers: the file size limit, then the JSON nesting limit before parsing.
  const common::TextFile read = common::read_text_file(file, common::kMaxTextFileBytes, "bench manifest");
  if (!read.ok()) return report(*read.error);
  const auto parsed = common::detail::parse_json<nlohmann::json>(read.text, file.string());
  if (!parsed.ok()) return report(*parsed.error);
  const nlohmann::json& j = *parsed.document;
  BenchManifest m;
  try {
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
    m.suite_path = j.at("suite").get<std::string>();
    m.suite_name = j.at("suite_name").get<std::string>();
    m.suite_fingerprint = j.at("suite_fingerprint").get<std::string>();
    m.inputs_fingerprint = j.at("inputs_fingerprint").get<std::string>();
    m.rulebase_path = j.at("rulebase").get<std::string>();
    m.engine = j.at("engine").get<std::string>();
    m.controllers = j.at("controllers").get<std::vector<std::string>>();
    m.mu = j.at("mu").get<std::vector<double>>();
    if (!j.at("shard").is_null()) m.shard = j.at("shard").get<std::string>();
    // Absent in manifests written before bench had --integrator: each world kept its own.
    if (j.contains("integrator") && !j.at("integrator").is_null())
      m.integrator = j.at("integrator").get<std::string>();
  } catch (const std::exception& e) {
    // nlohmann's "[json.exception.out_of_range.403] " prefix is for programmers, not users.
    std::string what = e.what();
    if (const std::size_t bracket = what.find("] ");
        what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos)
      what = what.substr(bracket + 2);
    error = file.string() + ": error: not a bench manifest (" + what + ")";
    return std::nullopt;
  }
  return m;
}

namespace {

const std::vector<std::string>& configuration_colours() {
  static const std::vector<std::string> colours{"#d62728", "#ff9896", "#1f77b4", "#aec7e8",
                                                "#2ca02c", "#98df8a", "#9467bd", "#c5b0d5"};
  return colours;
}

struct ConfigurationKey {
  std::string controller;
  double mu;
  friend bool operator==(const ConfigurationKey&, const ConfigurationKey&) = default;
};

std::vector<ConfigurationKey> configuration_keys(const std::vector<sim::RunRecord>& records) {
  std::vector<ConfigurationKey> keys;
  for (const sim::RunRecord& r : records)
    if (std::find(keys.begin(), keys.end(), ConfigurationKey{r.controller, r.mu}) == keys.end())
      keys.push_back({r.controller, r.mu});
  std::sort(keys.begin(), keys.end(), [](const ConfigurationKey& a, const ConfigurationKey& b) {
    if (a.controller != b.controller) return a.controller == "kinematic";
    return a.mu > b.mu;
  });
  return keys;
}

std::string configuration_name(const ConfigurationKey& k) {
  return k.controller + " mu " + sim::mu_text(k.mu);
}
// For map legends, which have three narrow columns: "kin. 0.75".
std::string short_name(const ConfigurationKey& k) {
  return k.controller.substr(0, 3) + ". " + sim::mu_text(k.mu);
}

struct Rates {
  int runs = 0, successes = 0, collided = 0, timeouts = 0, stuck = 0, diverged = 0;
  double score = 0.0;
  std::vector<double> trips;
  void add(const sim::RunRecord& r) {
    ++runs;
    successes += r.success;
    collided += r.collisions > 0;
    timeouts += r.end_reason == "time_limit";
    stuck += r.end_reason == "stuck";
    diverged += r.end_reason == "diverged";
    score += r.score;
    if (r.reached_goal && r.trip_time_s) trips.push_back(*r.trip_time_s);
  }
  std::string percent(int count) const {
    return runs ? report::format_number(100.0 * count / runs, 0) + " %" : std::string("-");
  }
  double mean_score() const { return runs ? score / runs : 0.0; }
  double mean_trip() const {
    double sum = 0.0;
    for (double t : trips) sum += t;
    return trips.empty() ? NAN : sum / static_cast<double>(trips.size());
  }
};

report::Table configurations_report_table(const std::vector<sim::RunRecord>& records) {
  report::Table table;
  table.header = {"controller", "mu",    "runs",     "success",    "collision",
                  "timeout",    "stuck", "diverged", "mean score", "mean trip [s]"};
  table.numeric = {false, true, true, true, true, true, true, true, true, true};
  for (const ConfigurationKey& key : configuration_keys(records)) {
    Rates rates;
    for (const sim::RunRecord& r : records)
      if (r.controller == key.controller && r.mu == key.mu) rates.add(r);
    table.rows.push_back({key.controller, sim::mu_text(key.mu), std::to_string(rates.runs),
                          rates.percent(rates.successes), rates.percent(rates.collided),
                          rates.percent(rates.timeouts), rates.percent(rates.stuck),
                          rates.percent(rates.diverged), report::format_number(rates.mean_score(), 3),
                          report::format_number(rates.mean_trip(), 1)});
  }
  return table;
}

std::string outcome(const sim::RunResult& result) {
  const sim::Metrics& m = result.metrics;
  std::string text =
      std::string(sim::name_of(m.end_reason)) + " at " + report::format_number(m.sim_time_s, 1) + " s";
  if (m.collisions > 0)
    text += ", " + std::to_string(m.collisions) + " collision" + (m.collisions == 1 ? "" : "s");
  if (!m.reached_goal) text += ", " + report::format_number(m.final_distance_to_target_m, 1) + " m short";
  return text;
}

}  // namespace

std::string configuration_table(const std::vector<sim::RunRecord>& records) {
  return report::format_text_table(configurations_report_table(records));
}

void write_bench_outputs(const std::filesystem::path& directory, std::vector<sim::RunRecord>& records,
                         const BenchInputs* inputs, std::size_t worst_count, unsigned threads) {
  sim::sort_records(records);
  sim::SummaryInfo info;
  if (inputs) {
    info.suite = inputs->suite.name;
    info.nominal_speed = inputs->suite.nominal_speed;
  }
  const std::string summary = sim::summary_json(records, info);
  const std::string markdown = sim::summary_markdown(records, info);

  report::HtmlReport html("fuzzynav bench: " + info.suite);
  std::vector<std::pair<std::string, std::string>> facts{
      {"suite", inputs ? inputs->suite_path : info.suite},
      {"runs", std::to_string(records.size())},
      {"score", "success * t_opt / clip(t, 2 t_opt, 8 t_opt), t_opt = optimal path length / " +
                    sim::mu_text(info.nominal_speed) + " m/s (docs/benchmarks.md)"}};
  if (inputs) facts.insert(facts.begin() + 1, {"rulebase", inputs->rulebase.path});
  html.add_facts(facts);
  html.add_heading("Per controller and floor friction");
  html.add_table(
      configurations_report_table(records),
      "success: goal reached without a collision; timeout, stuck, diverged: how the other runs ended");

  // Success and score per difficulty bucket (in suite order), one column per configuration.
  const std::vector<ConfigurationKey> keys = configuration_keys(records);
  std::vector<std::string> buckets;
  for (const sim::RunRecord& r : records)
    if (std::find(buckets.begin(), buckets.end(), r.difficulty) == buckets.end())
      buckets.push_back(r.difficulty);
  report::Table by_difficulty;
  by_difficulty.header = {"difficulty", "worlds"};
  by_difficulty.numeric = {false, true};
  for (const ConfigurationKey& k : keys) {
    by_difficulty.header.push_back(configuration_name(k) + ": success");
    by_difficulty.header.push_back("score");
    by_difficulty.numeric.push_back(true);
    by_difficulty.numeric.push_back(true);
  }
  report::LineChart success_chart, score_chart;
  success_chart.title = "Success rate by difficulty";
  score_chart.title = "Mean score by difficulty";
  for (report::LineChart* chart : {&success_chart, &score_chart}) {
    chart->x = {"difficulty bucket (table order)", "", report::Range{0.0, buckets.size() + 1.0}};
    chart->y = {chart == &success_chart ? "success rate" : "mean score", "",
                report::Range{0.0, chart == &success_chart ? 1.0 : 0.5}};
  }
  for (std::size_t k = 0; k < keys.size(); ++k) {
    report::Series success{
        configuration_name(keys[k]), {}, configuration_colours()[k % 8], 1.8, report::LineStyle::Solid};
    report::Series score = success;
    for (std::size_t b = 0; b < buckets.size(); ++b) {
      Rates rates;
      for (const sim::RunRecord& r : records)
        if (r.controller == keys[k].controller && r.mu == keys[k].mu && r.difficulty == buckets[b])
          rates.add(r);
      success.points.push_back(
          {b + 1.0, rates.runs ? static_cast<double>(rates.successes) / rates.runs : NAN});
      score.points.push_back({b + 1.0, rates.runs ? rates.mean_score() : NAN});
    }
    success_chart.series.push_back(std::move(success));
    score_chart.series.push_back(std::move(score));
  }
  for (std::size_t b = 0; b < buckets.size(); ++b) {
    std::set<std::string> worlds;
    for (const sim::RunRecord& r : records)
      if (r.difficulty == buckets[b]) worlds.insert(r.world);
    std::vector<std::string> row{std::to_string(b + 1) + ". " + buckets[b], std::to_string(worlds.size())};
    for (const ConfigurationKey& k : keys) {
      Rates rates;
      for (const sim::RunRecord& r : records)
        if (r.controller == k.controller && r.mu == k.mu && r.difficulty == buckets[b]) rates.add(r);
      row.push_back(rates.percent(rates.successes));
      row.push_back(rates.runs ? report::format_number(rates.mean_score(), 3) : "-");
    }
    by_difficulty.rows.push_back(std::move(row));
  }
  html.add_heading("Success and score by difficulty");
  html.add_table(by_difficulty, "The suite's difficulty labels, in the order they first appear");
  html.add_figure(report::render_svg_grid({success_chart, score_chart}, 2, {560, 340}),
                  "Bucket numbers as in the table; the score is at most 0.5 (a trip within 2 t_opt)");

  // The worst worlds, with the trace of every run made on them.
  const std::vector<sim::WorldRanking> worst = sim::worst_worlds(records, worst_count);
  html.add_heading("Worst worlds");
  if (worst.empty()) html.add_paragraph("No runs.");
  std::vector<std::string> wanted;
  for (const sim::WorldRanking& w : worst) wanted.push_back(w.world);
  sim::SuiteWorlds worlds;
  if (inputs && !wanted.empty())
    worlds = sim::expand_suite(inputs->suite, inputs->footprint, threads, &wanted);
  if (inputs) apply_integrator(worlds, *inputs);
  for (const sim::WorldRanking& w : worst) {
    const auto world = std::find_if(worlds.worlds.begin(), worlds.worlds.end(),
                                    [&](const sim::SuiteWorld& sw) { return sw.id == w.world; });
    std::string caption = w.world + ": mean score " + report::format_number(w.mean_score, 3) + ", " +
                          std::to_string(w.successes) + " of " + std::to_string(w.runs) + " runs succeeded";
    if (world == worlds.worlds.end()) {
      html.add_paragraph(caption + " (no map: the suite's world is not available)");
      continue;
    }
    std::vector<report::MapTrace> traces;
    traces.push_back({"optimal", "#7f7f7f", world->optimal_path, 1.2, true});
    std::vector<report::MapMarker> markers;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const auto record = std::find_if(records.begin(), records.end(), [&](const sim::RunRecord& r) {
        return r.world == w.world && r.controller == keys[k].controller && r.mu == keys[k].mu;
      });
      if (record == records.end()) continue;
      const std::optional<sim::ControllerKind> controller = controller_kind(record->controller);
      if (!controller) continue;
      const sim::BatchRun run{0, *controller, record->mu, record->key()};
      if (sim::run_fingerprint(*world, run, inputs->context) != record->fingerprint) {
        caption += "; " + configuration_name(keys[k]) + ": the record was made from other inputs (no trace)";
        continue;
      }
      const sim::RunResult result = sim::run_one(*world, run, inputs->context, true);
      report::MapTrace trace{short_name(keys[k]), configuration_colours()[k % 8], {}, 1.6, false};
      for (const sim::TraceRow& row : result.trace) trace.points.push_back({row.x, row.y});
      traces.push_back(std::move(trace));
      for (const sim::CollisionEvent& e : result.collision_events)
        markers.push_back({e.point, "", "#000000"});
      caption += "; " + configuration_name(keys[k]) + ": " + outcome(result);
    }
    report::MapOptions options;
    options.title = w.world + " (" + world->generator + ", " + world->difficulty + ")";
    options.max_width_px = 620;
    options.max_height_px = 760;
    options.footprint = inputs->footprint;
    html.add_figure(report::map_svg(world->scenario, traces, options, markers),
                    caption +
                        ". Traces of the reference point (kin. = kinematic, dyn. = dynamic control, then "
                        "mu); grey dashes: the optimal path; black dots: collisions.");
  }

  sim::write_file_atomic(directory / "summary.json", summary);
  sim::write_file_atomic(directory / "summary.md", markdown);
  sim::write_file_atomic(directory / "report.html", html.str());
}

namespace {

struct BenchOptions {
  std::string suite;
  std::vector<std::string> controllers;
  std::vector<double> mu;
  std::string rulebase;
  std::string engine;
  std::string integrator;
  unsigned jobs = 0;
  std::string shard;
  bool resume = false;
  std::string out;
  std::size_t worst = 6;
  bool quiet = false;
};

// Progress on stderr: a bar redrawn in place on a terminal, a plain line per tenth otherwise.
class Progress {
 public:
  Progress(std::size_t total, bool quiet)
      : total_(total), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1), start_(Clock::now()) {}

  void finished(bool success) {
    ++done_;
    successes_ += success;
    if (quiet_ || total_ == 0) return;
    const double elapsed = seconds();
    const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0.0;
    if (tty_) {
      if (done_ < total_ && elapsed - last_draw_ < 0.1) return;
      last_draw_ = elapsed;
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done_ / total_);
      std::fprintf(stderr, "\r[%s%s] %zu/%zu %3.0f%%  %zu ok  %s elapsed  ETA %s ",
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done_, total_,
                   100.0 * done_ / total_, successes_, clock_text(elapsed).c_str(), clock_text(eta).c_str());
      if (done_ == total_) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    } else {
      const std::size_t tenth = 10 * done_ / total_;
      if (tenth == last_tenth_ && done_ < total_) return;
      last_tenth_ = tenth;
      std::fprintf(stderr, "bench: %zu/%zu runs (%.0f%%), %zu succeeded, %s elapsed, ETA %s\n", done_, total_,
                   100.0 * done_ / total_, successes_, clock_text(elapsed).c_str(), clock_text(eta).c_str());
    }
  }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  static std::string clock_text(double seconds) {
    const long total = std::lround(seconds);
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
    return buffer;
  }
  std::size_t total_, done_ = 0, successes_ = 0, last_tenth_ = 0;
  bool quiet_, tty_;
  Clock::time_point start_;
  double last_draw_ = -1.0;
};

std::pair<unsigned, unsigned> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  unsigned k = 0, n = 0;
  bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size();
  if (ok) {
    try {
      std::size_t used = 0;
      const unsigned long kk = std::stoul(text.substr(0, slash), &used);
      ok = used == slash;
      std::size_t used_n = 0;
      const unsigned long nn = std::stoul(text.substr(slash + 1), &used_n);
      ok = ok && used_n == text.size() - slash - 1 && nn >= 1 && nn <= 100000 && kk >= 1 && kk <= nn;
      k = static_cast<unsigned>(kk);
      n = static_cast<unsigned>(nn);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok || text.find_first_not_of("0123456789/") != std::string::npos)
    throw UsageError{"--shard must be K/N with 1 <= K <= N (shards are numbered from 1), got '" + text + "'"};
  return {k, n};
}

int run_bench(const BenchOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  // Flags first: a usage error must not wait for the suite.
  for (const std::string& c : o.controllers)
    if (!controller_kind(c))
      throw UsageError{"--controllers takes kinematic and/or dynamic, got '" + c + "'"};
  for (double m : o.mu) check_mu(m);
  auto repeated = [](const auto& list) {
    for (std::size_t i = 0; i < list.size(); ++i)
      if (std::find(list.begin(), list.begin() + static_cast<long>(i), list[i]) !=
          list.begin() + static_cast<long>(i))
        return std::optional<std::size_t>(i);
    return std::optional<std::size_t>();
  };
  if (const auto i = repeated(o.controllers))
    throw UsageError{"--controllers lists '" + o.controllers[*i] + "' twice"};
  if (const auto i = repeated(o.mu)) throw UsageError{"--mu lists " + sim::mu_text(o.mu[*i]) + " twice"};
  if (!o.engine.empty()) check_engine(o.engine);
  if (!o.integrator.empty()) check_integrator(o.integrator);
  const auto [shard, shard_count] = o.shard.empty() ? std::pair{1u, 1u} : parse_shard(o.shard);
  const unsigned jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());

  const std::unique_ptr<BenchInputs> inputs =
      load_bench_inputs(o.suite, o.rulebase, o.engine, std::cerr, o.integrator);
  if (!inputs) return kFailure;
  std::vector<std::string> controllers = o.controllers.empty() ? inputs->suite.controllers : o.controllers;
  std::vector<double> mu = o.mu.empty() ? inputs->suite.mu : o.mu;
  std::vector<sim::ControllerKind> kinds;
  for (const std::string& c : controllers) kinds.push_back(*controller_kind(c));

  const std::filesystem::path out(o.out);
  const std::filesystem::path runs_file = out / "runs.jsonl";
  const BenchManifest manifest = make_manifest(*inputs, controllers, mu, o.shard.empty() ? "" : o.shard);
  std::error_code exists_error;
  if (std::filesystem::exists(runs_file, exists_error) && !o.resume) {
    std::cerr << runs_file.string()
              << ": error: already exists: continue it with --resume, or choose another --out\n";
    return kFailure;
  }
  sim::RunsFile existing;
  if (o.resume) {
    existing = sim::read_runs(runs_file);
    std::cerr << dsl::format(existing.diagnostics);
    if (!existing.diagnostics.empty()) return kFailure;
    std::string error;
    if (!existing.records.empty()) {
      const std::optional<BenchManifest> previous = read_manifest(out, error);
      if (previous && (previous->shard != manifest.shard)) {
        std::cerr << (out / "bench.json").string() << ": error: these runs are shard '" << previous->shard
                  << "', not '" << manifest.shard << "': resume with the same --shard\n";
        return kFailure;
      }
    }
    if (existing.truncated_tail)
      std::cerr << runs_file.string()
                << ": note: ignoring its truncated last line (a run cut short); it is run again\n";
  }

  // The runs of this shard, then the worlds they need.
  const std::vector<std::string> ids = sim::suite_world_ids(inputs->suite);
  std::vector<std::string> wanted;
  for (const std::string& id : ids)
    for (const std::string& c : controllers)
      for (double m : mu)
        if (sim::in_shard(sim::run_key(id, c, m), shard, shard_count) &&
            (wanted.empty() || wanted.back() != id))
          wanted.push_back(id);
  const auto expand_start = std::chrono::steady_clock::now();
  sim::SuiteWorlds worlds = sim::expand_suite(inputs->suite, inputs->footprint, jobs, &wanted);
  apply_integrator(worlds, *inputs);
  const double expand_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - expand_start).count();
  std::cerr << dsl::format(worlds.diagnostics);
  if (dsl::has_errors(worlds.diagnostics)) return kFailure;
  std::vector<sim::BatchRun> all = sim::plan_runs(worlds.worlds, kinds, mu);
  std::vector<sim::BatchRun> planned;
  for (sim::BatchRun& run : all)
    if (sim::in_shard(run.key, shard, shard_count)) planned.push_back(std::move(run));

  // --resume: keep the records of planned runs made from the same inputs, run the others.
  std::map<std::string, const sim::RunRecord*> done;
  for (const sim::RunRecord& r : existing.records) done[r.key()] = &r;
  std::vector<sim::BatchRun> to_run;
  std::vector<sim::RunRecord> records;
  std::size_t matched = 0;
  for (const sim::BatchRun& run : planned) {
    const auto found = done.find(run.key);
    if (found == done.end()) {
      to_run.push_back(run);
      continue;
    }
    if (found->second->fingerprint != sim::run_fingerprint(worlds.worlds[run.world], run, inputs->context)) {
      std::cerr
          << runs_file.string() << ": error: run " << run.key
          << " was made from other inputs (the suite, rulebase or vehicle changed): choose another --out\n";
      return kFailure;
    }
    records.push_back(*found->second);
    ++matched;
  }
  if (matched != existing.records.size()) {
    for (const sim::RunRecord& r : existing.records)
      if (std::none_of(planned.begin(), planned.end(),
                       [&](const sim::BatchRun& run) { return run.key == r.key(); })) {
        std::cerr
            << runs_file.string() << ": error: run " << r.key()
            << " is not a run of this bench (other --controllers, --mu or --shard?): choose another --out\n";
        return kFailure;
      }
  }

  sim::ensure_directory(out);
  // At once, not with the command's output set: a bench killed midway is resumed from this
  // manifest and the appended runs.jsonl.
  sim::write_file_atomic(out / "bench.json", manifest_json(manifest), sim::Publish::Now);
  std::fprintf(stderr, "bench: %s: %zu worlds (made in %.2f s), %zu runs%s%s, %u threads\n",
               inputs->suite.name.c_str(), worlds.worlds.size(), expand_seconds, planned.size(),
               shard_count > 1 ? (" (shard " + o.shard + ")").c_str() : "",
               matched > 0 ? (", " + std::to_string(matched) + " already done").c_str() : "", jobs);
  {
    sim::RunsAppender appender(
        runs_file, existing.truncated_tail ? std::optional(existing.complete_bytes) : std::nullopt);
    Progress progress(to_run.size(), o.quiet);
    sim::run_batch(worlds.worlds, to_run, inputs->context, jobs,
                   [&](std::size_t i, const sim::RunResult& result) {
                     const sim::BatchRun& run = to_run[i];
                     const std::string line =
                         sim::run_record_line(worlds.worlds[run.world], run, result.metrics, inputs->context);
                     appender.append(line);
                     std::string error;
                     std::optional<sim::RunRecord> record = sim::parse_run_record(line, error);
                     if (!record) throw std::logic_error("a run record does not read back: " + error);
                     progress.finished(record->success);
                     records.push_back(std::move(*record));
                   });
    appender.sync();
  }

  // The whole file again, in suite order (atomically: a kill now leaves the appended file).
  sim::sort_records(records);
  std::string sorted;
  for (const sim::RunRecord& r : records) sorted += r.line + "\n";
  sim::write_file_atomic(runs_file, sorted);
  write_bench_outputs(out, records, inputs.get(), o.worst, jobs);

  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("bench: %s, %zu runs (%zu new) in %.1f s on %u threads\n", inputs->suite.name.c_str(),
              records.size(), to_run.size(), elapsed, jobs);
  std::cout << configuration_table(records);
  std::printf("runs: %s\nsummary: %s, %s\nreport: %s\n", runs_file.string().c_str(),
              (out / "summary.json").string().c_str(), (out / "summary.md").string().c_str(),
              (out / "report.html").string().c_str());
  return kSuccess;
}

const CommandRegistration registration{Command{
    "bench",
    "Run a benchmark suite: every world x controller x mu in parallel, BARN scores, summaries, report", 61,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<BenchOptions>();
      sub.add_option("suite", o->suite, "Suite file (scenarios/suites/*.json, docs/benchmarks.md)")
          ->required();
      add_list_option(sub, "--controllers", o->controllers,
                      "Controllers, comma-separated (default: the suite's)");
      add_number_list_option(
          sub, "--mu", o->mu,
          "Floor friction values in " + mu_range_text() + ", comma-separated (default: the suite's)");
      sub.add_option("--rulebase", o->rulebase, "Rulebase file (default: the suite's)");
      sub.add_option("--engine", o->engine, "Fuzzy engine: native (default) or fuzzylite");
      sub.add_option("--integrator", o->integrator, integrator_help() + " (default: each world's)");
      sub.add_option("--jobs", o->jobs, "Threads 1 to 1024 (default: all cores)")
          ->check(whole_number())
          ->check(CLI::Range(1u, 1024u));
      sub.add_option("--shard", o->shard,
                     "Run shard K of N (1 <= K <= N): a stable 1/N of the runs, by a hash of each run");
      sub.add_flag("--resume", o->resume, "Continue DIR/runs.jsonl: skip the runs already in it");
      add_output_option(sub, o->out, "Output directory: runs.jsonl, summary.json, summary.md, report.html")
          ->required();
      sub.add_option("--worst", o->worst, "Worst worlds shown with their traces in report.html (default 6)")
          ->check(whole_number());
      sub.add_flag("--quiet", o->quiet, "No progress on stderr");
      return [o] { return run_bench(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
