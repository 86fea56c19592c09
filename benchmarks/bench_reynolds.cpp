// Benchmark: the Reynolds solvers on tfc3 at the reference attitude (FK slip, standard air, 27 mm, 5.5 deg,
// 10000 rpm; hm 6.8718 nm, pitch 117.281 urad, roll -2.175 urad), uniform grids.
//   bench_reynolds [--no-direct] [--repeat K] [--threads T] [--blocks B] [--block-min N] [grid sizes...]
//   (default 129 257 513 1025; the direct solver runs up to 513; K cold solves per grid, default 5; T multigrid
//   threads, default 0 = all cores; B and N the sweep blocks and the smallest level cut into them, SolverOptions)
// Prints per grid: geometry time, multigrid cold and warm (attitude perturbed by 1 %) cycles, time, mean
// convergence factor per V-cycle, the direct solver's Newton steps and time, and the peak resident memory. The cold
// solve is timed K times, each from P = 1 with a new multigrid hierarchy: the first (which also takes the process's
// first touch of that much memory) and the median and fastest of the K are printed.
#include <fmt/core.h>
#include <sys/resource.h>

#include <ctime>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include "bench_args.hpp"
#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/memory.hpp"

using namespace hdi::airbearing;

namespace {
double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}
double thread_cpu() {  // CPU time of this thread [s]: the figure that other load on the machine disturbs least
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double factor(const SolveReport& r) {  // geometric-mean residual reduction per cycle after the first
  if (r.history.size() < 3) return 0.0;
  const double first = r.history[1], last = r.history.back();
  return std::pow(last / first, 1.0 / double(r.history.size() - 2));
}
}  // namespace

static int bench_main(int argc, char** argv) {
  hdi::core::prefer_passive_openmp_wait(argv);  // as the hdi tool does
  hdi::core::reuse_freed_memory();
  std::vector<std::size_t> sizes;
  bool direct = true;  // --no-direct skips the Newton + UMFPACK column (for profiling the multigrid alone)
  int repeat = 5;
  SolverOptions mg;
  mg.tolerance = 1e-8;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto count = [&](long long min) { return static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a, min)); };
    if (a == "--no-direct") direct = false;
    else if (a == "--threads") mg.threads = count(0);
    else if (a == "--blocks") mg.sweep_blocks = count(1);
    else if (a == "--block-min") mg.block_min_nodes = count(1);
    else if (a == "--repeat") repeat = count(1);
    else {
      bench::no_unknown_option(a);
      sizes.push_back(static_cast<std::size_t>(bench::to_integer(a, "grid size", 2)));
    }
  }
  if (sizes.empty()) sizes = {129, 257, 513, 1025};
  const auto slider = read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
  SurfaceModel surface(slider);
  const double pi = std::numbers::pi;
  DiskMotion motion{10000 * 2 * pi / 60, 27e-3, 5.5 * pi / 180, slider.length / 2, slider.width / 2};
  const Attitude att{6.8718e-9, 117.281e-6, -2.175e-6};
  const Attitude perturbed{att.hm * 1.01, att.pitch * 1.01, att.roll * 1.01};
  fmt::print("tfc3 at the reference attitude, FK slip, relative residual 1e-8; multigrid threads {} (0: all cores), "
             "sweep blocks {} on levels of >= {} nodes\n",
             mg.threads, mg.sweep_blocks, mg.block_min_nodes);
  fmt::print("{:>6} {:>9} | {:>6} {:>8} {:>8} {:>8} {:>8} {:>7} | {:>6} {:>8} {:>7} | {:>6} {:>8} | {:>9} {:>10}\n",
             "grid", "geom s", "cold", "first s", "median s", "best s", "cpu s", "factor", "warm", "s", "factor",
             "newton", "s", "load", "peak MB");
  for (auto n : sizes) {
    hdi::core::Grid2D grid{hdi::core::make_uniform_grid(0, slider.length, n),
                           hdi::core::make_uniform_grid(0, slider.width, n)};
    auto t0 = std::chrono::steady_clock::now();
    auto gg = build_grid_geometry(surface, grid);
    const double tg = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto problem = make_bearing_problem(gg, slider, att, motion, standard_air_25c(), FlowModel::FukuiKaneko, att.hm);
    auto problem_p = make_bearing_problem(gg, slider, perturbed, motion, standard_air_25c(), FlowModel::FukuiKaneko, att.hm);
    std::vector<double> P;
    SolveReport cold;
    std::vector<double> walls, cpus;
    for (int r = 0; r < repeat; ++r) {
      P.clear();
      const double c0 = thread_cpu();
      cold = solve_reynolds(problem, P, mg);
      cpus.push_back(thread_cpu() - c0), walls.push_back(cold.seconds);
    }
    const double first = walls.front();
    std::sort(walls.begin(), walls.end()), std::sort(cpus.begin(), cpus.end());
    const double median = walls[walls.size() / 2], best = walls.front(), cold_cpu = cpus[cpus.size() / 2];
    std::vector<double> Pw;
    (void)solve_reynolds(problem_p, Pw, mg);  // the neighbouring attitude's solution as the warm start
    auto warm = solve_reynolds(problem, Pw, mg);
    ReynoldsOperator op(problem);
    const auto f = pressure_forces(op, P);
    const double load_g = f.total * standard_air_25c().pressure * slider.length * slider.length / 9.80665e-3;
    std::string newton = "-", newton_s = "-";
    if (direct && n <= 513) {
      SolverOptions dir;
      dir.method = SolverOptions::Method::Direct;
      dir.tolerance = 1e-8;
      std::vector<double> Pd;
      auto d = solve_reynolds(problem, Pd, dir);
      newton = fmt::format("{}{}", d.iterations, d.converged() ? "" : "!");
      newton_s = fmt::format("{:.3f}", d.seconds);
    }
    fmt::print("{:>6} {:>9.3f} | {:>5}{} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>7.3f} | {:>5}{} {:>8.3f} {:>7.3f} | {:>6} "
               "{:>8} | {:>9.4f} {:>10.0f}\n",
               fmt::format("{}^2", n), tg, cold.iterations, cold.converged() ? " " : "!", first, median, best, cold_cpu,
               factor(cold),
               warm.iterations, warm.converged() ? " " : "!", warm.seconds, factor(warm), newton, newton_s, load_g,
               peak_mb());
  }
  fmt::print("cold: full multigrid from P = 1 (the FMG pass counts as one cycle); warm: from the solution at an\n"
             "attitude 1 % away; factor: mean residual reduction per V-cycle after the first; load in grams\n"
             "(air bearing force, positive minus suction); '!' marks a solve that did not converge; cold solves timed\n"
             "{} times each: the first, the median and the fastest wall time, and the median CPU time of the calling\n"
             "thread (with more than one thread, not the whole solve's CPU time).\n", repeat);
  return 0;
}

int main(int argc, char** argv) {
  return bench::run(argc, argv, "usage: bench_reynolds [--no-direct] [--repeat K] [--threads T] [--blocks B] [--block-min N] [grid sizes...]\n"
                                "  (default 129 257 513 1025)\n", [&] { return bench_main(argc, argv); });
}
