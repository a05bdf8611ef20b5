// SPDX-License-Identifier: GPL-3.0-or-later
// An error in what was asked for (a command line's flags), found by the library: e.g. a sweep
// pointer the scenario lacks, or an output directory that is also an input. The command turns
// it into its usage error (exit status 2); invalid input files are reported, not thrown.
#pragma once

#include <stdexcept>

namespace fuzzynav::experiment {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace fuzzynav::experiment
