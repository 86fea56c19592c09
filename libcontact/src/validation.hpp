#pragma once
// Private helpers: throw a ConfigError that lists every problem of a parameter set.
#include <cmath>
#include <string>
#include <vector>

#include "hdi/core/error.hpp"

namespace hdi::contact::detail {

/// Throws ConfigError "<what>: problem; problem; ..." unless problems is empty.
inline void throw_if_invalid(const std::vector<std::string>& problems, const std::string& what) {
  if (problems.empty()) return;
  std::string msg = what + ": ";
  for (std::size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
  throw ConfigError(msg);
}

/// True if v is finite and > 0.
inline bool positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace hdi::contact::detail
