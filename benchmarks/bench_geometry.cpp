// Benchmark: time to build the exact cell and face moments of tfc3 on uniform grids.
//   bench_geometry [rail.dat] [grid sizes...]     (default: examples/tfc3/rail.dat 257 513 1025)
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
  std::string rail = argc > 1 ? argv[1] : std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat";
  std::vector<std::size_t> sizes;
  for (int i = 1; i < argc; ++i) bench::no_unknown_option(argv[i]);
  for (int i = 2; i < argc; ++i) sizes.push_back(static_cast<std::size_t>(bench::to_integer(argv[i], "grid size", 2)));
  if (sizes.empty()) sizes = {257, 513, 1025};
  auto file = hdi::airbearing::read_rail_file(rail);
  auto t0 = clock::now();
  hdi::airbearing::SurfaceModel surface(file.geometry);
  double t_build = std::chrono::duration<double>(clock::now() - t0).count();
  fmt::print("geometry {}: {} rails, decomposition {} pieces built in {:.3f} ms\n", rail, file.geometry.rails.size(),
             surface.piece_count(), 1e3 * t_build);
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
  return bench::run(argc, argv, "usage: bench_geometry [rail.dat] [grid sizes...]     (default: examples/tfc3/rail.dat 257 513 1025)\n", [&] { return bench_main(argc, argv); });
}
