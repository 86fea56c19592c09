// Example: read a rail.dat, then evaluate the slider surface exactly.
//   example_geometry_summary examples/tfc3/rail.dat
// Prints the rails, the area of each recess level, and the spacing at the points of interest at an attitude.
#include <fmt/core.h>

#include <hdi/airbearing/rail_file.hpp>
#include <hdi/airbearing/surface.hpp>
#include <hdi/core/error.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} rail.dat\n", argv[0]);
    return 2;
  }
  try {
    auto file = hdi::airbearing::read_rail_file(argv[1]);
    hdi::airbearing::SurfaceModel surface(file.geometry);
    const auto& g = surface.geometry();
    fmt::print("{} rails on a {:.3f} x {:.3f} mm slider\n", g.rails.size(), g.length * 1e3, g.width * 1e3);
    for (const auto& level : surface.level_areas())
      fmt::print("  {:9.2f} nm : {:.5f} mm^2\n", level.recess * 1e9, level.area * 1e6);
    hdi::airbearing::Attitude att{7e-9, 120e-6, 0.0};  // hm 7 nm, pitch 120 urad
    for (const auto& p : g.points_of_interest)
      fmt::print("spacing at ({:.3f}, {:.3f}) mm: {:.3f} nm\n", p.x * 1e3, p.y * 1e3, surface.spacing(att, p.x, p.y) * 1e9);
  } catch (const hdi::Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
