// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/runner.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "experiment/detail/record_json.hpp"
#include "sim/run_output.hpp"

namespace fuzzynav::experiment {

using Json = nlohmann::ordered_json;
using sim::RunResult;
using sim::Scenario;
using sim::SuiteWorld;

std::vector<BatchRun> plan_runs(std::span<const SuiteWorld> worlds,
                                std::span<const sim::ControllerKind> controllers,
                                std::span<const double> mu) {
  std::vector<BatchRun> runs;
  for (std::size_t w = 0; w < worlds.size(); ++w)
    for (sim::ControllerKind controller : controllers)
      for (double m : mu)
        runs.push_back({w, controller, m, run_key(worlds[w].id, sim::name_of(controller), m), nullptr});
  return runs;
}

Scenario run_scenario(const SuiteWorld& world, const BatchRun& run, const BatchContext& context) {
  Scenario scenario = world.scenario;
  scenario.controller = run.controller;
  scenario.engine = context.engine;
  sim::apply_mu_override(scenario, run.mu);
  return scenario;
}

namespace {

double t_opt_of(const SuiteWorld& world, const BatchContext& context) {
  return world.optimal_path_length_m / context.nominal_speed;
}

}  // namespace

std::string run_fingerprint(const SuiteWorld& world, const BatchRun& run, const BatchContext& context) {
  Scenario scenario = run_scenario(world, run, context);
  scenario.rulebase.clear();  // the files' contents are in fingerprint_inputs, their paths do not matter
  scenario.vehicle.clear();
  scenario.navigator.clear();
  std::uint64_t hash = fnv1a64(sim::to_json_text(scenario));
  hash = fnv1a64(context.fingerprint_inputs, hash);
  hash = fnv1a64(mu_text(context.nominal_speed) + "|" + mu_text(world.optimal_path_length_m), hash);
  return hex16(hash);
}

RunResult run_one(const SuiteWorld& world, const BatchRun& run, const BatchContext& context, bool trace) {
  const Scenario scenario = run_scenario(world, run, context);
  const sim::World geometry(scenario);
  sim::RunSetup setup;
  setup.scenario = &scenario;
  setup.world = &geometry;
  setup.vehicle = context.vehicle;
  setup.navigator = context.navigator;
  setup.navigation = context.navigation;
  sim::RunOptions options;
  options.record_trace = trace;
  options.regions = sim::regions_from_metadata(scenario);
  return sim::run(setup, options);
}

void run_parallel(std::size_t total, unsigned threads, const std::function<RunResult(std::size_t)>& work,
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
      if (i >= total) break;
      try {
        RunResult result = work(i);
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

  const unsigned count = std::max(
      1u, std::min<unsigned>(threads, static_cast<unsigned>(std::clamp<std::size_t>(total, 1, 1u << 16))));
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

void run_batch(std::span<const SuiteWorld> worlds, std::span<const BatchRun> runs,
               const BatchContext& context, unsigned threads,
               const std::function<void(std::size_t, const RunResult&)>& done,
               const std::atomic<bool>* stop) {
  run_parallel(
      runs.size(), threads,
      [&](std::size_t i) {
        const BatchRun& run = runs[i];
        return run_one(worlds[run.world], run, run.context ? *run.context : context, false);
      },
      done, stop);
}

std::vector<RunResult> trace_runs(std::span<const SuiteWorld> worlds, std::span<const BatchRun> runs,
                                  const BatchContext& context, unsigned threads) {
  std::vector<RunResult> results(runs.size());
  run_parallel(
      runs.size(), threads,
      [&](std::size_t i) {
        const BatchRun& run = runs[i];
        return run_one(worlds[run.world], run, run.context ? *run.context : context, true);
      },
      [&](std::size_t i, const RunResult& result) { results[i] = result; });
  return results;
}

// ---------------------------------------------------------------------------------------------

namespace {

Json metric_json(const sim::MetricValue& value) {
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

namespace detail {

std::string record_text(const RecordJson& object) {
  return object.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

RecordJson record_object(const SuiteWorld& world, const BatchRun& run, const sim::Metrics& metrics,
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
  line["controller"] = std::string(sim::name_of(run.controller));
  line["mu"] = run.mu;
  line["success"] = success;
  line["score"] = barn_score(success, metrics.trip_time_s, t_opt);
  line["optimal_path_length_m"] = world.optimal_path_length_m;
  line["nominal_speed_mps"] = context.nominal_speed;
  line["t_opt_s"] = number_or_null(t_opt);
  for (const sim::MetricField& field : sim::metric_fields(metrics)) {
    if (field.name == "controller") continue;  // already there
    line[field.name] = metric_json(field.value);
  }
  line["fingerprint"] = run_fingerprint(world, run, context);
  return line;
}

}  // namespace detail

std::string run_record_line(const SuiteWorld& world, const BatchRun& run, const sim::Metrics& metrics,
                            const BatchContext& context) {
  return detail::record_text(detail::record_object(world, run, metrics, context));
}

RunRecord make_record(const SuiteWorld& world, const BatchRun& run, const sim::Metrics& metrics,
                      const BatchContext& context) {
  const std::string line = run_record_line(world, run, metrics, context);
  std::string error;
  std::optional<RunRecord> record = parse_run_record(line, error);
  if (!record) throw std::logic_error("a run record does not read back: " + error);
  return std::move(*record);
}

std::vector<RunRecord> run_records(std::span<const SuiteWorld> worlds, std::span<const BatchRun> runs,
                                   const BatchContext& context, unsigned threads,
                                   const std::function<void(const RunRecord&)>& finished,
                                   const std::atomic<bool>* stop) {
  std::vector<RunRecord> records;
  records.reserve(runs.size());
  run_batch(
      worlds, runs, context, threads,
      [&](std::size_t i, const RunResult& result) {
        const BatchRun& run = runs[i];
        records.push_back(
            make_record(worlds[run.world], run, result.metrics, run.context ? *run.context : context));
        if (finished) finished(records.back());
      },
      stop);
  sort_records(records);
  return records;
}

}  // namespace fuzzynav::experiment
