// SPDX-License-Identifier: GPL-3.0-or-later
// Output files: each is written to a temporary name in its own directory and renamed into
// place, so a failed or interrupted write never leaves a partial file and never clobbers an
// existing one; and the files of one command are one set: while an OutputSet is open (the
// fuzzynav program opens one around every command), renames wait until the set is committed,
// and a set that is abandoned (the command failed) removes its temporaries and the directories
// it created. A command that fails leaves none of its outputs.
//
// Temporaries are named TARGET.tmp.PID.N next to their target (a command killed by a signal
// may leave them; nothing reads them).
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fuzzynav::common {

// Thrown when an output cannot be written; the message names the file and the reason.
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// When a written file takes its name: with the open output set (the default), or at once (for
// a file another process or a later resume must see while the command still runs, such as a
// bench directory's manifest).
enum class Publish { WithSet, Now };

// A file being written: stream into `stream()`, then `commit()` renames it into place (or hands
// it to the open output set). Destroyed without commit(), it removes the temporary and leaves
// the target untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target, Publish publish = Publish::WithSet);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ostream& stream() { return stream_; }
  void commit();  // throws OutputError
  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream stream_;
  Publish publish_;
  bool committed_ = false;
};

void write_file_atomic(const std::filesystem::path& target, std::string_view content,
                       Publish publish = Publish::WithSet);

// Creates `directory` (and parents) if needed; throws OutputError naming it if impossible. The
// directories it creates while an output set is open are removed again if the set is abandoned
// (those left empty: a directory that holds other files stays).
void ensure_directory(const std::filesystem::path& directory);

// The output set of this process (one at a time; thread-safe). Without an open set every file
// is renamed into place when it is committed.
class OutputSet {
 public:
  // Opens the set: from now on committed files wait for commit_all(). Throws std::logic_error
  // when a set is already open.
  static void open();
  // Renames every waiting file into place, in the order they were committed, and closes the
  // set. On a failed rename the rest are abandoned and OutputError is thrown.
  static void commit_all();
  // Removes every waiting temporary and the directories the set created, and closes the set.
  // Never throws.
  static void abandon();
  static bool is_open();
  // Whether `target` is already waiting in the open set (two outputs of one command on one
  // path would lose the first).
  static bool holds(const std::filesystem::path& target);
};

// Opens the output set for the scope; abandons it at the end unless commit() was called.
class OutputSetScope {
 public:
  OutputSetScope() { OutputSet::open(); }
  ~OutputSetScope() {
    if (!done_) OutputSet::abandon();
  }
  OutputSetScope(const OutputSetScope&) = delete;
  OutputSetScope& operator=(const OutputSetScope&) = delete;
  void commit() {
    done_ = true;
    OutputSet::commit_all();
  }
  void abandon() {
    done_ = true;
    OutputSet::abandon();
  }

 private:
  bool done_ = false;
};

}  // namespace fuzzynav::common
