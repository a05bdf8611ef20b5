// SPDX-License-Identifier: GPL-3.0-or-later
// Reading a whole text file with a size limit: the one way every reader opens its input.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "common/diagnostic.hpp"

namespace fuzzynav::common {

struct TextFile {
  std::string text;                 // the whole file (empty when it could not be read)
  std::optional<Diagnostic> error;  // why it could not be read; names the file, no position
  bool ok() const { return !error.has_value(); }
};

// Reads `path` whole. Refuses, with a diagnostic naming the file and saying `what` it is
// ("scenario", "vehicle file", ...): a missing file ("cannot open the WHAT"), a directory, an
// unreadable file, and a file of more than `limit_bytes` bytes, checked on its size before
// reading and again while reading (a pipe, /proc file or growing file has no trustworthy size;
// at most limit_bytes + 1 bytes are ever held), and a file holding a NUL byte (binary data, a
// device such as /dev/zero): refused at the first one, with its line and column.
TextFile read_text_file(const std::filesystem::path& path, std::size_t limit_bytes, std::string_view what);

}  // namespace fuzzynav::common
