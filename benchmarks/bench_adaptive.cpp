// Benchmark: uniform against adapted grids for tfc3 at the reference attitude (FK slip, standard air, 27 mm,
// 5.5 deg, 10000 rpm; hm 6.8718 nm, pitch 117.281 urad, roll -2.175 urad).
//   bench_adaptive [reference size] [grid sizes...]   (default 769, then 129 193 257)
// Adapted grid n^2: a first solution on the uniform n^2 grid, adapt_grid with the default options (run.dat
// defaults: difmax 100 / 40, decay 50, maximum gradient, rail-edge snapping) to n^2, and the solution there; its
// wall time counts both solutions, both geometry builds and the adaptation. Prints the net load, the air bearing
// force (positive and suction parts), the centre of pressure and their errors against the uniform reference.
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "bench_args.hpp"
#include "hdi/airbearing/adaptive_grid.hpp"
#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/memory.hpp"

using namespace hdi::airbearing;
using hdi::core::Grid2D;

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Run {
  double load = 0, positive = 0, negative = 0, x_cp = 0, y_cp = 0;  // [g], [g], [g], [mm], [mm]
  std::vector<double> P;
  bool converged = false;
};

Run solve(const SliderGeometry& slider, const SurfaceModel& surface, const Grid2D& grid) {
  const double pi = std::numbers::pi;
  const DiskMotion motion{10000 * 2 * pi / 60, 27e-3, 5.5 * pi / 180, slider.length / 2, slider.width / 2};
  const Attitude att{6.8718e-9, 117.281e-6, -2.175e-6};
  const auto gg = build_grid_geometry(surface, grid);
  const auto problem = make_bearing_problem(gg, slider, att, motion, standard_air_25c(), FlowModel::FukuiKaneko, att.hm);
  Run r;
  SolverOptions opt;
  opt.tolerance = 1e-9;
  r.converged = solve_reynolds(problem, r.P, opt).converged();
  const auto f = pressure_forces(ReynoldsOperator(problem), r.P);
  const double grams = standard_air_25c().pressure * slider.length * slider.length / 9.80665e-3;
  r.load = f.total * grams, r.positive = f.positive * grams, r.negative = f.negative * grams;
  r.x_cp = f.x_center * slider.length * 1e3, r.y_cp = f.y_center * slider.length * 1e3;
  return r;
}

Grid2D uniform(const SliderGeometry& slider, std::size_t n) {
  return {hdi::core::make_uniform_grid(0, slider.length, n), hdi::core::make_uniform_grid(0, slider.width, n)};
}
}  // namespace

static int bench_main(int argc, char** argv) {
  hdi::core::prefer_passive_openmp_wait(argv);  // as the hdi tool does
  hdi::core::reuse_freed_memory();
  std::size_t reference = 769;
  std::vector<std::size_t> sizes;
  for (int i = 1; i < argc; ++i) bench::no_unknown_option(argv[i]);
  if (argc > 1) reference = static_cast<std::size_t>(bench::to_integer(argv[1], "reference size", 2));
  for (int i = 2; i < argc; ++i) sizes.push_back(static_cast<std::size_t>(bench::to_integer(argv[i], "grid size", 2)));
  if (sizes.empty()) sizes = {129, 193, 257};
  const auto slider = read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
  const SurfaceModel surface(slider);

  fmt::print("tfc3 at the reference attitude, FK slip, relative residual 1e-9\n");
  auto t0 = Clock::now();
  const Run ref = solve(slider, surface, uniform(slider, reference));
  const double t_ref = since(t0);
  fmt::print("{:>18} {:>9} {:>9} {:>9} {:>8} {:>8} | {:>8} {:>8} {:>8} | {:>7}\n", "grid", "load g", "+ g", "- g",
             "xcp mm", "ycp mm", "dload %", "dxcp um", "dycp um", "s");
  auto row = [&](const std::string& name, const Run& r, double t) {
    fmt::print("{:>18} {:>9.5f} {:>9.5f} {:>9.5f} {:>8.5f} {:>8.5f} | {:>8.3f} {:>8.3f} {:>8.3f} | {:>7.2f}{}\n", name,
               r.load, r.positive, r.negative, r.x_cp, r.y_cp, 100 * (r.load - ref.load) / ref.load,
               1e3 * (r.x_cp - ref.x_cp), 1e3 * (r.y_cp - ref.y_cp), t, r.converged ? "" : " (not converged)");
  };
  row(fmt::format("uniform {}^2", reference), ref, t_ref);
  for (auto n : sizes) {
    t0 = Clock::now();
    const Run u = solve(slider, surface, uniform(slider, n));
    const double t_u = since(t0);
    row(fmt::format("uniform {}^2", n), u, t_u);
    t0 = Clock::now();
    const auto grid = adapt_grid(uniform(slider, n), u.P, n, n, slider);
    const Run a = solve(slider, surface, grid);
    const double t_a = t_u + since(t0);
    row(fmt::format("adapted {}^2", n), a, t_a);
    // A second adaptation, from the adapted solution.
    t0 = Clock::now();
    const auto grid2 = adapt_grid(grid, a.P, n, n, slider);
    const Run a2 = solve(slider, surface, grid2);
    row(fmt::format("adapted twice {}^2", n), a2, t_a + since(t0));
  }
  fmt::print("load: net air bearing force (+ pressure, - suction) in grams; d*: differences to the uniform {}^2\n"
             "reference; s: wall time (adapted: the uniform first solution, the adaptation and the second solution).\n",
             reference);
  return 0;
}

int main(int argc, char** argv) {
  return bench::run(argc, argv, "usage: bench_adaptive [reference size] [grid sizes...]   (default 769, then 129 193 257)\n", [&] { return bench_main(argc, argv); });
}
