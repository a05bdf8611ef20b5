// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/output.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <system_error>
#include <utility>
#include <vector>

namespace fuzzynav::common {
namespace {

std::filesystem::path temporary_name(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path temporary = target;
  temporary += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return temporary;
}

// The path a target is known by in the set: absolute and normalised, so "out/a" and
// "./out/../out/a" are the same file.
std::filesystem::path key_of(const std::filesystem::path& target) {
  std::error_code error;
  std::filesystem::path absolute = std::filesystem::absolute(target, error);
  if (error) absolute = target;
  return absolute.lexically_normal();
}

struct Waiting {
  std::filesystem::path temporary;
  std::filesystem::path target;
  std::filesystem::path key;
};

struct SetState {
  std::mutex mutex;
  bool open = false;
  std::vector<Waiting> files;
  std::vector<std::filesystem::path> created_directories;  // in creation order
};

SetState& state() {
  static SetState s;
  return s;
}

void rename_into_place(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code error;
  std::filesystem::rename(temporary, target, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw OutputError("cannot write '" + target.string() + "': " + error.message());
  }
}

// Hands a written temporary to the open set, or renames it now.
void publish_file(const std::filesystem::path& temporary, const std::filesystem::path& target,
                  Publish publish) {
  if (publish == Publish::WithSet) {
    SetState& s = state();
    std::lock_guard lock(s.mutex);
    if (s.open) {
      const std::filesystem::path key = key_of(target);
      // Written again within the set: the newer content replaces the waiting one.
      const auto same =
          std::find_if(s.files.begin(), s.files.end(), [&](const Waiting& w) { return w.key == key; });
      if (same != s.files.end()) {
        std::error_code ignored;
        std::filesystem::remove(same->temporary, ignored);
        s.files.erase(same);
      }
      s.files.push_back({temporary, target, key});
      return;
    }
  }
  rename_into_place(temporary, target);
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target, Publish publish)
    : target_(std::move(target)), temporary_(temporary_name(target_)), publish_(publish) {
  // A directory in the way would make the rename fail only when the set is committed, after
  // other files took their names: refuse it now.
  std::error_code error;
  if (!target_.has_filename())
    throw OutputError("cannot write '" + target_.string() +
                      "': it names a directory (a file name is needed)");
  if (std::filesystem::is_directory(target_, error))
    throw OutputError("cannot write '" + target_.string() + "': it is a directory (a file name is needed)");
  stream_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    const int saved = errno;
    const std::filesystem::path parent = target_.parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, error))
      throw OutputError("cannot write '" + target_.string() + "': the directory '" + parent.string() +
                        "' does not exist");
    throw OutputError("cannot write '" + target_.string() + "': " + std::strerror(saved));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    stream_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void AtomicFile::commit() {
  stream_.flush();
  const bool good = static_cast<bool>(stream_);
  stream_.close();
  std::error_code error;
  if (!good || stream_.fail()) {
    std::filesystem::remove(temporary_, error);
    committed_ = true;  // nothing left to remove
    throw OutputError("cannot write '" + target_.string() + "': write failed (disk full?)");
  }
  committed_ = true;
  publish_file(temporary_, target_, publish_);
}

void write_file_atomic(const std::filesystem::path& target, std::string_view content, Publish publish) {
  AtomicFile file(target, publish);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit();
}

void ensure_directory(const std::filesystem::path& directory) {
  std::error_code error;
  if (std::filesystem::is_directory(directory, error)) return;
  // The directories that do not exist yet, outermost first: the ones this call creates.
  std::vector<std::filesystem::path> missing;
  for (std::filesystem::path p = directory.lexically_normal(); !p.empty(); p = p.parent_path()) {
    if (std::filesystem::exists(p, error)) break;
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  std::reverse(missing.begin(), missing.end());
  std::filesystem::create_directories(directory, error);
  if (error || !std::filesystem::is_directory(directory))
    throw OutputError("cannot create directory '" + directory.string() +
                      "': " + (error ? error.message() : std::string("a file of that name exists")));
  SetState& s = state();
  std::lock_guard lock(s.mutex);
  if (s.open)
    for (const auto& made : missing) s.created_directories.push_back(made);
}

void OutputSet::open() {
  SetState& s = state();
  std::lock_guard lock(s.mutex);
  if (s.open) throw std::logic_error("an output set is already open");
  s.open = true;
  s.files.clear();
  s.created_directories.clear();
}

bool OutputSet::is_open() {
  SetState& s = state();
  std::lock_guard lock(s.mutex);
  return s.open;
}

bool OutputSet::holds(const std::filesystem::path& target) {
  SetState& s = state();
  std::lock_guard lock(s.mutex);
  const std::filesystem::path key = key_of(target);
  return std::any_of(s.files.begin(), s.files.end(), [&](const Waiting& w) { return w.key == key; });
}

void OutputSet::commit_all() {
  SetState& s = state();
  std::vector<Waiting> files;
  {
    std::lock_guard lock(s.mutex);
    files = std::move(s.files);
    s.files.clear();
    s.created_directories.clear();
    s.open = false;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    try {
      rename_into_place(files[i].temporary, files[i].target);
    } catch (...) {
      for (std::size_t j = i + 1; j < files.size(); ++j) {
        std::error_code ignored;
        std::filesystem::remove(files[j].temporary, ignored);
      }
      throw;
    }
  }
}

void OutputSet::abandon() {
  SetState& s = state();
  std::lock_guard lock(s.mutex);
  for (const Waiting& w : s.files) {
    std::error_code ignored;
    std::filesystem::remove(w.temporary, ignored);
  }
  // Innermost first; a directory that is not empty (it holds files not of this set) stays.
  for (auto it = s.created_directories.rbegin(); it != s.created_directories.rend(); ++it) {
    std::error_code ignored;
    if (std::filesystem::is_empty(*it, ignored)) std::filesystem::remove(*it, ignored);
  }
  s.files.clear();
  s.created_directories.clear();
  s.open = false;
}

}  // namespace fuzzynav::common
