// Benchmark: the steady flying attitude of tfc3 (../shared/cases/tfc3 conditions) on uniform and adaptive grids.
//   bench_fly [--passes K] [--pivot UM] [--wall-depth D] [--wall-tolerance T] [adaptive grid options] [grids: N or NxM...] (see --help)
//   0, 1 and 2; UM the air drag moment arm in um, default the slider thickness, 0 for a planar balance)
// Prints per grid and kind: hm, pitch, roll, FH at the first point of interest, geometry and solve times,
// attitude updates, Reynolds solves, V-cycles, peak memory. Reference (CML Quick4): grid-converged hm 7.00 nm,
// pitch 123.6 urad, roll -6.1 urad; 193^2 adaptive 6.8718 nm / 117.281 / -2.175.
#include <fmt/core.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <numbers>
#include <string>

#include "hdi/airbearing/adaptive_steady.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "bench_args.hpp"
#include "hdi/core/memory.hpp"

using namespace hdi::airbearing;

namespace {
constexpr const char* usage =
    "usage: bench_fly [--passes K] [--pivot UM] [--wall-depth D] [--wall-tolerance T] [--difmax-x R] [--difmax-y R]\n"
    "                 [--decay-x D] [--decay-y D] [--geometry-weight G] [--round-corners] [--adaptive-walls]\n"
    "                 [--wall-corners reference|strip|round] [--wall-visibility reference|rail-order]\n"
    "                 [--per-pass] [--residual E] [--drag reference|consistent] [--gravity G] [--error] [--max-cell C]\n"
    "                 [grid sizes: N or NxM ...]\n"
    "  K adaptive passes (repeatable; default 0, 1 and 2), UM the drag moment arm in um (default the slider\n"
    "  thickness, 0 for a planar balance), D and T the adaptive wall quadrature's depth and tolerance (SurfaceParams;\n"
    "  used with --adaptive-walls, which replaces the exact wall rule by the adaptive one); --wall-corners and\n"
    "  --wall-visibility: what rail.dat's walls mean (SurfaceParams; default reference for both; --round-corners is\n"
    "  --wall-corners round);\n"
    "  grids default to 129 193 257 385 513; R, D, G: the adaptive grid's Max/Min, decay and geometry weight\n"
    "  (AdaptiveGridOptions; defaults run.dat's 100 / 40 and 50, and 1); --per-pass: each pass's grid, solve time,\n"
    "  Reynolds solves, V-cycles and the imbalance after each attitude evaluation; E: the Reynolds solves' relative\n"
    "  residual (default 1e-8; tfc3's run.dat asks for 1e-7, akmax, which `hdi fly` uses); --drag: the air drag's\n"
    "  model (default consistent; reference: the reference solver's, issue 19); G: the load's gravity (default\n"
    "  9.80665 m/s^2; the reference's 9.81); --error: each answer's Richardson error estimate (one more solve on\n"
    "  a grid of half the intervals); C: AdaptiveGridOptions::max_cell_factor (default 3, 0 none)\n";

int bench_main(int argc, char** argv) {
  std::vector<std::pair<std::size_t, std::size_t>> sizes;  // nx, ny
  std::vector<int> pass_counts;
  double pivot_um = -1;  // load point height above the ABS (drag moment arm); negative: the slider thickness
  SurfaceParams sp;
  DragSettings drag;       // --drag: the air drag's model (default consistent; tfc3's accommodation 1: sigma 1)
  double gravity = 9.80665;  // --gravity: the load's 0.8 g in newtons (the reference uses 9.81)
  AdaptiveGridOptions grid_opts;  // run.dat's tfc3 values are the defaults (Max/Min 100 / 40, decay 50)
  bool per_pass = false;
  bool estimate = false;  // --error: the Richardson error estimate of each answer (one more solve on half the grid)
  SteadyOptions steady;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--passes") pass_counts.push_back(static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a)));
    else if (a == "--pivot") pivot_um = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--drag") {
      const std::string v(bench::option_value(argc, argv, i));
      const auto m = parse_drag_model(v);
      if (!m) {
        fmt::print(stderr, "bench_fly: --drag: expected reference or consistent, got '{}'\n", v);
        return 2;
      }
      drag.model = *m;
    } else if (a == "--gravity") gravity = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--wall-depth")
      sp.wall_max_depth = static_cast<int>(bench::to_integer(bench::option_value(argc, argv, i), a));
    else if (a == "--wall-tolerance") sp.wall_tolerance = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--round-corners") sp.wall_corners = WallCorners::Round;
    else if (a == "--adaptive-walls") sp.exact_walls = false;
    else if (a == "--wall-corners") {
      const auto v = parse_wall_corners(bench::option_value(argc, argv, i));
      if (!v) throw bench::UsageError("--wall-corners: expected reference, strip or round");
      sp.wall_corners = *v;
    } else if (a == "--wall-visibility") {
      const auto v = parse_wall_visibility(bench::option_value(argc, argv, i));
      if (!v) throw bench::UsageError("--wall-visibility: expected reference or rail-order");
      sp.wall_visibility = *v;
    }
    else if (a == "--per-pass") per_pass = true;
    else if (a == "--error") estimate = true;
    else if (a == "--max-cell") grid_opts.max_cell_factor = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--residual") steady.reynolds.tolerance = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--difmax-x") grid_opts.difmax_x = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--difmax-y") grid_opts.difmax_y = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--decay-x") grid_opts.decay_x = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--decay-y") grid_opts.decay_y = bench::to_number(bench::option_value(argc, argv, i), a);
    else if (a == "--geometry-weight")
      grid_opts.geometry_weight_x = grid_opts.geometry_weight_y = bench::to_number(bench::option_value(argc, argv, i), a);
    else {
      bench::no_unknown_option(a);
      sizes.push_back(bench::to_grid(a));
    }
  }
  if (sizes.empty()) sizes = {{129, 129}, {193, 193}, {257, 257}, {385, 385}, {513, 513}};
  if (pass_counts.empty()) pass_counts = {0, 1, 2};
  const auto g = read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
  SurfaceModel surface(g, sp);
  const double pi = std::numbers::pi;
  const DiskMotion motion{10000 * 2 * pi / 60, 27e-3, 5.5 * pi / 180, g.length / 2, g.width / 2};
  SuspensionLoad load;
  load.force = 0.8e-3 * gravity;
  load.x = g.length / 2 + 63e-6, load.y = g.width / 2;
  load.pitch_torque = 0.32e-6;
  load.pivot_height = pivot_um < 0 ? -1.0 : pivot_um * 1e-6;
  if (auto problems = steady.validate(); !problems.empty()) {
    fmt::print(stderr, "bench_fly: --residual: {}\n", problems.front());
    return 2;
  }
  fmt::print("walls: corners {}, visibility {}{}\n", to_string(sp.wall_corners), to_string(sp.wall_visibility),
             sp.exact_walls ? "" : " (adaptive quadrature)");
  fmt::print("tfc3 fly height, FK slip, standard air 25 C, load error 1e-4, Reynolds residual {:g}; adaptive: run.dat's\n"
             "Max/Min 100 / 40, ", steady.reynolds.tolerance);
  fmt::print("decay 50, from the uniform grid of the same size (passes = adaptations after the first solve);\n"
             "air drag {} (moment arm, the pivot height, {}); load 0.8 g at g = {:g} m/s^2; peak MB is the process's so far (give one grid for its own)\n",
             to_string(drag.model),
             pivot_um < 0 ? fmt::format("{:.0f} um (the slider thickness)", g.thickness * 1e6)
                          : fmt::format("{:g} um", pivot_um),
             gravity);
  fmt::print("{:>6} {:>8} {:>9} {:>10} {:>9} {:>9} | {:>7} {:>7} | {:>6} {:>7} | {:>8}\n", "grid", "kind", "hm nm",
             "pitch ur", "roll ur", "FH1 nm", "geom s", "solve s", "solves", "cycles", "peak MB");
  for (auto [n, m] : sizes)
    for (int passes : pass_counts) {
      AdaptiveSteadyOptions ao;
      ao.passes = passes;
      ao.grid = grid_opts;
      ao.estimate_error = estimate;
      const hdi::core::Grid2D initial{hdi::core::make_uniform_grid(0, g.length, n),
                                      hdi::core::make_uniform_grid(0, g.width, m)};
      auto res = solve_steady_adaptive(surface, g, initial, motion, standard_air_25c(),
                                       FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw,
                                       {5e-9, 100e-6, 0.0}, load, steady, ao,
                                       [&](SteadySolver& s) { s.set_drag(drag); });
      const auto& rep = res.report;
      rusage u{};
      getrusage(RUSAGE_SELF, &u);
      const auto& p = g.points_of_interest[0];
      fmt::print("{:>6} {:>8} {:>9.4f} {:>10.3f} {:>9.3f} {:>9.4f} | {:>7.2f} {:>7.2f} | {:>6} {:>7} | {:>8.0f} {}\n",
                 n == m ? fmt::format("{}^2", n) : fmt::format("{}x{}", n, m), passes == 0 ? "uniform" : fmt::format("adapt {}", passes),
                 rep.attitude.hm * 1e9, rep.attitude.pitch * 1e6, rep.attitude.roll * 1e6,
                 surface.spacing(rep.attitude, p.x, p.y) * 1e9, res.geometry_seconds, rep.seconds,
                 rep.reynolds_solves, rep.cycles, static_cast<double>(u.ru_maxrss) / 1024.0,
                 rep.converged() ? "" : "(not converged)");
      if (estimate) {
        const auto& e = res.error;
        if (e.valid)
          fmt::print("{:>22} error estimate (converged - this; coarse {}x{}, order {:g}): hm {:+.4f} nm, pitch {:+.3f} "
                     "urad, roll {:+.3f} urad -> {:.4f} / {:.3f} / {:.3f}\n",
                     "", e.coarse_nx, e.coarse_ny, e.order, e.hm * 1e9, e.pitch * 1e6, e.roll * 1e6,
                     (rep.attitude.hm + e.hm) * 1e9, (rep.attitude.pitch + e.pitch) * 1e6,
                     (rep.attitude.roll + e.roll) * 1e6);
        else
          fmt::print("{:>22} no error estimate: {}\n", "", e.note);
      }
      if (per_pass)  // the grids solved on are the coarse start grids (if any), then one per pass
        for (std::size_t k = 0; k < res.passes.size(); ++k) {
          const auto& pr = res.passes[k];
          const auto [px, py] = res.grids[res.grids.size() - res.passes.size() + k];
          std::string hist;
          for (double v : pr.history) hist += fmt::format(" {:.1e}", v);
          fmt::print("{:>22} {}: {}x{}, solve {:.3f} s, {} solves, {} cycles; imbalance{}\n", "pass", k, px, py,
                     pr.seconds, pr.reynolds_solves, pr.cycles, hist);
        }
      std::fflush(stdout);
    }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  hdi::core::prefer_passive_openmp_wait(argv);  // as the hdi tool does
  hdi::core::reuse_freed_memory();
  return bench::run(argc, argv, usage, [&] { return bench_main(argc, argv); });
}
