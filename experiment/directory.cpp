// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/detail/json.hpp"
#include "common/limits.hpp"
#include "common/output.hpp"
#include "common/text_file.hpp"

namespace fuzzynav::experiment {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// The lock

namespace {

// The holder's line of a lock file (what a process that holds it wrote), trimmed.
std::string holder_of(int fd) {
  char buffer[512];
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text = n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string();
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text.empty() ? std::string("another process (it has not said which yet)") : text;
}

std::string local_time_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&now, &tm);
  char buffer[64];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S", &tm);
  return buffer;
}

std::string host_name() {
  char buffer[256] = {};
  if (::gethostname(buffer, sizeof buffer - 1) != 0) return "this host";
  return buffer;
}

}  // namespace

std::string command_description() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && text.back() == '\0') text.pop_back();
  for (char& c : text)
    if (c == '\0' || c == '\n' || c == '\r') c = ' ';
  if (text.empty()) return "fuzzynav";
  if (text.size() > 300) text = text.substr(0, 297) + "...";
  return text;
}

std::optional<DirectoryLock> DirectoryLock::acquire(const fs::path& directory, std::string_view command,
                                                    std::string& error) {
  std::error_code ec;
  bool created = false;
  if (!fs::is_directory(directory, ec)) {
    if (fs::exists(directory, ec)) {
      error = directory.string() + ": error: not a directory";
      return std::nullopt;
    }
    // Through the output set: if the command fails, the directories it made are removed again.
    try {
      common::ensure_directory(directory);
    } catch (const common::OutputError& e) {
      error = directory.string() + ": error: " + e.what();
      return std::nullopt;
    }
    created = true;
  }
  const fs::path file = directory / kLockFileName;
  // A releasing holder removes the file: a lock taken on a file that is no longer (or no longer
  // this) DIR/.fuzzynav-lock is worthless, so check the path still names the locked inode.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      error = file.string() + ": error: cannot create the lock file: " + std::strerror(errno);
      return std::nullopt;
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int saved = errno;
      const std::string holder = holder_of(fd);
      ::close(fd);
      if (saved == EWOULDBLOCK) {
        error = directory.string() + ": error: in use: it is being written by " + holder +
                "; wait for it to finish, or choose another --out";
      } else {
        error = file.string() + ": error: cannot lock: " + std::strerror(saved);
      }
      return std::nullopt;
    }
    struct stat opened {};
    struct stat named {};
    if (::fstat(fd, &opened) != 0 || ::stat(file.c_str(), &named) != 0 || opened.st_ino != named.st_ino ||
        opened.st_dev != named.st_dev) {
      ::close(fd);  // removed or replaced by its last holder meanwhile: try again
      continue;
    }
    const std::string line = "pid " + std::to_string(::getpid()) + " on " + host_name() + " (" +
                             std::string(command) + ", since " + local_time_now() + ")\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, line.data(), line.size(), 0) < 0) {
      // The lock holds without the description; a second writer is still refused.
    }
    return DirectoryLock(directory, fd, created);
  }
  error = file.string() + ": error: cannot lock: the lock file keeps being replaced";
  return std::nullopt;
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept
    : directory_(std::move(other.directory_)), fd_(other.fd_), created_(other.created_), keep_(other.keep_) {
  other.fd_ = -1;
}

DirectoryLock::~DirectoryLock() {
  if (fd_ < 0) return;
  std::error_code ec;
  // Unlink first, then release: a process waiting on the old inode sees it gone and retries.
  fs::remove(directory_ / kLockFileName, ec);
  ::close(fd_);
  if (created_ && !keep_ && fs::is_empty(directory_, ec)) fs::remove(directory_, ec);
}

std::optional<std::string> directory_writer(const fs::path& directory) {
  const fs::path file = directory / kLockFileName;
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::optional<std::string> holder;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK)
    holder = holder_of(fd);
  else
    ::flock(fd, LOCK_UN);
  ::close(fd);
  return holder;
}

// ---------------------------------------------------------------------------------------------
// The manifest

RunInputs BenchManifest::run_inputs() const {
  RunInputs inputs;
  inputs.rulebase = rulebase_path;
  if (vehicle_given) inputs.vehicle = vehicle_path;
  if (navigator_given) inputs.navigator = navigator_path;
  inputs.engine = engine;
  inputs.integrator = integrator;
  return inputs;
}

BenchManifest make_manifest(const BenchInputs& inputs, const std::vector<std::string>& controllers,
                            const std::vector<double>& mu, const std::string& shard) {
  BenchManifest m;
  m.suite_path = inputs.suite_path;
  m.suite_name = inputs.suite.name;
  m.suite_fingerprint = hex16(fnv1a64(inputs.suite.text));
  m.inputs_fingerprint = hex16(
      fnv1a64(inputs.context.fingerprint_inputs + "\nnominal speed " + mu_text(inputs.suite.nominal_speed)));
  m.rulebase_path = inputs.rulebase.path;
  m.vehicle_path = inputs.vehicle_path;
  m.vehicle_given = !inputs.given.vehicle.empty();
  m.navigator_path = inputs.navigator_path;
  m.navigator_name = inputs.navigation ? inputs.navigation->spec.name : std::string();
  m.navigator_given = !inputs.given.navigator.empty();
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
  j["vehicle"] = m.vehicle_path.empty() ? Json(nullptr) : Json(m.vehicle_path);
  j["vehicle_given"] = m.vehicle_given;
  j["navigator"] = m.navigator_path.empty() ? Json(nullptr) : Json(m.navigator_path);
  j["navigator_name"] = m.navigator_name;
  j["navigator_given"] = m.navigator_given;
  j["engine"] = m.engine;
  j["controllers"] = m.controllers;
  j["mu"] = m.mu;
  j["shard"] = m.shard.empty() ? Json(nullptr) : Json(m.shard);
  j["integrator"] = m.integrator.empty() ? Json(nullptr) : Json(m.integrator);
  if (!m.merged_from.empty()) j["merged_from"] = m.merged_from;
  return j.dump(2) + "\n";
}

std::optional<BenchManifest> read_manifest(const fs::path& directory, std::string& error) {
  const fs::path file = directory / "bench.json";
  // The diagnostic as one message for the caller to print (it adds the newline).
  const auto report = [&](const common::Diagnostic& d) {
    error = common::format(d);
    while (!error.empty() && error.back() == '\n') error.pop_back();
    return std::nullopt;
  };
  std::error_code exists_error;
  if (!fs::exists(file, exists_error)) {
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
    // Absent before bench had --vehicle: the suite's own.
    if (j.contains("vehicle") && !j.at("vehicle").is_null())
      m.vehicle_path = j.at("vehicle").get<std::string>();
    if (j.contains("vehicle_given")) m.vehicle_given = j.at("vehicle_given").get<bool>();
    // Absent before navigator files: the paper's navigator.
    if (j.contains("navigator") && !j.at("navigator").is_null())
      m.navigator_path = j.at("navigator").get<std::string>();
    if (j.contains("navigator_name")) m.navigator_name = j.at("navigator_name").get<std::string>();
    if (j.contains("navigator_given")) m.navigator_given = j.at("navigator_given").get<bool>();
    if (j.contains("merged_from")) m.merged_from = j.at("merged_from").get<std::vector<std::string>>();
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

}  // namespace fuzzynav::experiment
