#pragma once
// Private helpers of hdi::disk.
#include <fmt/format.h>

#include <string>
#include <vector>

#include "hdi/core/error.hpp"

namespace hdi::disk::detail {

/// Throws ConfigError "<what>: p1; p2; ..." when `problems` is not empty.
inline void throw_if_problems(const std::string& what, const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::string msg = what + ": " + problems.front();
  for (std::size_t i = 1; i < problems.size() && i < 12; ++i) msg += "; " + problems[i];
  if (problems.size() > 12) msg += fmt::format("; and {} more", problems.size() - 12);
  throw ConfigError(msg);
}

}  // namespace hdi::disk::detail
