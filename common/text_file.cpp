// SPDX-License-Identifier: GPL-3.0-or-later
#include "common/text_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

namespace fuzzynav::common {

TextFile read_text_file(const std::filesystem::path& path, std::size_t limit_bytes, std::string_view what) {
  TextFile result;
  const std::string file = path.string();
  const std::string name(what);
  const auto fail = [&](std::string message) {
    result.text.clear();
    result.error = file_error(file, std::move(message));
    return std::move(result);
  };
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!error && !std::filesystem::exists(status)) return fail("cannot open the " + name);
  if (error) {
    if (error == std::errc::no_such_file_or_directory || error == std::errc::not_a_directory)
      return fail("cannot open the " + name);
    return fail("cannot open the " + name + ": " + error.message());
  }
  // A directory opens (and reads as empty, or fails with EISDIR) on Linux: say what it is.
  if (std::filesystem::is_directory(status)) return fail("cannot open the " + name + ": it is a directory");
  std::optional<std::uintmax_t> size;
  if (std::filesystem::is_regular_file(status)) {
    const auto bytes = std::filesystem::file_size(path, error);
    if (!error) size = bytes;
  }
  if (size && *size > limit_bytes)
    return fail("the " + name + " is " + std::to_string(*size) + " bytes, more than the limit of " +
                std::to_string(limit_bytes));

  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail("cannot open the " + name + ": " + std::strerror(errno));
  if (size) result.text.reserve(static_cast<std::size_t>(*size));
  char chunk[1 << 16];
  while (true) {
    // Never more than one byte past the limit: enough to know the file is too large.
    const std::size_t want = std::min(sizeof chunk, limit_bytes + 1 - result.text.size());
    const ::ssize_t got = ::read(fd, chunk, want);
    if (got < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      if (saved == EISDIR) return fail("cannot open the " + name + ": it is a directory");
      return fail("cannot read the " + name + ": " + std::strerror(saved));
    }
    if (got == 0) break;
    const std::size_t count = static_cast<std::size_t>(got);
    // Text never holds a NUL byte: /dev/zero, /dev/urandom, a binary file or a disk image is
    // refused at its first NUL instead of being read up to the limit.
    if (const void* nul = std::memchr(chunk, '\0', count)) {
      ::close(fd);
      const std::size_t offset =
          result.text.size() + static_cast<std::size_t>(static_cast<const char*>(nul) - chunk);
      result.text.append(chunk, static_cast<const char*>(nul) - chunk);
      const SourcePosition at = position_of(result.text, offset);
      std::string message =
          "binary file (NUL byte at offset " + std::to_string(offset) + "): a " + name + " is text";
      result.text.clear();
      result.error = file_error(file, std::move(message));
      result.error->line = at.line;
      result.error->column = at.column;
      return result;
    }
    // Grow at most to limit + 1 bytes: std::string's own doubling could hold twice the limit.
    if (result.text.size() + count > result.text.capacity())
      result.text.reserve(
          std::min(limit_bytes + 1, std::max(2 * result.text.capacity(), result.text.size() + count)));
    result.text.append(chunk, count);
    if (result.text.size() > limit_bytes) {
      ::close(fd);
      return fail("the " + name + " is more than " + std::to_string(limit_bytes) + " bytes, the limit");
    }
  }
  ::close(fd);
  return result;
}

}  // namespace fuzzynav::common
