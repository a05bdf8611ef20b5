// SPDX-License-Identifier: GPL-3.0-or-later
#include "dsl/detail/spec.hpp"

#include <algorithm>

namespace fuzzynav::dsl::detail {

std::size_t EmbeddedText::source_offset(std::size_t offset_in_text) const {
  if (!offsets.empty()) return offsets[std::min(offset_in_text, offsets.size() - 1)];
  if (where.offset == kNoOffset) return kNoOffset;
  return where.offset + std::min(offset_in_text, text.size());
}

std::size_t RuleSpec::source_offset(std::size_t offset_in_text) const {
  if (!offsets.empty()) return offsets[std::min(offset_in_text, offsets.size() - 1)];
  if (where.offset == kNoOffset) return kNoOffset;
  return where.offset + std::min(offset_in_text, text.size());
}

}  // namespace fuzzynav::dsl::detail
