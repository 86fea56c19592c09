#pragma once
#include <string>
#include <vector>

#include "hdi/airbearing/geometry.hpp"

namespace hdi::airbearing::detail {
/// True if closed segments ab and cd share a point (tolerance relative to their size).
bool segments_touch(Point2 a, Point2 b, Point2 c, Point2 d, double eps);
/// Problems of one rail polygon (degenerate, repeated points, self-intersection).
std::vector<std::string> polygon_problems(const std::vector<Point2>& vertices);
}  // namespace hdi::airbearing::detail
