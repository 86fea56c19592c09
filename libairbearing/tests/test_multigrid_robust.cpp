// The multigrid converges on its own (no direct-solver fallback) on tfc3 at the reference attitude for a range of
// grid sizes, uniform and stretched, and each answer satisfies the discrete equations to the tolerance.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/rail_file.hpp"

using namespace hdi::airbearing;

namespace {
// tfc3 at the reference attitude of ../shared/cases/tfc3 (27 mm, 5.5 deg, 10000 rpm, FK, standard air).
struct Tfc3 {
  SliderGeometry g = read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
  // The strip wall rule, on which these cases were built (the residual at the deep recess's oblique corner,
  // docs/reynolds.md). Under the reference's rule (the default since 2026-12-22) the local relaxation gains less at
  // 385^2: factor 0.0617 against 0.0772 without it, 8 cycles each.
  static SurfaceParams strip_walls() {
    SurfaceParams p;
    p.wall_corners = WallCorners::Strip;
    return p;
  }
  SurfaceModel surface{g, strip_walls()};
  DiskMotion motion{10000 * 2 * std::numbers::pi / 60, 27e-3, 5.5 * std::numbers::pi / 180, g.length / 2,
                    g.width / 2};
  Attitude att{6.8718e-9, 117.281e-6, -2.175e-6};
  ReynoldsProblem problem(const hdi::core::Grid2D& grid) const {
    return make_bearing_problem(build_grid_geometry(surface, grid), g, att, motion, standard_air_25c(),
                                FlowModel::FukuiKaneko, att.hm);
  }
  hdi::core::Grid2D uniform(std::size_t nx, std::size_t ny) const {
    return {hdi::core::make_uniform_grid(0, g.length, nx), hdi::core::make_uniform_grid(0, g.width, ny)};
  }
};
}  // namespace

TEST_CASE("multigrid alone converges on tfc3 for many grid sizes", "[airbearing][reynolds][multigrid]") {
  const Tfc3 t;
  const auto& g = t.g;
  for (std::size_t nx : {40u, 65u, 97u, 130u, 161u, 200u}) {
    const std::size_t ny = nx * 3 / 4 + 1;  // not square, odd and even sizes
    hdi::core::GeometricSeriesSpec sx;
    sx.total_points = nx;
    sx.control_points = {0.8 * g.length};
    sx.control_index = {nx * 2 / 3};
    sx.ratios = {1.0, 1.0};  // finer behind 0.8 L
    const hdi::core::Grid2D grid{hdi::core::make_geometric_series_grid(0, g.length, sx),
                                 hdi::core::make_uniform_grid(0, g.width, ny)};
    auto problem = t.problem(grid);
    SolverOptions mg;
    mg.tolerance = 1e-8;
    mg.fallback_to_direct = false;
    std::vector<double> P;
    auto rep = solve_reynolds(problem, P, mg);
    INFO(nx << " x " << ny << ": " << to_string(rep.status) << " after " << rep.iterations << " cycles, residual "
            << rep.residual << " " << rep.message);
    REQUIRE(rep.converged());
    CHECK(rep.iterations <= 30);
    // independent check of the answer: the residual recomputed from scratch
    ReynoldsOperator op(problem);
    std::vector<double> ones(P.size(), 1.0);
    CHECK(op.residual_norm(P) <= 1.01e-8 * op.residual_norm(ones));
  }
}

TEST_CASE("local relaxation removes tfc3's concentrated residual faster, and the answer is the same",
          "[airbearing][reynolds][multigrid]") {
  // On fine tfc3 grids the residual left after a few cycles sits on a handful of nodes at an oblique corner of the
  // deep recess (docs/reynolds.md); the local relaxation works on them. Same discrete equations, same tolerance.
  const Tfc3 t;
  const ReynoldsOperator op(t.problem(t.uniform(385, 385)));
  auto run = [&](double share, std::vector<double>& P) {
    SolverOptions mg;
    mg.tolerance = 1e-9;
    mg.fallback_to_direct = false;
    mg.local_share = share;
    return solve_reynolds(op, P, mg);
  };
  std::vector<double> with, without;
  const auto a = run(0.01, with), b = run(0.0, without);
  REQUIRE(a.converged());
  REQUIRE(b.converged());
  auto mean_factor = [](const SolveReport& r) {  // after the first cycle, as bench_reynolds prints it
    return std::pow(r.history.back() / r.history[1], 1.0 / double(r.history.size() - 2));
  };
  WARN("385^2 cold: " << a.iterations << " cycles, factor " << mean_factor(a) << " with local relaxation; "
                      << b.iterations << " cycles, factor " << mean_factor(b) << " without");
  CHECK(mean_factor(a) < 0.75 * mean_factor(b));
  CHECK(a.iterations < b.iterations);
  double worst = 0;
  for (std::size_t k = 0; k < with.size(); ++k) worst = std::max(worst, std::abs(with[k] - without[k]) / without[k]);
  CHECK(worst < 1e-6);
  // Off also when no centre may be taken.
  SolverOptions none;
  none.tolerance = 1e-9;
  none.fallback_to_direct = false;
  none.local_centres = 0;
  std::vector<double> P;
  const auto c = solve_reynolds(op, P, none);
  CHECK(c.iterations == b.iterations);
}

TEST_CASE("the line sweeps cut into blocks give the same answer with one thread and with two",
          "[airbearing][reynolds][multigrid][threads]") {
  // Blocks of lines are relaxed concurrently, each from the pressures the sweep began with at its first line; the
  // cut depends on the options only, so the thread count must not change a single bit. And the blocked sweep must
  // solve the same discrete equations as the sequential one.
  const Tfc3 t;
  const ReynoldsOperator op(t.problem(t.uniform(201, 157)));

  // One sweep each way from a rough field, 3 blocks, on 1 and on 2 threads; and the residual on 1 and 2 threads.
  std::vector<double> start(op.nx() * op.ny(), 1.0);
  for (std::size_t j = 0; j < op.ny(); ++j)
    for (std::size_t i = 0; i < op.nx(); ++i)
      if (!op.fixed(i, j)) start[i + op.nx() * j] = 1.0 + 2.0 * std::sin(0.05 * double(i)) * std::sin(0.07 * double(j)) + 2.0;
  for (int dir : {0, 1}) {
    auto a = start, b = start, c = start;
    op.relax_lines(a, dir, {}, 3, 1);
    op.relax_lines(b, dir, {}, 3, 2);
    op.relax_lines(c, dir, {}, 1, 1);
    CHECK(a == b);
    CHECK(a != c);  // the blocks do change the sweep (the check above is not trivially met)
    // the first block is exactly the sequential sweep over its lines
    const std::size_t nl = dir == 0 ? op.ny() : op.nx(), first_end = nl / 3;
    bool same_first = true;
    for (std::size_t l = 0; l < first_end; ++l)
      for (std::size_t k = 0; k < (dir == 0 ? op.nx() : op.ny()); ++k) {
        const std::size_t n = dir == 0 ? k + op.nx() * l : l + op.nx() * k;
        same_first = same_first && a[n] == c[n];
      }
    CHECK(same_first);
    // the blocked sweep is still a relaxation of the same equations: it lowers the residual like the plain one
    CHECK(op.residual_norm(a) < 0.9 * op.residual_norm(start));
    std::vector<double> r1, r2;
    op.residual(a, r1, {}, 1);
    op.residual(a, r2, {}, 2);
    CHECK(r1 == r2);
  }

  // More blocks than lines allow (at least 4 lines a block): clamped, still the same with any thread count.
  {
    auto a = start, b = start;
    op.relax_lines(a, 0, {}, 1000, 1);
    op.relax_lines(b, 0, {}, 1000, 2);
    CHECK(a == b);
    CHECK(op.residual_norm(a) < op.residual_norm(start));
  }

  // Whole solves: 2 blocks on every level of at least 1024 nodes, 1 and 2 threads, against one block.
  auto run = [&](int blocks, int threads, std::vector<double>& P) {
    SolverOptions mg;
    mg.tolerance = 1e-9;
    mg.fallback_to_direct = false;
    mg.sweep_blocks = blocks;
    mg.block_min_nodes = 1024;
    mg.threads = threads;
    return solve_reynolds(op, P, mg);
  };
  std::vector<double> p1, p2, p0;
  const auto r1 = run(2, 1, p1), r2 = run(2, 2, p2), r0 = run(1, 1, p0);
  REQUIRE(r1.converged());
  REQUIRE(r0.converged());
  CHECK(r1.history == r2.history);
  CHECK(p1 == p2);
  CHECK(r1.iterations <= r0.iterations + 2);
  double worst = 0;
  for (std::size_t k = 0; k < p0.size(); ++k) worst = std::max(worst, std::abs(p1[k] - p0[k]) / p0[k]);
  CHECK(worst < 1e-6);
}

TEST_CASE("a sweep of a grid with fewer lines than a block needs is one block", "[airbearing][reynolds][threads]") {
  // 3 x 3 nodes, one unknown: the sweep must solve its equation whatever the blocks asked for.
  ReynoldsProblem p;
  p.grid = {hdi::core::make_uniform_grid(0, 1, 3), hdi::core::make_uniform_grid(0, 1, 3)};
  p.film = film_from_nodes(p.grid, hdi::core::Field2D(3, 3, 1.0));
  p.set_uniform_bearing_number(0.0, 0.0);
  p.source.assign(9, 0.0);
  p.source[4] = 1e-3;  // a source at the middle node
  const ReynoldsOperator op(p);
  for (int dir : {0, 1}) {
    std::vector<double> a(9, 1.0), b(9, 1.0);
    op.relax_lines(a, dir, {}, 8, 2);
    op.relax_lines(b, dir, {}, 1, 1);
    CHECK(a == b);
    CHECK(a[4] > 1.0);
  }
}
