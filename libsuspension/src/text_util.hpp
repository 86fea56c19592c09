#pragma once
// Helpers shared by the suspension file readers.
#include <string_view>
#include <vector>

#include "hdi/core/text_reader.hpp"

namespace hdi::suspension::detail {
/// True if every token of the line parses as a real (a data line); header text is skipped only before the first one.
inline bool numeric_line(const std::vector<std::string_view>& tok) {
  if (tok.empty()) return false;
  double v;
  for (auto t : tok)
    if (!core::TextReader::parse_real(t, v)) return false;
  return true;
}
}  // namespace hdi::suspension::detail
