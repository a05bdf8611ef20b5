// SPDX-License-Identifier: GPL-3.0-or-later
// common::read_text_file: the one way every reader opens its input.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "common/text_file.hpp"

namespace fs = std::filesystem;
using fuzzynav::common::read_text_file;
using fuzzynav::common::TextFile;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fuzzynav_test_common_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}
void write(const fs::path& file, const std::string& text) { std::ofstream(file, std::ios::binary) << text; }
}  // namespace

TEST_CASE("read_text_file: a file within the limit is read whole, byte for byte", "[common][file]") {
  const fs::path file = scratch("ok.txt");
  const std::string text =
      std::string("line 1\r\nline\t2\n", 15) + std::string(200'000, 'x');  // > one read chunk
  write(file, text);
  const TextFile read = read_text_file(file, text.size(), "thing");
  REQUIRE(read.ok());
  CHECK(read.text == text);
  // Exactly at the limit is accepted; one byte less is not.
  CHECK(read_text_file(file, text.size(), "thing").ok());
  const TextFile over = read_text_file(file, text.size() - 1, "thing");
  REQUIRE_FALSE(over.ok());
  CHECK(over.text.empty());
  CHECK(over.error->file == file.string());
  CHECK(over.error->message == "the thing is " + std::to_string(text.size()) +
                                   " bytes, more than the limit of " + std::to_string(text.size() - 1));
  CHECK(over.error->line == 0);
}

TEST_CASE("read_text_file: a missing file and a directory are refused by name", "[common][file]") {
  const TextFile missing = read_text_file(scratch("nope.json"), 100, "scenario");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error->file == scratch("nope.json").string());
  CHECK(missing.error->message == "cannot open the scenario");
  const TextFile below_a_file = read_text_file(scratch("ok.txt") / "x.json", 100, "scenario");
  REQUIRE_FALSE(below_a_file.ok());
  CHECK(below_a_file.error->message == "cannot open the scenario");

  const fs::path dir = scratch("a_directory.json");
  fs::create_directories(dir);
  const TextFile directory = read_text_file(dir, 100, "vehicle file");
  REQUIRE_FALSE(directory.ok());
  CHECK(directory.error->file == dir.string());
  CHECK(directory.error->message == "cannot open the vehicle file: it is a directory");
}

TEST_CASE("read_text_file: a file without a size (pipe, /proc) is cut at the limit while reading",
          "[common][file]") {
  // /proc files report size 0 and are read to their end.
  const TextFile status = read_text_file("/proc/self/status", 1 << 20, "status");
  REQUIRE(status.ok());
  CHECK(status.text.find("Name:") == 0);
  const TextFile cut = read_text_file("/proc/self/status", 10, "status");
  REQUIRE_FALSE(cut.ok());
  CHECK(cut.error->message == "the status is more than 10 bytes, the limit");

  // A FIFO fed with more than the limit: refused after limit + 1 bytes, without reading the rest
  // (the writer is left blocked until the reader closes, then gets EPIPE and stops).
  const fs::path fifo = scratch("pipe.json");
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  ::signal(SIGPIPE, SIG_IGN);  // the writer's write after the reader left fails with EPIPE instead
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    const std::string block(4096, '[');
    for (int i = 0; i < 1000 && out; ++i) out << block;  // 4 MB unless the reader stops
  });
  const TextFile piped = read_text_file(fifo, 5000, "scenario");
  writer.join();
  REQUIRE_FALSE(piped.ok());
  CHECK(piped.error->message == "the scenario is more than 5000 bytes, the limit");
  fs::remove(fifo);
}

TEST_CASE("read_text_file: an unreadable file names the reason", "[common][file]") {
  if (::geteuid() == 0) {
    // root reads a chmod 000 file: /proc/self/mem is unreadable at offset 0 even for root.
    const TextFile mem = read_text_file("/proc/self/mem", 100, "file");
    REQUIRE_FALSE(mem.ok());
    CHECK(mem.error->message.find("cannot read the file: ") == 0);
    return;
  }
  const fs::path file = scratch("locked.json");
  write(file, "{}");
  fs::permissions(file, fs::perms::none);
  const TextFile locked = read_text_file(file, 100, "file");
  fs::permissions(file, fs::perms::owner_all);
  REQUIRE_FALSE(locked.ok());
  CHECK(locked.error->message == "cannot open the file: Permission denied");
}

TEST_CASE("read_text_file: a NUL byte ends the read at once, with its position", "[common][file]") {
  const fs::path file = scratch("nul.txt");
  write(file, std::string("line one\nab\0cd", 15));
  const TextFile read = read_text_file(file, 1000, "CSV file");
  REQUIRE_FALSE(read.ok());
  CHECK(read.text.empty());
  CHECK(read.error->line == 2);
  CHECK(read.error->column == 3);
  CHECK(read.error->message == "binary file (NUL byte at offset 11): a CSV file is text");
  // A device of zeros is refused at its first byte, however large its limit: nothing is read
  // up to the limit.
  const TextFile zero = read_text_file("/dev/zero", std::size_t{1} << 40, "runs file");
  REQUIRE_FALSE(zero.ok());
  CHECK(zero.error->line == 1);
  CHECK(zero.error->column == 1);
}
