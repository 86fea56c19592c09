#include <catch2/catch.hpp>
#include <cstdint>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "hdi/airbearing/adaptive_grid.hpp"
#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/reynolds.hpp"
#include "hdi/core/error.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;
using hdi::core::Grid1D;
using hdi::core::Grid2D;
using hdi::core::make_uniform_grid;
using hdi::test::bare_slider;

namespace {
constexpr double kPi = std::numbers::pi;

std::vector<double> linspace(double a, double b, std::size_t n) { return make_uniform_grid(a, b, n).nodes(); }

// Cell densities 1 / dx of a grid, normalized so that a uniform grid gives 1.
std::vector<double> cell_density(const Grid1D& g) {
  std::vector<double> d(g.size() - 1);
  const double mean = g.length() / double(g.size() - 1);
  for (std::size_t i = 0; i + 1 < g.size(); ++i) d[i] = mean / g.spacing(i);
  return d;
}
double max_over_min(const std::vector<double>& v) {
  auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi / *lo;
}
bool strictly_increasing(const Grid1D& g) {
  for (std::size_t i = 1; i < g.size(); ++i)
    if (!(g[i] > g[i - 1])) return false;
  return true;
}
double min_neighbour_ratio(const Grid1D& g) {
  double r = 1.0;
  for (std::size_t i = 0; i + 2 < g.size(); ++i)
    r = std::min(r, std::min(g.spacing(i), g.spacing(i + 1)) / std::max(g.spacing(i), g.spacing(i + 1)));
  return r;
}
std::size_t nodes_in(const Grid1D& g, double a, double b) {
  return static_cast<std::size_t>(std::count_if(g.nodes().begin(), g.nodes().end(), [&](double v) { return v >= a && v <= b; }));
}
bool on_node(const Grid1D& g, double v) { return std::find(g.nodes().begin(), g.nodes().end(), v) != g.nodes().end(); }
// A face (midpoint of two neighbouring nodes) at v + side 1e-3 h, h that cell's spacing (snap_faces_to_edges'
// default offset).
bool face_beside(const Grid1D& g, double v, int side) {
  for (std::size_t k = 0; k + 1 < g.size(); ++k) {
    const double h = g[k + 1] - g[k], f = 0.5 * (g[k] + g[k + 1]);
    if (std::abs(f - (v + side * 1e-3 * h)) <= 1e-12 * g.back()) return true;
  }
  return false;
}
bool face_upstream_of(const Grid1D& g, double v) { return face_beside(g, v, -1); }

// A step weight: 0 on [0, 1/2), 1 on [1/2, 1].
std::vector<double> step_weights(const std::vector<double>& s) {
  std::vector<double> w(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) w[i] = s[i] >= 0.5 ? 1.0 : 0.0;
  return w;
}

// Where the cell density of a grid first rises through the fraction f of its range (cell midpoints interpolated).
double crossing(const Grid1D& g, double f) {
  const auto d = cell_density(g);
  auto [lo, hi] = std::minmax_element(d.begin(), d.end());
  const double level = *lo + f * (*hi - *lo);
  for (std::size_t i = 0; i + 1 < d.size(); ++i)
    if (d[i] < level && d[i + 1] >= level) {
      const double x0 = 0.5 * (g[i] + g[i + 1]), x1 = 0.5 * (g[i + 1] + g[i + 2]);
      return x0 + (level - d[i]) / (d[i + 1] - d[i]) * (x1 - x0);
    }
  return -1.0;
}

// tfc3 at the reference attitude of ../shared/cases/tfc3 (CML Air 193^2 adaptive answer): FK slip, standard air.
struct Tfc3Run {
  double load = 0, x_cp = 0, y_cp = 0;  // normalized force integral of (P - 1), centre of pressure (X, Y)
  std::vector<double> P;
  bool converged = false;
};
Tfc3Run run_tfc3(const SliderGeometry& slider, const SurfaceModel& surface, const Grid2D& grid) {
  DiskMotion m{10000 * 2 * kPi / 60, 27e-3, 5.5 * kPi / 180, slider.length / 2, slider.width / 2};
  const Attitude att{6.8718e-9, 117.281e-6, -2.175e-6};
  auto gg = build_grid_geometry(surface, grid);
  auto problem = make_bearing_problem(gg, slider, att, m, standard_air_25c(), FlowModel::FukuiKaneko, att.hm);
  Tfc3Run r;
  SolverOptions opt;
  opt.tolerance = 1e-9;
  r.converged = solve_reynolds(problem, r.P, opt).converged();
  ReynoldsOperator op(problem);
  const auto f = pressure_forces(op, r.P);
  r.load = f.total, r.x_cp = f.x_center, r.y_cp = f.y_center;
  return r;
}
}  // namespace

TEST_CASE("equidistributing a linear density reproduces the analytic inverse CDF", "[airbearing][adaptive]") {
  // w = 1 + a x on [0, 1]: integral x + a x^2 / 2 = T gives x = (sqrt(1 + 2 a T) - 1) / a.
  const std::vector<double> s{0.0, 0.05, 0.3, 0.31, 0.6, 0.87, 1.0};
  for (double a : {4.0, -0.8, 40.0}) {
    std::vector<double> w(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) w[k] = 1.0 + a * s[k];
    const std::size_t n = 41;
    const auto g = equidistribute(s, w, n);
    REQUIRE(g.size() == n);
    CHECK(g.front() == 0.0);
    CHECK(g.back() == 1.0);
    const double total = 1.0 + a / 2.0;
    double err = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double T = total * double(i) / double(n - 1);
      err = std::max(err, std::abs(g[i] - (std::sqrt(1.0 + 2.0 * a * T) - 1.0) / a));
    }
    INFO("a = " << a);
    CHECK(err < 1e-10);  // the density is linear on every piece, so the root is exact up to round-off
  }
}

TEST_CASE("difmax 1 gives the uniform grid exactly", "[airbearing][adaptive]") {
  const auto s = linspace(0.0, 2e-3, 101);
  std::vector<double> w(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) w[k] = std::abs(std::sin(5000.0 * s[k]));
  const auto d = density_from_weights(s, w, 1.0, 50.0);
  for (double v : d) REQUIRE(v == 1.0);
  CHECK(equidistribute(s, d, 77).nodes() == make_uniform_grid(0.0, 2e-3, 77).nodes());

  // The same through adapt_grid on a real pressure-like field, snapping off.
  const auto slider = bare_slider(1e-3, 0.8e-3, 1e-6);
  Grid2D grid{make_uniform_grid(0, slider.length, 33), make_uniform_grid(0, slider.width, 25)};
  std::vector<double> P(33 * 25);
  for (std::size_t j = 0; j < 25; ++j)
    for (std::size_t i = 0; i < 33; ++i) P[i + 33 * j] = 1.0 + std::exp(-std::pow((grid.x[i] - 0.8e-3) / 0.1e-3, 2));
  AdaptiveGridOptions opt;
  opt.difmax_x = opt.difmax_y = 1.0;
  auto out = adapt_grid(grid, P, 57, 41, slider, opt);
  CHECK(out.x.nodes() == make_uniform_grid(0, slider.length, 57).nodes());
  CHECK(out.y.nodes() == make_uniform_grid(0, slider.width, 41).nodes());
}

TEST_CASE("a uniform pressure gives the uniform grid", "[airbearing][adaptive]") {
  const auto slider = bare_slider(1e-3, 0.8e-3, 1e-6);
  Grid2D grid{make_uniform_grid(0, slider.length, 17), make_uniform_grid(0, slider.width, 9)};
  const std::vector<double> P(17 * 9, 1.0);
  auto out = adapt_grid(grid, P, 129, 65, slider);
  CHECK(out.x.nodes() == make_uniform_grid(0, slider.length, 129).nodes());
  CHECK(out.y.nodes() == make_uniform_grid(0, slider.width, 65).nodes());
  // With rails the uniform grid is only snapped onto their edges.
  auto railed = slider;
  railed.rails.push_back(hdi::test::rect_rail(0.2013e-3, 0.1e-3, 0.7e-3, 0.3e-3, 0.0));
  auto snapped = adapt_grid(grid, P, 129, 65, railed);
  CHECK(snapped.x.nodes() ==
        snap_faces_to_edges(make_uniform_grid(0, slider.length, 129), rail_edge_coordinates(railed, 0)).nodes());
  CHECK(face_upstream_of(snapped.x, 0.2013e-3));
  // y edges: the face on the raised side, the rail's (recess 0 on a 1 um base): above y = 0.1 mm, below 0.3 mm.
  const auto ey = rail_edge_coordinates(railed, 1);
  REQUIRE(ey == std::vector<double>{0.1e-3, 0.3e-3});
  CHECK(raised_sides(railed, 1, ey) == std::vector<int>{1, -1});
  CHECK(raised_sides(railed, 0, rail_edge_coordinates(railed, 0)) == std::vector<int>{1, -1});  // x = 0.2013, 0.7 mm
  CHECK(snapped.y.nodes() ==
        snap_faces_to_edges(make_uniform_grid(0, slider.width, 65), ey, 0.3, 1e-3, {1, -1}).nodes());
  CHECK(face_beside(snapped.y, 0.1e-3, 1));
  CHECK(face_beside(snapped.y, 0.3e-3, -1));
  // Nodes instead of faces when asked.
  AdaptiveGridOptions nodes;
  nodes.snap_x_faces = nodes.snap_y_faces = false;
  const auto with_nodes = adapt_grid(grid, P, 129, 65, railed, nodes);
  CHECK(on_node(with_nodes.x, 0.2013e-3));
  CHECK(on_node(with_nodes.y, 0.1e-3));
  CHECK(on_node(with_nodes.y, 0.3e-3));
}

TEST_CASE("the density ratio of a grid adapted to a step weight equals difmax", "[airbearing][adaptive]") {
  const auto s = linspace(0.0, 1.0, 2001);
  const auto w = step_weights(s);
  for (double difmax : {5.0, 20.0, 100.0}) {
    const auto d = density_from_weights(s, w, difmax, 50.0);
    CHECK(max_over_min(d) == Approx(difmax).epsilon(1e-12));  // the map sends the extremes to 1 and difmax
    const auto g = equidistribute(s, d, 1025);
    INFO("difmax = " << difmax);
    // The cells farthest from the step see the plateaus (the kernel tail there is below 1e-9).
    CHECK(max_over_min(cell_density(g)) == Approx(difmax).epsilon(0.03));
    CHECK(strictly_increasing(g));
  }
}

TEST_CASE("the density floor is the fixed point f = mean(max(w, f)) / factor", "[airbearing][adaptive]") {
  // w = 1 on [0, 0.9], 100 on (0.9, 1] (a jump over 1e-9): for factor 3 the floor f > 1 solves
  // f = (0.9 f + 0.1 * 100) / 3 (to the jump's 1e-9 width), so f = 10 / 2.1 = 4.76190476.
  std::vector<double> s = {0.0, 0.9, 0.9 + 1e-9, 1.0}, w = {1.0, 1.0, 100.0, 100.0};
  const auto d = floor_density(s, w, 3.0);
  CHECK(d[0] == Approx(10.0 / 2.1).epsilon(1e-8));
  CHECK(d[1] == d[0]);
  CHECK(d[2] == 100.0);  // above the floor: unchanged
  // No floor asked for, or a floor below the density everywhere: unchanged.
  CHECK(floor_density(s, w, 0.0) == w);
  const std::vector<double> flat = {2.0, 2.0, 2.0, 2.0};
  CHECK(floor_density(s, flat, 3.0) == flat);
  CHECK_THROWS_AS(floor_density(s, {1.0, 2.0}, 3.0), hdi::ConfigError);
}

TEST_CASE("with the floor no equidistributed cell is much larger than factor times the uniform cell",
          "[airbearing][adaptive]") {
  // A weight with a peak difmax 100 times the floor elsewhere: without the floor the far cells are about
  // mean(w) / 1 times the uniform cell (here > 10); with it, at most factor times (the density is floored at the
  // samples and linear between them, so a cell next to a steep rise may come out a little larger: 2 % allowed).
  const auto s = linspace(0.0, 1.0, 2001);
  std::vector<double> w(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) w[i] = std::exp(-std::pow((s[i] - 0.8) / 0.05, 2));
  const auto d = density_from_weights(s, w, 100.0, 50.0);
  for (double factor : {2.0, 3.0, 5.0}) {
    INFO("factor " << factor);
    const auto raw = equidistribute(s, d, 257), floored = equidistribute(s, floor_density(s, d, factor), 257);
    double raw_max = 0, max = 0;
    for (std::size_t i = 0; i + 1 < 257; ++i)
      raw_max = std::max(raw_max, raw.spacing(i)), max = std::max(max, floored.spacing(i));
    CHECK(raw_max > 10.0 / 256);
    CHECK(max <= 1.02 * factor / 256);
    CHECK(max >= 0.9 * factor / 256);  // the floor binds: the far cells are about factor times the uniform one
  }
}

TEST_CASE("a larger decay factor gives a sharper density transition", "[airbearing][adaptive]") {
  // The kernel exp(-a |x - x'|) smooths a unit step into 1/2 exp(-a d) on either side: the 10 % to 90 % rise
  // is 2 ln 5 / a wide (a = decay / L, L = 1); the grid resolves it with cells of ~1e-3.
  const auto s = linspace(0.0, 1.0, 4001);
  const auto w = step_weights(s);
  double previous = 1e9;
  for (double decay : {12.5, 25.0, 50.0, 100.0}) {
    const auto g = equidistribute(s, density_from_weights(s, w, 20.0, decay), 2049);
    const double width = crossing(g, 0.9) - crossing(g, 0.1);
    INFO("decay " << decay << ": transition width " << width);
    CHECK(width == Approx(2.0 * std::log(5.0) / decay).epsilon(0.05));  // 5 %: the cell-midpoint interpolation
    CHECK(width < previous);
    previous = width;
  }
}

TEST_CASE("a refinement band multiplies the local density by its amount", "[airbearing][adaptive]") {
  const auto s = linspace(0.0, 1.0, 2001);
  const std::vector<double> w(s.size(), 0.0);
  for (double k : {4.0, 0.5}) {
    const auto d = density_from_weights(s, w, 100.0, 50.0, {{0.3, 0.5, k}});
    const auto g = equidistribute(s, d, 513);
    double inside = 0, outside = 0;
    int ni = 0, no = 0;
    for (std::size_t i = 0; i + 1 < g.size(); ++i) {
      const double dens = 1.0 / g.spacing(i);
      if (g[i] >= 0.3 + 0.01 && g[i + 1] <= 0.5 - 0.01) inside += dens, ++ni;
      if (g[i + 1] <= 0.3 - 0.01 || g[i] >= 0.5 + 0.01) outside += dens, ++no;
    }
    INFO("amount " << k);
    CHECK((inside / ni) / (outside / no) == Approx(k).epsilon(0.01));  // densities 1 and k, piecewise constant
  }
  // Through adapt_grid, a band narrower than a first-grid cell still acts (its bounds become sample points).
  const auto slider = bare_slider(1e-3, 0.8e-3, 1e-6);
  Grid2D grid{make_uniform_grid(0, slider.length, 17), make_uniform_grid(0, slider.width, 9)};
  AdaptiveGridOptions opt;
  opt.x_bands = {{0.61e-3, 0.65e-3, 3.0}};
  auto out = adapt_grid(grid, std::vector<double>(17 * 9, 1.0), 201, 9, slider, opt);
  // Density 1, and 3 on 0.04 mm: integral 1.08 mm, so cells of 1.08 / 200 / 3 mm inside and 1.08 / 200 mm outside.
  for (std::size_t i = 0; i + 1 < out.nx(); ++i) {
    const double a = out.x[i], b = out.x[i + 1];
    if (a >= 0.611e-3 && b <= 0.649e-3) CHECK(out.x.spacing(i) == Approx(1.08e-3 / 200 / 3).epsilon(1e-6));
    if (b <= 0.609e-3 || a >= 0.651e-3) CHECK(out.x.spacing(i) == Approx(1.08e-3 / 200).epsilon(1e-6));
  }
}

TEST_CASE("snapping puts the nodes onto the rail edges of tfc3 and keeps the grid graded", "[airbearing][adaptive]") {
  const auto slider = read_rail_file(hdi::test::tfc3_rail()).geometry;
  for (int axis : {0, 1}) {
    const double size = axis == 0 ? slider.length : slider.width;
    const auto edges = rail_edge_coordinates(slider, axis);
    REQUIRE(edges.size() >= 3);  // tfc3: x = 0.207, 0.7677, 0.84 mm; eight y values
    for (std::size_t n : {65u, 129u, 257u}) {
      const auto g0 = make_uniform_grid(0, size, n);
      const auto g = snap_to_edges(g0, edges, 0.3);
      REQUIRE(g.size() == n);
      CHECK(g.front() == 0.0);
      CHECK(g.back() == size);
      CHECK(strictly_increasing(g));
      CHECK(min_neighbour_ratio(g) >= 0.3);  // uniform start: every pair keeps the bound
      const double h = size / double(n - 1);
      std::size_t snapped = 0;
      for (std::size_t k = 0; k < edges.size(); ++k) {
        if (on_node(g, edges[k])) {
          ++snapped;
          continue;
        }
        // An edge left off a node has a neighbouring edge within two cells that took or blocked its node.
        const double gap = std::min(k > 0 ? edges[k] - edges[k - 1] : 1e9, k + 1 < edges.size() ? edges[k + 1] - edges[k] : 1e9);
        INFO("axis " << axis << ", n " << n << ": edge " << edges[k] << " not on a node, nearest other edge " << gap);
        CHECK(gap < 2.0 * h);
      }
      // No node moved more than half a cell.
      for (std::size_t i = 0; i < n; ++i) CHECK(std::abs(g[i] - g0[i]) <= 0.5 * h * (1 + 1e-12));
      UNSCOPED_INFO("axis " << axis << " n " << n << ": " << snapped << " of " << edges.size() << " edges on nodes");
      CHECK(double(snapped) >= 0.6 * double(edges.size()));
    }
  }
}

TEST_CASE("face snapping puts a face just upstream of every x edge of tfc3 and keeps the grid graded",
          "[airbearing][adaptive]") {
  const auto slider = read_rail_file(hdi::test::tfc3_rail()).geometry;
  const auto edges = rail_edge_coordinates(slider, 0);
  REQUIRE(edges.size() == 3);  // x = 0.207, 0.7677, 0.84 mm: far apart, so each gets its face
  for (std::size_t n : {17u, 65u, 129u, 193u, 257u}) {
    const auto g0 = make_uniform_grid(0, slider.length, n);
    const auto g = snap_faces_to_edges(g0, edges, 0.3);
    REQUIRE(g.size() == n);
    CHECK(g.front() == 0.0);
    CHECK(g.back() == slider.length);
    CHECK(strictly_increasing(g));
    CHECK(min_neighbour_ratio(g) >= 0.3);
    const double h = slider.length / double(n - 1);
    for (double e : edges) {
      INFO("n " << n << ", edge " << e);
      // At 17 nodes x = 0.84 mm lies in the last cell, and moving its inner node would leave a 0.23 ratio.
      if (n > 17 || e < 0.8e-3) CHECK(face_upstream_of(g, e));
      CHECK_FALSE(on_node(g, e));
    }
    // A pair moving together moves by less than half a cell; a node moving alone (its partner the end node at
    // 0.85 mm, 10 um after the last edge) by less than a cell.
    for (std::size_t i = 0; i < n; ++i) CHECK(std::abs(g[i] - g0[i]) <= h * (1 + 1e-9));
  }
  // Edges in the first and last cells: only the inner node can move.
  {
    const auto g = snap_faces_to_edges(make_uniform_grid(0.0, 1.0, 11), {0.05, 0.97}, 0.3);
    CHECK(strictly_increasing(g));
    CHECK(g.front() == 0.0);
    CHECK(g.back() == 1.0);
    CHECK(face_upstream_of(g, 0.05));
    CHECK(face_upstream_of(g, 0.97));
  }
  // Bad arguments are refused with the argument's name.
  const auto g0 = make_uniform_grid(0, slider.length, 65);
  CHECK_THROWS_WITH(snap_faces_to_edges(g0, edges, 1.2), Catch::Contains("min_cell_ratio"));
  CHECK_THROWS_WITH(snap_faces_to_edges(g0, edges, 0.3, 0.7), Catch::Contains("offset_fraction"));
  CHECK_THROWS_WITH(snap_faces_to_edges(g0, edges, 0.3, 1e-3, {1}), Catch::Contains("sides"));
  CHECK_THROWS_WITH(snap_faces_to_edges(g0, edges, 0.3, 1e-3, {1, 0, -1}), Catch::Contains("side must be"));
}

TEST_CASE("face snapping keeps any grid valid for any edge set", "[airbearing][adaptive]") {
  // Property check over random graded grids and random edges (close pairs, edges on nodes, at the ends, outside).
  std::uint64_t state = 12345;
  auto uniform01 = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 4 + static_cast<std::size_t>(uniform01() * 60);
    std::vector<double> x(n);
    x[0] = 0;
    for (std::size_t i = 1; i < n; ++i) x[i] = x[i - 1] + 0.5 + uniform01();  // neighbour ratios >= 1/3
    const double L = x.back();
    const Grid1D g0(x);
    std::vector<double> edges;
    const int ne = static_cast<int>(uniform01() * 8);
    for (int e = 0; e < ne; ++e) {
      const double r = uniform01();
      if (r < 0.15) edges.push_back(x[static_cast<std::size_t>(uniform01() * double(n - 1))]);  // on a node
      else if (r < 0.25 && !edges.empty()) edges.push_back(edges.back() + 1e-3 * L);              // a close pair
      else if (r < 0.3) edges.push_back(r < 0.27 ? -0.1 * L : 1.1 * L);                            // outside
      else edges.push_back(uniform01() * L);
    }
    std::vector<int> sides;
    for (std::size_t e = 0; e < edges.size(); ++e) sides.push_back(uniform01() < 0.5 ? -1 : 1);
    for (double bound : {0.3, 0.6}) {
      const auto g = snap_faces_to_edges(g0, edges, bound, 1e-3, sides);
      INFO("trial " << trial << ", n " << n << ", " << edges.size() << " edges, bound " << bound);
      REQUIRE(g.size() == n);
      CHECK(g.front() == 0.0);
      CHECK(g.back() == L);
      CHECK(strictly_increasing(g));
      for (std::size_t i = 0; i + 2 < n; ++i) {
        auto ratio = [&](const Grid1D& v) {
          return std::min(v.spacing(i), v.spacing(i + 1)) / std::max(v.spacing(i), v.spacing(i + 1));
        };
        CHECK(ratio(g) >= std::min(bound, ratio(g0)) * (1 - 1e-12));
      }
    }
  }
}

TEST_CASE("snapping a graded grid never lowers a neighbour ratio below the bound or below the input", "[airbearing][adaptive]") {
  // x = L (1 - (1 - xi)^3): cells shrinking toward the trailing edge (the last pairs are below 0.7); tfc3's x edges.
  const auto slider = read_rail_file(hdi::test::tfc3_rail()).geometry;
  const double L = slider.length;
  const auto edges = rail_edge_coordinates(slider, 0);
  for (std::size_t n : {17u, 65u, 129u}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = L * (1.0 - std::pow(1.0 - double(i) / double(n - 1), 3.0));
    x.back() = L;
    const Grid1D g0(x);
    for (double r : {0.3, 0.7})
      for (bool faces : {false, true}) {
      const auto g = faces ? snap_faces_to_edges(g0, edges, r) : snap_to_edges(g0, edges, r);
      CHECK(strictly_increasing(g));
      CHECK(g.front() == 0.0);
      CHECK(g.back() == L);
      for (std::size_t i = 0; i + 2 < n; ++i) {
        auto ratio = [&](const Grid1D& v) {
          return std::min(v.spacing(i), v.spacing(i + 1)) / std::max(v.spacing(i), v.spacing(i + 1));
        };
        INFO("n " << n << ", bound " << r << (faces ? ", faces" : ", nodes") << ", cells " << i << " and " << i + 1);
        CHECK(ratio(g) >= std::min(r, ratio(g0)) * (1 - 1e-12));
      }
      }
  }
}

TEST_CASE("rail edge coordinates are the axis-parallel visible edges", "[airbearing][adaptive]") {
  auto slider = bare_slider(1e-3, 0.8e-3, 2e-6);
  slider.rails.push_back(hdi::test::rect_rail(0.1e-3, 0.2e-3, 0.5e-3, 0.6e-3, 0.0));
  slider.rails.push_back(hdi::test::rect_rail(0.3e-3, 0.0, 1e-3, 0.1e-3, 0.0));  // edges on the slider border dropped
  Rail tri;  // a triangle: only its edge x = 0.7 mm is parallel to y
  tri.vertices = {{0.7e-3, 0.3e-3}, {0.9e-3, 0.5e-3}, {0.7e-3, 0.7e-3}};
  tri.wall.assign(3, 0);
  slider.rails.push_back(tri);
  slider.rails.push_back(hdi::test::rect_rail(0.05e-3, 0.25e-3, 0.2e-3, 0.55e-3, 1e-6));  // hides x = 0.1 mm
  slider.taper_length = 0.02e-3, slider.taper_angle = 1e-3;
  CHECK(rail_edge_coordinates(slider, 0) == std::vector<double>{0.02e-3, 0.05e-3, 0.1e-3, 0.2e-3, 0.3e-3, 0.5e-3, 0.7e-3});
  CHECK(rail_edge_coordinates(slider, 1) == std::vector<double>{0.1e-3, 0.2e-3, 0.25e-3, 0.55e-3, 0.6e-3});
  // x = 0.1 mm is still visible outside the hiding rail (y in [0.2, 0.25] and [0.55, 0.6] mm): make it fully hidden.
  slider.rails.back() = hdi::test::rect_rail(0.05e-3, 0.15e-3, 0.2e-3, 0.65e-3, 1e-6);
  CHECK(rail_edge_coordinates(slider, 0) == std::vector<double>{0.02e-3, 0.05e-3, 0.2e-3, 0.3e-3, 0.5e-3, 0.7e-3});
}

TEST_CASE("a sharp pressure peak near the trailing edge clusters the nodes there", "[airbearing][adaptive]") {
  const auto slider = bare_slider(1e-3, 0.8e-3, 1e-6);
  const double L = slider.length, W = slider.width;
  Grid2D grid{make_uniform_grid(0, L, 97), make_uniform_grid(0, W, 65)};
  std::vector<double> P(97 * 65);
  for (std::size_t j = 0; j < 65; ++j)
    for (std::size_t i = 0; i < 97; ++i)
      P[i + 97 * j] = 1.0 + 5.0 * std::exp(-std::pow((grid.x[i] - 0.9 * L) / (0.02 * L), 2) -
                                           std::pow((grid.y[j] - 0.5 * W) / (0.05 * W), 2));
  const auto out = adapt_grid(grid, P, 129, 129, slider);
  REQUIRE(out.nx() == 129);
  REQUIRE(out.ny() == 129);
  CHECK(strictly_increasing(out.x));
  CHECK(strictly_increasing(out.y));
  CHECK(out.x.front() == 0.0);
  CHECK(out.x.back() == L);
  CHECK(out.y.back() == W);
  const auto in_x = nodes_in(out.x, 0.85 * L, 0.95 * L), in_y = nodes_in(out.y, 0.4 * W, 0.6 * W);
  UNSCOPED_INFO("nodes in [0.85, 0.95] L: " << in_x << " (uniform 12.8); in [0.4, 0.6] W: " << in_y
                                            << " (uniform 25.6)");
  CHECK(in_x > 4 * 13);  // difmax 100 over a peak 4 % of L wide: most of the nodes go there
  CHECK(in_y > 2 * 26);
  // The densest cells are at the steep flanks of the peak, not far from it.
  const auto dx = cell_density(out.x);
  const auto imax = std::size_t(std::max_element(dx.begin(), dx.end()) - dx.begin());
  CHECK(std::abs(out.x[imax] - 0.9 * L) < 0.05 * L);
}

TEST_CASE("the maximum and the average over a grid line weight different features", "[airbearing][adaptive]") {
  // Feature A at x = 0.3 L: steep but on a few y lines only; feature B at x = 0.7 L: gentler, across the width.
  const auto slider = bare_slider(1e-3, 0.8e-3, 1e-6);
  const double L = slider.length, W = slider.width;
  Grid2D grid{make_uniform_grid(0, L, 129), make_uniform_grid(0, W, 65)};
  std::vector<double> P(129 * 65);
  for (std::size_t j = 0; j < 65; ++j)
    for (std::size_t i = 0; i < 129; ++i) {
      const double x = grid.x[i], y = grid.y[j];
      P[i + 129 * j] = 1.0 + 4.0 * std::exp(-std::pow((x - 0.3 * L) / (0.03 * L), 2) - std::pow((y - 0.5 * W) / (0.02 * W), 2)) +
                       1.0 * std::exp(-std::pow((x - 0.7 * L) / (0.03 * L), 2));
    }
  AdaptiveGridOptions opt;
  opt.snap_to_rail_edges = false;
  opt.ipmax_x = 0;
  const auto gmax = adapt_grid(grid, P, 129, 33, slider, opt);
  opt.ipmax_x = 1;
  const auto gavg = adapt_grid(grid, P, 129, 33, slider, opt);
  const auto a_max = nodes_in(gmax.x, 0.2 * L, 0.4 * L), b_max = nodes_in(gmax.x, 0.6 * L, 0.8 * L);
  const auto a_avg = nodes_in(gavg.x, 0.2 * L, 0.4 * L), b_avg = nodes_in(gavg.x, 0.6 * L, 0.8 * L);
  INFO("max: " << a_max << " / " << b_max << ", average: " << a_avg << " / " << b_avg);
  CHECK(a_max > b_max);
  CHECK(b_avg > a_avg);
}

TEST_CASE("geometry mode clusters the nodes at the step edges of tfc3", "[airbearing][adaptive]") {
  const auto slider = read_rail_file(hdi::test::tfc3_rail()).geometry;
  Grid2D grid{make_uniform_grid(0, slider.length, 129), make_uniform_grid(0, slider.width, 129)};
  AdaptiveGridOptions opt;
  opt.adapt_mode_x = opt.adapt_mode_y = 0;
  opt.snap_to_rail_edges = false;
  opt.max_cell_factor = 0;  // the clustering alone; the floor (tested above) keeps a share of the nodes on the flats
  const auto out = adapt_grid(grid, {}, 129, 129, slider, opt);  // no pressure needed
  CHECK(strictly_increasing(out.x));
  CHECK(strictly_increasing(out.y));
  // Mean distance of a node to the nearest axis-parallel step line, against the uniform grid's.
  auto mean_distance = [](const Grid1D& g, const std::vector<double>& edges) {
    double sum = 0;
    for (double v : g.nodes()) {
      double d = 1e9;
      for (double e : edges) d = std::min(d, std::abs(v - e));
      sum += d;
    }
    return sum / double(g.size());
  };
  const auto ex = rail_edge_coordinates(slider, 0);
  const double adapted = mean_distance(out.x, ex), uniform = mean_distance(grid.x, ex);
  UNSCOPED_INFO("geometry mode: mean node distance to an x step line " << adapted << " m, uniform " << uniform << " m");
  CHECK(adapted < 0.8 * uniform);
  opt.max_cell_factor = 3;  // the default floor: still nearer the steps than the uniform grid
  CHECK(mean_distance(adapt_grid(grid, {}, 129, 129, slider, opt).x, ex) < 0.9 * uniform);
}

TEST_CASE("invalid adaptive grid options and inputs are refused with a message naming them", "[airbearing][adaptive]") {
  const auto slider = bare_slider(1e-3, 0.8e-3, 1e-6);
  Grid2D grid{make_uniform_grid(0, slider.length, 9), make_uniform_grid(0, slider.width, 9)};
  const std::vector<double> P(81, 1.0);
  auto refused = [&](AdaptiveGridOptions o, const std::string& what) {
    INFO(what);
    CHECK_THROWS_WITH(adapt_grid(grid, P, 33, 33, slider, o), Catch::Contains(what));
  };
  AdaptiveGridOptions o;
  o.difmax_x = 0.5;
  refused(o, "difmax_x");
  o = {};
  o.decay_y = -1;
  refused(o, "decay_y");
  o = {};
  o.ipmax_x = 2;
  refused(o, "ipmax_x");
  o = {};
  o.adapt_mode_x = 3;
  refused(o, "adapt_mode_x");
  o = {};
  o.max_cell_factor = 0.5;
  refused(o, "max_cell_factor");
  o = {};
  o.x_bands = {{0.5e-3, 1.2e-3, 2.0}};
  refused(o, "within the slider");
  o = {};
  o.y_bands = {{0.1e-3, 0.2e-3, 0.0}};
  refused(o, "amount must be > 0");
  o = {};
  o.y_bands = {{0.3e-3, 0.2e-3, 2.0}};
  refused(o, "lower < upper");
  o = {};
  o.snap_min_cell_ratio = 1.5;
  refused(o, "snap_min_cell_ratio");
  CHECK_THROWS_AS(adapt_grid(grid, std::vector<double>(80, 1.0), 33, 33, slider), hdi::ConfigError);
  Grid2D normalized{make_uniform_grid(0, 1, 9), make_uniform_grid(0, 0.8, 9)};
  CHECK_THROWS_WITH(adapt_grid(normalized, P, 33, 33, slider), Catch::Contains("metres"));
  CHECK_THROWS_AS(adapt_grid(grid, P, 1, 33, slider), hdi::ConfigError);
  CHECK_THROWS_AS(equidistribute({0.0, 1.0}, {1.0, 0.0}, 5), hdi::ConfigError);
  CHECK_THROWS_AS(density_from_weights({0.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, 10, 5), hdi::ConfigError);
}

TEST_CASE("an adapted 129 grid gives the tfc3 load closer to the fine-grid load than a uniform 129 grid",
          "[airbearing][adaptive][tfc3]") {
  const auto slider = read_rail_file(hdi::test::tfc3_rail()).geometry;
  const SurfaceModel surface(slider);
  auto uniform = [&](std::size_t n) {
    return Grid2D{make_uniform_grid(0, slider.length, n), make_uniform_grid(0, slider.width, n)};
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto u129 = run_tfc3(slider, surface, uniform(129));
  const auto adapted_grid = adapt_grid(uniform(129), u129.P, 129, 129, slider);
  const auto a129 = run_tfc3(slider, surface, adapted_grid);
  const auto u385 = run_tfc3(slider, surface, uniform(385));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(u129.converged);
  REQUIRE(a129.converged);
  REQUIRE(u385.converged);
  CHECK(strictly_increasing(adapted_grid.x));
  CHECK(strictly_increasing(adapted_grid.y));
  const double grams = standard_air_25c().pressure * slider.length * slider.length / 9.80665e-3;
  WARN("tfc3 net load [g]: uniform 129^2 " << u129.load * grams << ", adapted 129^2 " << a129.load * grams
                                           << ", uniform 385^2 " << u385.load * grams << "; x_cp / L " << u129.x_cp
                                           << ", " << a129.x_cp << ", " << u385.x_cp << "; " << seconds << " s");
  // The net load is a small difference of large parts (+3.2 g, -2.3 g), so it is the sensitive figure.
  CHECK(std::abs(a129.load - u385.load) < std::abs(u129.load - u385.load));
  CHECK(std::abs(a129.x_cp - u385.x_cp) < std::abs(u129.x_cp - u385.x_cp));
}

TEST_CASE("a face just upstream of tfc3's trailing step gives a coarse load closer to a fine grid's than a node on it",
          "[airbearing][adaptive][tfc3]") {
  // The trailing protrusion ends in a step of about 100 nm at x = 0.84 mm, where the pressure is highest. A node on
  // the step takes the recess side's pressure over the protrusion half of its control volume; a face just upstream
  // of it keeps that control volume on the protrusion (docs/validation.md, "Where the coarse-grid error sits").
  const auto slider = read_rail_file(hdi::test::tfc3_rail()).geometry;
  const SurfaceModel surface(slider);
  const auto ex = rail_edge_coordinates(slider, 0);
  const auto y193 = make_uniform_grid(0, slider.width, 193);
  const auto x193 = make_uniform_grid(0, slider.length, 193);
  const auto faces = run_tfc3(slider, surface, Grid2D{snap_faces_to_edges(x193, ex), y193});
  const auto nodes = run_tfc3(slider, surface, Grid2D{snap_to_edges(x193, ex), y193});
  const auto fine = run_tfc3(slider, surface,
                             Grid2D{make_uniform_grid(0, slider.length, 769), make_uniform_grid(0, slider.width, 769)});
  REQUIRE(faces.converged);
  REQUIRE(nodes.converged);
  REQUIRE(fine.converged);
  const double grams = standard_air_25c().pressure * slider.length * slider.length / 9.80665e-3;
  WARN("tfc3 net load [g] at 193^2: x faces on the edges " << faces.load * grams << ", x nodes on them "
                                                           << nodes.load * grams << "; uniform 769^2 "
                                                           << fine.load * grams << "; x_cp / L " << faces.x_cp << ", "
                                                           << nodes.x_cp << ", " << fine.x_cp);
  CHECK(std::abs(faces.load - fine.load) < 0.75 * std::abs(nodes.load - fine.load));
  CHECK(std::abs(faces.x_cp - fine.x_cp) < 0.75 * std::abs(nodes.x_cp - fine.x_cp));
  // y edges, with the x faces: a face on the raised side (the pad's, whose small film is the series resistance
  // across the pad's side) against a node on the edge.
  const auto ey = rail_edge_coordinates(slider, 1);
  const auto x_faces = snap_faces_to_edges(x193, ex);
  const auto raised = run_tfc3(slider, surface, Grid2D{x_faces, snap_faces_to_edges(y193, ey, 0.3, 1e-3,
                                                                                    raised_sides(slider, 1, ey))});
  const auto y_nodes = run_tfc3(slider, surface, Grid2D{x_faces, snap_to_edges(y193, ey)});
  REQUIRE(raised.converged);
  REQUIRE(y_nodes.converged);
  WARN("tfc3 net load [g] at 193^2 with x faces: y faces on the raised side " << raised.load * grams
                                                                                << ", y nodes on the edges "
                                                                                << y_nodes.load * grams);
  CHECK(std::abs(raised.load - fine.load) < 0.75 * std::abs(y_nodes.load - fine.load));
}

namespace {
// A slider with two step rails: a "rim" rail at 150 nm recess whose walls stand proud of it (recess 0 at its edges,
// 100 nm at 0.5 um outside), and a pad at 0 recess whose walls descend from its top (0 -> 100 nm over 0.5 um).
SliderGeometry rim_slider(bool reversed) {
  SliderGeometry g = bare_slider(0.85e-3, 0.7e-3, 2.5e-6);
  g.wall_profiles.push_back(WallProfile{{0.0, 0.5e-6}, {0.0, 100e-9}});
  auto rim = hdi::test::rect_rail(0.5e-3, 0.2e-3, 0.8e-3, 0.5e-3, 150e-9, 1);
  auto pad = hdi::test::rect_rail(0.1e-3, 0.1e-3, 0.2e-3, 0.6e-3, 0.0, 1);
  if (reversed) std::reverse(rim.vertices.begin(), rim.vertices.end()), std::reverse(pad.vertices.begin(), pad.vertices.end());
  g.rails = {rim, pad};
  return g;
}
}  // namespace

TEST_CASE("wall zones cover the proud part of a wall outside its edge, with the cell the film's slope asks for",
          "[airbearing][adaptive][walls]") {
  // Flat film: hm 20 nm, no pitch, roll, crown. On the rim's walls the film runs from 20 nm at the edge to 120 nm
  // 0.5 um outside: slope 0.2, so a cell of 0.5 * film / slope = 50 nm lets the film change by at most half of
  // itself (the film is taken 1e-3 of the segment inside it: 20.1 nm, 50.25 nm). The pad's walls descend from its
  // own top: no zone.
  const Attitude att{20e-9, 0, 0};
  for (bool reversed : {false, true}) {
    const auto slider = rim_slider(reversed);
    const auto zx = wall_zones(slider, 0, 0.5, &att, slider.length / 192);
    const auto zy = wall_zones(slider, 1, 0.5, &att, slider.width / 192);
    REQUIRE(zx.size() == 2);
    REQUIRE(zy.size() == 2);
    // Exact bounds: the edge and 0.5 um outside it (rounding of the sums only).
    CHECK(zx[0].lower == Approx(0.4995e-3).epsilon(1e-12));
    CHECK(zx[0].upper == Approx(0.5e-3).epsilon(1e-12));
    CHECK(zx[1].lower == Approx(0.8e-3).epsilon(1e-12));
    CHECK(zx[1].upper == Approx(0.8005e-3).epsilon(1e-12));
    CHECK(zy[0].lower == Approx(0.1995e-3).epsilon(1e-12));
    CHECK(zy[1].upper == Approx(0.5005e-3).epsilon(1e-12));
    for (const auto& z : {zx[0], zx[1], zy[0], zy[1]}) CHECK(z.max_cell == Approx(0.5 * 20.1e-9 / 0.2).epsilon(1e-6));
  }
  // Without an attitude: four cells across the segment.
  const auto plain = wall_zones(rim_slider(false), 0, 0.5);
  REQUIRE(plain.size() == 2);
  CHECK(plain[0].max_cell == Approx(0.125e-6).epsilon(1e-12));
  // A film so thick that the wall changes it by less than half: no zone.
  const Attitude high{300e-9, 0, 0};
  CHECK(wall_zones(rim_slider(false), 0, 0.5, &high).empty());
  CHECK(wall_zones(rim_slider(false), 0, 0.0, &att).empty());
}

TEST_CASE("the adapted grid resolves the wall zones, and the check reports a grid that does not",
          "[airbearing][adaptive][walls]") {
  const auto slider = rim_slider(false);
  const Attitude att{20e-9, 50e-6, 0};
  Grid2D first{make_uniform_grid(0, slider.length, 65), make_uniform_grid(0, slider.width, 65)};
  std::vector<double> P(65 * 65, 1.0);
  for (std::size_t j = 0; j < 65; ++j)
    for (std::size_t i = 0; i < 65; ++i) P[i + 65 * j] = 1.0 + std::sin(kPi * first.x[i] / slider.length);
  AdaptiveGridOptions on;
  const auto with = adapt_grid(first, P, 193, 193, slider, on, &att);
  const auto res = check_wall_resolution(with, slider, on.wall_film_fraction, &att);
  CHECK(res.zones == 4);
  CHECK(res.unresolved == 0);
  CHECK(res.worst_ratio <= 2.0);
  CHECK(res.note().empty());
  // The same options without zones: 4.4 um cells where 0.05 um are needed.
  AdaptiveGridOptions off = on;
  off.wall_film_fraction = 0;
  const auto without = adapt_grid(first, P, 193, 193, slider, off, &att);
  const auto bad = check_wall_resolution(without, slider, on.wall_film_fraction, &att);
  CHECK(bad.unresolved == 4);
  CHECK(bad.worst_ratio > 20);
  CHECK(bad.note().find("under-resolved") != std::string::npos);
  // Each wall edge gets a node (not a face) when it has a zone: a face beside it would take the rim's top film.
  for (double e : {0.5e-3, 0.8e-3}) {
    const std::size_t k = with.x.locate(e);
    CHECK((with.x[k] == e || with.x[k + 1] == e));
  }
  // Too few nodes for the zones: they take at most wall_node_share of them, and the check says so.
  const auto small = adapt_grid(first, P, 33, 33, slider, on, &att);
  CHECK(check_wall_resolution(small, slider, on.wall_film_fraction, &att).unresolved > 0);
}

TEST_CASE("on a slider with proud rims the wall zones bring the adapted grid's load to a rim-resolving grid's",
          "[airbearing][adaptive][walls]") {
  // examples/sliders/deep-walls: its rear step rail (150 nm) has walls that start at recess 0, 1 um rims standing
  // proud of it. At a fixed attitude near its answer the load is compared with a grid that resolves every rail edge
  // with 0.15 um cells over +-1.5 um and 8 um cells elsewhere (docs/grids.md 7: 0.1 um and 2 um cells change that
  // load by 0.05 mN of 15 mN of lift). The adapted grids are built from a first solution on 97^2, as the fly job does.
  const auto slider = read_rail_file(hdi::test::source_path("examples/sliders/deep-walls/rail.dat")).geometry;
  const SurfaceModel surface(slider);
  DiskMotion m{10000 * 2 * kPi / 60, 27e-3, 5.5 * kPi / 180, slider.length / 2, slider.width / 2};
  const Attitude att{38e-9, 77e-6, -6.2e-6};
  auto load_on = [&](const Grid2D& grid, std::vector<double>* P = nullptr) {
    auto gg = build_grid_geometry(surface, grid);
    auto problem = make_bearing_problem(gg, slider, att, m, standard_air_25c(), FlowModel::FukuiKaneko, att.hm);
    std::vector<double> p;
    SolverOptions opt;
    opt.tolerance = 1e-9;
    REQUIRE(solve_reynolds(problem, p, opt).converged());
    ReynoldsOperator op(problem);
    if (P) *P = p;
    return pressure_forces(op, p).total;
  };
  auto banded = [&](double size, const std::vector<double>& edges) {
    std::vector<double> x{0.0};
    auto fill = [&](double to, double h) {
      const double from = x.back();
      if (to <= from) return;
      const auto n = static_cast<std::size_t>(std::ceil((to - from) / h));
      for (std::size_t i = 1; i <= n; ++i) x.push_back(from + (to - from) * double(i) / double(n));
    };
    for (double e : edges) fill(std::max(e - 1.5e-6, x.back()), 8e-6), fill(std::min(e + 1.5e-6, size), 0.15e-6);
    fill(size, 8e-6);
    return Grid1D(x);
  };
  const Grid2D reference{banded(slider.length, rail_edge_coordinates(slider, 0)),
                         banded(slider.width, rail_edge_coordinates(slider, 1))};
  const double ref = load_on(reference);
  Grid2D first{make_uniform_grid(0, slider.length, 97), make_uniform_grid(0, slider.width, 97)};
  std::vector<double> P;
  load_on(first, &P);
  AdaptiveGridOptions on, off;
  off.wall_film_fraction = 0;
  const double with = load_on(adapt_grid(first, P, 193, 193, slider, on, &att));
  const double without = load_on(adapt_grid(first, P, 193, 193, slider, off, &att));
  const double uniform = load_on(Grid2D{make_uniform_grid(0, slider.length, 193), make_uniform_grid(0, slider.width, 193)});
  const double lift = standard_air_25c().pressure * slider.length * slider.length;  // normalization of the loads [N]
  WARN("deep-walls load at 38 nm / 77 / -6.2 urad [mN]: rim-resolving grid " << ref * lift * 1e3 << ", adapted 193^2 "
       "with wall zones " << with * lift * 1e3 << ", without " << without * lift * 1e3 << ", uniform 193^2 "
       << uniform * lift * 1e3);
  // The zones must remove most of the adapted grid's error, and leave it below the uniform grid's.
  CHECK(std::abs(with - ref) < 0.3 * std::abs(without - ref));
  CHECK(std::abs(with - ref) < std::abs(uniform - ref));
}
