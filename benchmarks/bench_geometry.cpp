// Benchmark: time to build the exact cell and face moments of tfc3 on uniform grids.
//   bench_geometry [--wall-corners reference|strip|round] [--wall-visibility reference|rail-order] [--adaptive-walls]
//                  [rail.dat] [grid sizes...]     (default: examples/tfc3/rail.dat 257 513 1025)
#include <fmt/core.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "bench_args.hpp"
#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/memory.hpp"

static int bench_main(int argc, char** argv) {
  hdi::core::reuse_freed_memory();  // as the hdi tool does (no passive OpenMP wait: the geometry uses std::thread)
  using clock = std::chrono::steady_clock;
  std::string rail = std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat";
  std::vector<std::size_t> sizes;
  hdi::airbearing::SurfaceParams sp;
  bool have_rail = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--wall-corners") {
      const auto v = hdi::airbearing::parse_wall_corners(bench::option_value(argc, argv, i));
      if (!v) throw bench::UsageError("--wall-corners: expected reference, strip or round");
      sp.wall_corners = *v;
    } else if (a == "--wall-visibility") {
      const auto v = hdi::airbearing::parse_wall_visibility(bench::option_value(argc, argv, i));
      if (!v) throw bench::UsageError("--wall-visibility: expected reference or rail-order");
      sp.wall_visibility = *v;
    } else if (a == "--adaptive-walls") {
      sp.exact_walls = false;
    } else {
      bench::no_unknown_option(a);
      if (!have_rail) rail = a, have_rail = true;
      else sizes.push_back(static_cast<std::size_t>(bench::to_integer(a, "grid size", 2)));
    }
  }
  if (sizes.empty()) sizes = {257, 513, 1025};
  auto file = hdi::airbearing::read_rail_file(rail);
  for (const auto& w : file.warnings) fmt::print("warning: {}\n", w);
  auto t0 = clock::now();
  hdi::airbearing::SurfaceModel surface(file.geometry, sp);
  double t_build = std::chrono::duration<double>(clock::now() - t0).count();
  fmt::print("geometry {}: {} rails, decomposition {} pieces built in {:.3f} ms; walls: corners {}, visibility {}{}\n",
             rail, file.geometry.rails.size(), surface.piece_count(), 1e3 * t_build, to_string(sp.wall_corners),
             to_string(sp.wall_visibility), sp.exact_walls ? "" : " (adaptive quadrature)");
  fmt::print("{:>6} {:>10} {:>10} {:>12} {:>14} {:>14}\n", "grid", "cells", "faces", "time [s]", "us per cell",
             "integral [nm]");
  const auto& g = file.geometry;
  for (auto n : sizes) {
    hdi::core::Grid2D grid{hdi::core::make_uniform_grid(0, g.length, n), hdi::core::make_uniform_grid(0, g.width, n)};
    auto t1 = clock::now();
    auto gg = hdi::airbearing::build_grid_geometry(surface, grid);
    double dt = std::chrono::duration<double>(clock::now() - t1).count();
    double sum = 0;
    for (const auto& c : gg.cells) sum += c.rect.area() * c.mean_g(1);
    fmt::print("{:>6} {:>10} {:>10} {:>12.3f} {:>14.3f} {:>14.6f}\n", fmt::format("{}^2", n), gg.cells.size(),
               gg.east.size() + gg.north.size(), dt, 1e6 * dt / double(gg.cells.size()),
               1e9 * sum / (g.length * g.width));
  }
  return 0;
}

int main(int argc, char** argv) {
  return bench::run(argc, argv, "usage: bench_geometry [--wall-corners reference|strip|round] [--wall-visibility reference|rail-order]\n"
                           "                      [--adaptive-walls] [rail.dat] [grid sizes...]\n"
                           "  (default: examples/tfc3/rail.dat 257 513 1025)\n", [&] { return bench_main(argc, argv); });
}
