// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace fuzzynav::experiment {

using Json = nlohmann::ordered_json;

void Tally::add(const RunRecord& r) {
  ++runs;
  successes += r.success ? 1 : 0;
  goals += r.reached_goal ? 1 : 0;
  collided += r.collisions > 0 ? 1 : 0;
  timeouts += r.end_reason == "time_limit" ? 1 : 0;
  stuck += r.end_reason == "stuck" ? 1 : 0;
  diverged += r.end_reason == "diverged" ? 1 : 0;
  unreachable += r.end_reason == "unreachable" ? 1 : 0;
  score_sum += r.score;
  if (r.reached_goal && r.trip_time_s) trip_times.push_back(*r.trip_time_s);
}

double Tally::mean_trip_time() const {
  if (trip_times.empty()) return std::nan("");
  double sum = 0.0;
  for (double t : trip_times) sum += t;
  return sum / static_cast<double>(trip_times.size());
}

namespace {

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
  j["unreachable_rate"] = round6(t.rate(t.unreachable));
  j["mean_score"] = round6(t.mean_score());
}

Tally& bucket(std::vector<std::pair<std::string, Tally>>& buckets, const std::string& name) {
  for (auto& [n, t] : buckets)
    if (n == name) return t;
  buckets.emplace_back(name, Tally{});
  return buckets.back().second;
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
  // Bounded width (a diverging run's figures can be astronomical): %e beyond a billion.
  if (std::fabs(value) >= 1e9)
    std::snprintf(buffer, sizeof buffer, "%.3e", value);
  else
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace

std::vector<ConfigurationTally> configuration_tallies(std::span<const RunRecord> records) {
  std::vector<ConfigurationTally> configs;
  for (const RunRecord& r : records) {
    auto it = std::find_if(configs.begin(), configs.end(), [&](const ConfigurationTally& c) {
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
  std::sort(configs.begin(), configs.end(), [](const ConfigurationTally& a, const ConfigurationTally& b) {
    const int ca = controller_rank(a.controller), cb = controller_rank(b.controller);
    if (ca != cb) return ca < cb;
    if (a.controller != b.controller) return a.controller < b.controller;
    return a.mu > b.mu;
  });
  return configs;
}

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
  for (const ConfigurationTally& c : configuration_tallies(records)) {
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
  const std::vector<ConfigurationTally> configs = configuration_tallies(records);
  std::ostringstream md;
  md << "# Benchmark summary: " << info.suite << "\n\n";
  md << records.size()
     << " runs. Score (BARN): success * t_opt / clip(t, 2 t_opt, 8 t_opt), t_opt = optimal path "
     << "length / " << mu_text(info.nominal_speed) << " m/s; success = goal reached without a collision.\n\n";
  md << "| controller | mu | runs | success | collision | timeout | stuck | diverged | unreachable | mean "
        "score | trip "
        "time mean "
        "[s] | median | p90 | max |\n";
  md << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ConfigurationTally& c : configs) {
    const Json trips = trip_statistics(c.all.trip_times);
    auto stat = [&](const char* key) {
      return trips[key].is_null() ? std::string("-") : fixed(trips[key].get<double>(), 1);
    };
    md << "| " << c.controller << " | " << mu_text(c.mu) << " | " << c.all.runs << " | "
       << percent(c.all.rate(c.all.successes)) << " | " << percent(c.all.rate(c.all.collided)) << " | "
       << percent(c.all.rate(c.all.timeouts)) << " | " << percent(c.all.rate(c.all.stuck)) << " | "
       << percent(c.all.rate(c.all.diverged)) << " | " << percent(c.all.rate(c.all.unreachable)) << " | "
       << fixed(c.all.mean_score(), 3) << " | " << stat("mean") << " | " << stat("median") << " | "
       << stat("p90") << " | " << stat("max") << " |\n";
  }
  for (const bool difficulty : {true, false}) {
    md << "\n## Success rate and mean score by " << (difficulty ? "difficulty" : "generator") << "\n\n";
    md << "| " << (difficulty ? "difficulty" : "generator");
    for (const ConfigurationTally& c : configs) md << " | " << c.controller << " mu " << mu_text(c.mu);
    md << " |\n|---";
    for (std::size_t i = 0; i < configs.size(); ++i) md << "|---:";
    md << "|\n";
    for (const std::string& name : bucket_names(records, difficulty)) {
      md << "| " << name;
      for (const ConfigurationTally& c : configs) {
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

}  // namespace fuzzynav::experiment
