// SPDX-License-Identifier: GPL-3.0-or-later
// Output files (common/output.hpp): written to a temporary and renamed into place, and the files
// of one command committed or abandoned as one set. The names stay available as sim::.
#pragma once

#include "common/output.hpp"

namespace fuzzynav::sim {

using common::AtomicFile;
using common::ensure_directory;
using common::OutputError;
using common::OutputSet;
using common::Publish;
using common::write_file_atomic;

}  // namespace fuzzynav::sim
