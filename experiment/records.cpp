// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/records.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "common/detail/json.hpp"
#include "common/limits.hpp"
#include "common/text_file.hpp"
#include "sim/output.hpp"
#include "sim/run_output.hpp"

namespace fuzzynav::experiment {

using sim::OutputError;

using Json = nlohmann::ordered_json;

bool run_success(const sim::Metrics& m) {
  return m.reached_goal && m.end_reason == sim::EndReason::GoalReached && m.collisions == 0;
}

bool run_success(bool reached_goal, std::string_view end_reason, long collisions) {
  return reached_goal && end_reason == "goal_reached" && collisions == 0;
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

std::uint64_t fnv1a64(std::string_view text, std::uint64_t hash) {
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::string hex16(std::uint64_t value) {
  char buffer[17];
  for (int i = 15; i >= 0; --i) {
    buffer[i] = "0123456789abcdef"[value & 0xf];
    value >>= 4;
  }
  buffer[16] = '\0';
  return buffer;
}

bool in_shard(std::string_view key, unsigned shard, unsigned shard_count) {
  if (shard_count <= 1) return true;
  return fnv1a64(key) % shard_count == shard - 1;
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
  if (const auto seed = json.find("seed"); seed != json.end() && seed->is_number_unsigned())
    r.seed = seed->get<std::uint64_t>();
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

std::string comparable_record(std::string_view line) {
  auto parsed = common::detail::parse_json<Json>(line, "");  // depth-checked before parsing
  if (!parsed.ok() || !parsed.document->is_object()) return std::string(line);
  Json& json = *parsed.document;
  sim::strip_clock_fields(json);
  return json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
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
  std::map<std::string, std::pair<int, std::size_t>> lines_of_keys;  // key -> (line, record index)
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
    const auto [it, inserted] =
        lines_of_keys.emplace(record->key(), std::pair{line_number, result.records.size()});
    if (!inserted) {
      // The same run twice: harmless when the results agree (wall-clock fields aside).
      if (comparable_record(result.records[it->second.second].line) == comparable_record(line)) {
        ++result.duplicates;
        continue;
      }
      result.diagnostics.push_back({file.string(), line_number, 1, dsl::Severity::Error,
                                    "run " + record->key() + " is already on line " +
                                        std::to_string(it->second.first) + " with other results",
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

std::optional<sim::ControllerKind> controller_kind(std::string_view name) {
  for (const auto& [n, kind] : sim::controller_names())
    if (n == name) return kind;
  return std::nullopt;
}

int controller_rank(std::string_view name) {
  int rank = 0;
  for (const auto& [n, kind] : sim::controller_names()) {
    if (n == name) return rank;
    ++rank;
  }
  return rank;
}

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

std::string records_text(const std::vector<RunRecord>& records) {
  std::string text;
  for (const RunRecord& r : records) {
    text += r.line;
    text += '\n';
  }
  return text;
}

}  // namespace fuzzynav::experiment
