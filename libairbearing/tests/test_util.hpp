#pragma once
#include <fstream>
#include <sstream>
#include <string>

#include "hdi/airbearing/geometry.hpp"

namespace hdi::test {
inline std::string source_path(const std::string& rel) { return std::string(HDI_SOURCE_DIR) + "/" + rel; }
inline std::string tfc3_rail() { return source_path("examples/tfc3/rail.dat"); }
inline std::string data(const std::string& name) { return source_path("libairbearing/tests/data/" + name); }
/// The bytes of a file.
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A rectangle rail with a step recess.
inline airbearing::Rail rect_rail(double x0, double y0, double x1, double y1, double recess, int wall = 0) {
  airbearing::Rail r;
  r.vertices = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  r.wall.assign(4, wall);
  r.recess = {recess, 0, 0};
  return r;
}
/// A bare slider with no rails.
inline airbearing::SliderGeometry bare_slider(double L, double W, double base) {
  airbearing::SliderGeometry g;
  g.length = L, g.width = W, g.thickness = 0.2e-3, g.base_recess = base;
  return g;
}
}  // namespace hdi::test
