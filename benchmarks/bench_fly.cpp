// Benchmark: the steady flying attitude of tfc3 (../shared/cases/tfc3 conditions) on uniform grids.
//   bench_fly [grid sizes...]   (default 129 193 257 385 513)
// Prints per grid: hm, pitch, roll, FH at the first point of interest, geometry and solve times, attitude
// updates, Reynolds solves, V-cycles, peak memory. Reference (CML Quick4): grid-converged hm 7.00 nm,
// pitch 123.6 urad, roll -6.1 urad; 193^2 adaptive 6.8718 nm / 117.281 / -2.175.
#include <fmt/core.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <numbers>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/steady.hpp"

using namespace hdi::airbearing;

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::strtoul(argv[i], nullptr, 10));
  if (sizes.empty()) sizes = {129, 193, 257, 385, 513};
  const auto g = read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
  SurfaceModel surface(g);
  const double pi = std::numbers::pi;
  const DiskMotion motion{10000 * 2 * pi / 60, 27e-3, 5.5 * pi / 180, g.length / 2, g.width / 2};
  SuspensionLoad load;
  load.force = 0.8 * 9.80665e-3;
  load.x = g.length / 2 + 63e-6, load.y = g.width / 2;
  load.pitch_torque = 0.32e-6;
  fmt::print("tfc3 fly height, FK slip, standard air 25 C, uniform grids, load error 1e-4\n");
  fmt::print("{:>6} {:>9} {:>10} {:>9} {:>9} | {:>7} {:>7} | {:>5} {:>6} {:>7} | {:>8}\n", "grid", "hm nm", "pitch ur",
             "roll ur", "FH1 nm", "geom s", "solve s", "upd", "solves", "cycles", "peak MB");
  for (auto n : sizes) {
    auto t0 = std::chrono::steady_clock::now();
    auto gg = build_grid_geometry(surface, {hdi::core::make_uniform_grid(0, g.length, n),
                                            hdi::core::make_uniform_grid(0, g.width, n)});
    const double tg = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    SteadySolver solver(gg, g, motion, standard_air_25c(), FlowFactor(FlowModel::FukuiKaneko));
    SteadyOptions opt;
    auto rep = solver.solve({5e-9, 100e-6, 0.0}, load, opt);
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const auto& p = g.points_of_interest[0];
    fmt::print("{:>6} {:>9.4f} {:>10.3f} {:>9.3f} {:>9.4f} | {:>7.2f} {:>7.2f} | {:>5} {:>6} {:>7} | {:>8.0f} {}\n",
               fmt::format("{}^2", n), rep.attitude.hm * 1e9, rep.attitude.pitch * 1e6, rep.attitude.roll * 1e6,
               surface.spacing(rep.attitude, p.x, p.y) * 1e9, tg, rep.seconds, rep.iterations, rep.reynolds_solves,
               rep.cycles, static_cast<double>(u.ru_maxrss) / 1024.0, rep.converged() ? "" : "(not converged)");
  }
  return 0;
}
