// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the JSON rulebase reader (dsl::parse_rulebase with Format::Json).
#include "fuzz/rulebase_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzzynav::fuzz::fuzz_rulebase(data, size, fuzzynav::dsl::Format::Json);
  return 0;
}
