#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <random>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;
using hdi::test::bare_slider;
using hdi::test::rect_rail;
constexpr double mm = 1e-3;

namespace {
// Integral of g over the whole slider as the sum over the dual cells of a grid.
double grid_integral(const SurfaceModel& s, const hdi::core::Grid2D& grid) {
  auto gg = build_grid_geometry(s, grid);
  double sum = 0;
  for (const auto& c : gg.cells) sum += c.rect.area() * c.mean_g(1);
  return sum;
}
hdi::core::Grid2D uniform(const SliderGeometry& g, std::size_t nx, std::size_t ny) {
  return {hdi::core::make_uniform_grid(0, g.length, nx), hdi::core::make_uniform_grid(0, g.width, ny)};
}
// Midpoint sampling of the pointwise surface (SurfaceModel::offset) over a cell at n x n points: the mean, and the
// range of the samples (range = max - min), an independent check of the integrals (it errs by O(1/n) at jumps).
struct Sampled {
  double mean, range;
};
Sampled sample_cell(const SurfaceModel& s, const Rect& c, int n) {
  double sum = 0, lo = 1, hi = -1;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double z = s.offset(c.x0 + (i + 0.5) * (c.x1 - c.x0) / n, c.y0 + (j + 0.5) * (c.y1 - c.y0) / n);
      sum += z, lo = std::min(lo, z), hi = std::max(hi, z);
    }
  return {sum / (double(n) * n), hi - lo};
}
// The exact cell mean of g against sampling: within `share` of the samples' range over n. An empirical bound, not a
// rigorous one (a jump along a row of samples can move the midpoint sum by up to about half the jump over n).
void check_against_sampling(const SurfaceModel& s, const Rect& c, int n, double share) {
  const Sampled sm = sample_cell(s, c, n);
  const double exact = s.cell_moments(c).mean_g(1);
  INFO("cell x " << c.x0 * 1e3 << ".." << c.x1 * 1e3 << " mm, y " << c.y0 * 1e3 << ".." << c.y1 * 1e3
                 << " mm: exact " << std::setprecision(10) << exact * 1e9 << " nm, sampled " << sm.mean * 1e9
                 << " nm, range " << sm.range * 1e9 << " nm");
  CHECK(std::abs(exact - sm.mean) <= share * sm.range / n);
}
}  // namespace

TEST_CASE("cell moments of a rectangular step rail are the exact covered fraction", "[airbearing][surface]") {
  auto g = bare_slider(1 * mm, 1 * mm, 1e-6);
  g.rails.push_back(rect_rail(0.2 * mm, 0.3 * mm, 0.6 * mm, 0.7 * mm, 0.0));
  SurfaceModel s(g);
  // The cell [0.1, 0.3] x [0.2, 0.4] mm has its upper-right quarter on the rail.
  auto m = s.cell_moments({0.1 * mm, 0.3 * mm, 0.2 * mm, 0.4 * mm});
  CHECK(m.mean_g(0) == Approx(1.0).epsilon(1e-14));
  CHECK(m.mean_g(1) == Approx(0.75e-6).epsilon(1e-13));
  CHECK(m.mean_g(2) == Approx(0.75e-12).epsilon(1e-13));
  CHECK(m.mean_g(3) == Approx(0.75e-18).epsilon(1e-13));
  // first moments over the three uncovered quadrants: means -1/2, -1/2, +1/2 of xi, each on a quarter
  CHECK(m(1, 0, 1) == Approx(-0.125e-6).epsilon(1e-12));
  CHECK(m(0, 1, 1) == Approx(-0.125e-6).epsilon(1e-12));
  // xi eta has quadrant means +1/4, -1/4, -1/4 on the uncovered quadrants
  CHECK(m(1, 1, 1) == Approx(0.25 * (0.25 - 0.25 - 0.25) * 1e-6).epsilon(1e-12));
  CHECK(s.owner(0.25 * mm, 0.35 * mm) == 0);
  CHECK(s.owner(0.15 * mm, 0.35 * mm) == -1);
}

TEST_CASE("cell moments of a triangular rail are the exact covered fraction", "[airbearing][surface]") {
  auto g = bare_slider(1 * mm, 1 * mm, 2e-6);
  Rail t;
  t.vertices = {{0.2 * mm, 0.2 * mm}, {0.8 * mm, 0.2 * mm}, {0.2 * mm, 0.8 * mm}};
  t.wall = {0, 0, 0};
  t.recess = {0.5e-6, 0, 0};
  g.rails.push_back(t);
  SurfaceModel s(g);
  // The cell [0.5, 0.7] x [0.3, 0.5] mm is cut by the hypotenuse x + y = 1 mm along its diagonal: half covered.
  auto m = s.cell_moments({0.5 * mm, 0.7 * mm, 0.3 * mm, 0.5 * mm});
  CHECK(m.mean_g(1) == Approx(0.5 * 2e-6 + 0.5 * 0.5e-6).epsilon(1e-13));
  CHECK(m.mean_g(2) == Approx(0.5 * 4e-12 + 0.5 * 0.25e-12).epsilon(1e-13));
  // a cell cut by the hypotenuse at an arbitrary offset: covered area by hand
  // [0.55, 0.65] x [0.25, 0.45]: below x + y = 1: x in [0.55, 0.65] -> y < 1 - x in [0.35, 0.45]
  // covered = integral over x of (1 - x - 0.25) = 0.1 * (0.75 - 0.6) = 0.015 mm^2 of 0.02 mm^2
  auto n = s.cell_moments({0.55 * mm, 0.65 * mm, 0.25 * mm, 0.45 * mm});
  CHECK(n.mean_g(1) == Approx(0.75 * 0.5e-6 + 0.25 * 2e-6).epsilon(1e-12));
}

TEST_CASE("where rails overlap the later rail's surface is the one seen", "[airbearing][surface]") {
  auto g = bare_slider(1 * mm, 1 * mm, 1e-6);
  g.rails.push_back(rect_rail(0.1 * mm, 0.1 * mm, 0.6 * mm, 0.6 * mm, 0.2e-6));
  g.rails.push_back(rect_rail(0.4 * mm, 0.4 * mm, 0.9 * mm, 0.9 * mm, 0.0));
  SurfaceModel s(g);
  CHECK(s.owner(0.5 * mm, 0.5 * mm) == 1);
  CHECK(s.recess(0.5 * mm, 0.5 * mm) == 0.0);
  CHECK(s.recess(0.2 * mm, 0.2 * mm) == Approx(0.2e-6));
  auto m = s.cell_moments({0.3 * mm, 0.5 * mm, 0.3 * mm, 0.5 * mm});  // 3/4 rail 1, 1/4 rail 2
  CHECK(m.mean_g(1) == Approx(0.75 * 0.2e-6).epsilon(1e-13));
  // visible areas: rail 2 0.25 mm^2, rail 1 0.25 - 0.04, base the rest
  double a_base = 0, a0 = 0, a02 = 0;
  for (const auto& l : s.level_areas()) {
    if (l.label == "base") a_base = l.area;
    else if (l.recess == 0.0) a0 = l.area;
    else a02 = l.area;
  }
  CHECK(a0 == Approx(0.25e-6).epsilon(1e-13));
  CHECK(a02 == Approx(0.21e-6).epsilon(1e-13));
  CHECK(a_base == Approx(1e-6 - 0.46e-6).epsilon(1e-13));
}

TEST_CASE("a ramp rail is the plane through its three anchors, integrated exactly", "[airbearing][surface]") {
  auto g = bare_slider(1 * mm, 1 * mm, 3e-6);
  Rail r;
  r.kind = RailKind::Ramp;
  r.vertices = {{0.0, 0.0}, {0.4 * mm, 0.0}, {0.4 * mm, 1.0 * mm}, {0.0, 1.0 * mm}};
  r.wall.assign(4, 0);
  r.recess = {2e-6, 0.0, 0.0};  // recess 2 um at the leading edge falling to 0 at x = 0.4 mm
  g.rails.push_back(r);
  SurfaceModel s(g);
  CHECK(s.recess(0.1 * mm, 0.7 * mm) == Approx(1.5e-6).epsilon(1e-12));
  // mean of z = 2e-6 (1 - x / 0.4 mm) over [0, 0.2] x [0, 1] mm is z at x = 0.1 mm; mean of z^2 and z^3 by hand
  auto m = s.cell_moments({0.0, 0.2 * mm, 0.0, 1.0 * mm});
  CHECK(m.mean_g(1) == Approx(1.5e-6).epsilon(1e-12));
  // z = 2e-6 (1 - u/2), u in [0, 1]: mean z^2 = 4e-12 * (1 - 1/2 + 1/12) = 4e-12 * 7/12
  CHECK(m.mean_g(2) == Approx(4e-12 * 7.0 / 12.0).epsilon(1e-12));
  // mean z^3 = 8e-18 * integral (1 - u/2)^3 du = 8e-18 * (1 - 1/16) / 2 = 8e-18 * 15 / 32
  CHECK(m.mean_g(3) == Approx(8e-18 * 15.0 / 32.0).epsilon(1e-12));
}

TEST_CASE("crown camber and twist moments match their closed forms", "[airbearing][surface]") {
  auto g = bare_slider(0.85 * mm, 0.7 * mm, 0.0);
  SECTION("crown") {
    g.crown = 15e-9;
    SurfaceModel s(g);
    auto m = s.cell_moments({0, g.length, 0, g.width});
    // g = -4 C u (1 - u): means -2C/3, 16 C^2 B(3,3) = 16 C^2 / 30, -64 C^3 B(4,4) = -64 C^3 / 140
    CHECK(m.mean_g(1) == Approx(-2.0 * 15e-9 / 3).epsilon(1e-13));
    CHECK(m.mean_g(2) == Approx(16.0 * 225e-18 / 30).epsilon(1e-13));
    CHECK(m.mean_g(3) == Approx(-64.0 * 3375e-27 / 140).epsilon(1e-13));
  }
  SECTION("camber") {
    g.camber = 5e-9;
    SurfaceModel s(g);
    CHECK(s.cell_moments({0, g.length, 0, g.width}).mean_g(1) == Approx(-2.0 * 5e-9 / 3).epsilon(1e-13));
    CHECK(s.offset(0.3 * mm, 0.35 * mm) == Approx(-5e-9).epsilon(1e-13));
  }
  SECTION("twist") {
    g.twist = 4e-9;
    SurfaceModel s(g);
    auto m = s.cell_moments({0, g.length, 0, g.width});
    CHECK(m.mean_g(1) == Approx(0.0).margin(1e-24));
    CHECK(m.mean_g(2) == Approx(16 * 16e-18 / 144).epsilon(1e-13));  // 16 T^2 (1/12)^2
    CHECK(s.offset(0, 0) == Approx(4e-9));                       // inner leading edge recessed by T
    CHECK(s.offset(g.length, 0) == Approx(-4e-9));               // inner trailing edge raised
  }
}

TEST_CASE("the taper integral matches its closed form", "[airbearing][surface]") {
  auto g = bare_slider(1 * mm, 0.8 * mm, 0.5e-6);
  g.taper_length = 0.2 * mm;
  g.taper_angle = 0.01;
  SurfaceModel s(g);
  const double t = std::tan(0.01), xs = g.taper_length - g.base_recess / t;  // taper deeper than base for x < xs
  const double expected = g.width * (g.base_recess * g.length + t * (g.taper_length * xs - xs * xs / 2) -
                                     g.base_recess * xs);
  CHECK(s.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width == Approx(expected).epsilon(1e-12));
  CHECK(grid_integral(s, uniform(g, 17, 9)) == Approx(expected).epsilon(1e-12));
  CHECK(s.recess(0.0, 0.1 * mm) == Approx(0.2 * mm * t));
}

TEST_CASE("the recess integral of step rails is grid independent and equals the polygon areas",
          "[airbearing][surface]") {
  auto g = bare_slider(1.2 * mm, 1 * mm, 1.5e-6);
  g.rails.push_back(rect_rail(0.1 * mm, 0.1 * mm, 0.5 * mm, 0.3 * mm, 0.0));
  Rail tri, pent;
  tri.vertices = {{0.6 * mm, 0.1 * mm}, {1.1 * mm, 0.2 * mm}, {0.7 * mm, 0.45 * mm}};
  tri.wall = {0, 0, 0};
  tri.recess = {0.1e-6, 0, 0};
  pent.vertices = {{0.2 * mm, 0.5 * mm}, {0.9 * mm, 0.55 * mm}, {1.0 * mm, 0.8 * mm}, {0.6 * mm, 0.95 * mm},
                   {0.15 * mm, 0.8 * mm}};
  pent.wall.assign(5, 0);
  pent.recess = {0.02e-6, 0, 0};
  g.rails.push_back(tri);
  g.rails.push_back(pent);
  SurfaceModel s(g);
  double expected = g.base_recess * g.length * g.width;
  for (const auto& r : g.rails) expected += (r.recess[0] - g.base_recess) * std::abs(signed_area(r.vertices));
  CHECK(grid_integral(s, uniform(g, 9, 7)) == Approx(expected).epsilon(1e-13));
  CHECK(grid_integral(s, uniform(g, 65, 33)) == Approx(expected).epsilon(1e-13));
  hdi::core::Grid2D stretched{hdi::core::make_geometric_series_grid(0, g.length, {40, {0.9 * mm}, {30}, {1.05, 0.9}}),
                              hdi::core::make_geometric_series_grid(0, g.width, {23, {}, {}, {1.1}})};
  CHECK(grid_integral(s, stretched) == Approx(expected).epsilon(1e-13));
}

TEST_CASE("tfc3's overlapping rails integrate the same on every grid and agree with brute-force sampling",
          "[airbearing][surface][tfc3]") {
  auto g = read_rail_file(hdi::test::tfc3_rail()).geometry;
  for (auto& r : g.rails) std::fill(r.wall.begin(), r.wall.end(), 0);  // step rails only
  g.crown = g.camber = g.twist = 0;
  SurfaceModel s(g);
  const double whole = s.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width;
  CHECK(grid_integral(s, uniform(g, 33, 29)) == Approx(whole).epsilon(1e-12));
  CHECK(grid_integral(s, uniform(g, 193, 193)) == Approx(whole).epsilon(1e-12));
  // Independent estimate: midpoint sampling with the painter's rule applied through plain point-in-polygon tests.
  const int n = 1200;
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Point2 p{(i + 0.5) * g.length / n, (j + 0.5) * g.width / n};
      double z = g.base_recess;
      for (const auto& r : g.rails)
        if (contains(r.vertices, p)) z = r.recess[0];
      sum += z;
    }
  const double sampled = sum / (double(n) * n) * g.length * g.width;
  CHECK(sampled == Approx(whole).epsilon(2e-3));  // midpoint sampling of steps errs by O(h) ~ 1e-3
}

TEST_CASE("the grid's moments do not depend on the number of threads that build them", "[airbearing][surface][threads]") {
  // Rows are handed out to threads in chunks as they come free; each cell and face is computed by one thread from
  // the same inputs, so 1, 2 and 3 threads must give the same bits (tfc3 with its walls, crown, camber and twist).
  const auto g = read_rail_file(hdi::test::tfc3_rail()).geometry;
  const SurfaceModel s(g);
  const auto grid = uniform(g, 97, 83);
  const auto one = build_grid_geometry(s, grid, 1);
  for (int threads : {2, 3}) {
    const auto many = build_grid_geometry(s, grid, threads);
    REQUIRE(many.cells.size() == one.cells.size());
    std::size_t differ = 0;
    for (std::size_t k = 0; k < one.cells.size(); ++k) differ += one.cells[k].m != many.cells[k].m;
    for (std::size_t k = 0; k < one.east.size(); ++k) differ += one.east[k].m != many.east[k].m;
    for (std::size_t k = 0; k < one.north.size(); ++k) differ += one.north[k].m != many.north[k].m;
    CHECK(differ == 0);
  }
}

TEST_CASE("straight and cornered wall profiles integrate to their closed form", "[airbearing][surface][walls]") {
  const double R = 1e-6, w = 20e-6, side = 0.4 * mm;
  auto g = bare_slider(1 * mm, 1 * mm, R);
  SurfaceParams tight;  // reference accuracy: the closed form is checked to 1e-7
  tight.wall_tolerance = 1e-9;
  tight.wall_max_depth = 8;
  tight.wall_corners = WallCorners::Strip;  // the strip rule's closed forms (test_wall_rules.cpp has the others')
  SECTION("a wall outside the edge: linear from the rail top to the base over w") {
    g.wall_profiles.push_back({{0.0, w}, {0.0, R}});
    g.rails.push_back(rect_rail(0.3 * mm, 0.3 * mm, 0.7 * mm, 0.7 * mm, 0.0, 1));
    SurfaceModel s(g, tight);
    INFO(std::setprecision(17) << s.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width);
    // deficit R w / 2 per unit edge length; convex corners are left unfilled (the strip rule), or rounded with a
    // deficit pi R w^2 / 12 each with WallCorners::Round
    const double strip = R * (1 * mm * 1 * mm - side * side) - 4 * side * R * w / 2;
    const double expected = strip - 4 * std::numbers::pi * R * w * w / 12;
    SurfaceParams rounded = tight;
    rounded.wall_corners = WallCorners::Round;
    SurfaceModel sr(g, rounded);
    CHECK(sr.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width == Approx(expected).epsilon(1e-7));
    // the strip rule is integrated exactly (corners included): to rounding
    CHECK(s.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width == Approx(strip).epsilon(1e-12));
    CHECK(grid_integral(s, uniform(g, 41, 37)) == Approx(strip).epsilon(1e-12));
    CHECK(s.recess(0.7 * mm + w / 2, 0.5 * mm) == Approx(R / 2).epsilon(1e-12));
  }
  SECTION("a wall straddling the edge: half inside the rail, half outside") {
    g.wall_profiles.push_back({{-w / 2, w / 2}, {0.0, R}});
    g.rails.push_back(rect_rail(0.3 * mm, 0.3 * mm, 0.7 * mm, 0.7 * mm, 0.0, 1));
    SurfaceModel s(g, tight);
    INFO(std::setprecision(17) << grid_integral(s, uniform(g, 29, 31)));
    // straight parts cancel (+R w/8 inside, -R w/8 outside); corners: -R w^2/24 inside (both strips overlap
    // there), and outside -pi R w^2/96 when rounded, nothing with the strip rule
    const double strip = R * (1 * mm * 1 * mm - side * side) - 4 * R * w * w / 24;
    CHECK(grid_integral(s, uniform(g, 29, 31)) == Approx(strip).epsilon(1e-12));  // exact, own-rail walls too
    SurfaceParams rounded = tight;
    rounded.wall_corners = WallCorners::Round;
    CHECK(grid_integral(SurfaceModel(g, rounded), uniform(g, 29, 31)) ==
          Approx(strip - 4 * std::numbers::pi * R * w * w / 96).epsilon(1e-7));
    CHECK(s.recess(0.7 * mm - w / 4, 0.5 * mm) == Approx(R / 4).epsilon(1e-12));
  }
}

TEST_CASE("wall quadrature converges as its tolerance tightens", "[airbearing][surface][walls]") {
  auto g = read_rail_file(hdi::test::tfc3_rail()).geometry;
  Rect cell{0.70 * mm, 0.705 * mm, 0.40 * mm, 0.405 * mm};  // near the wall-profiled centre pad edges
  std::vector<double> values;
  for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    SurfaceParams p;
    p.exact_walls = false;  // the adaptive rule (the exact one does not depend on the tolerance)
    p.wall_tolerance = tol;
    p.wall_max_depth = 10;
    values.push_back(SurfaceModel(g, p).cell_moments(cell).mean_g(1));
  }
  const double ref = values.back();
  for (std::size_t i = 0; i + 1 < values.size(); ++i) {
    double err = std::abs(values[i] - ref), next = std::abs(values[i + 1] - ref);
    CHECK(err <= 1e-4 * 1.6e-6 * std::pow(1e-2, double(i)) + 1e-22);
    CHECK(next <= err + 1e-22);
  }
}

TEST_CASE("beside a single wall the exact strip rule gives the closed form at the default tolerance",
          "[airbearing][surface][walls]") {
  // A rail [0.3, 0.7]^2 mm at recess 0 on a base at R; its walls fall linearly from 0 at the edge to R at w
  // outside, with a kink at w / 2 (R / 4 there: two linear pieces). A cell across the right edge's straight part:
  // x in [0.69, 0.72] mm, y in [0.45, 0.46] mm; the wall covers x in [0.7, 0.7 + w] of it.
  const double R = 1e-6, w = 12e-6, x0 = 0.69 * mm, x1 = 0.72 * mm;
  auto g = bare_slider(1 * mm, 1 * mm, R);
  g.wall_profiles.push_back({{0.0, w / 2, w}, {0.0, R / 4, R}});
  g.rails.push_back(rect_rail(0.3 * mm, 0.3 * mm, 0.7 * mm, 0.7 * mm, 0.0, 1));
  const SurfaceModel exact(g);  // default parameters
  // integral of z over x in [x0, x1] per unit y: the rail part 0, the wall's two pieces, then the base
  const double xe = 0.7 * mm;
  const double wall = (w / 2) * (R / 4) / 2 + (w / 2) * (R / 4 + R) / 2;
  const double base = R * (x1 - (xe + w));
  const double mean = (wall + base) / (x1 - x0);
  const Rect cell{x0, x1, 0.45 * mm, 0.46 * mm};
  CHECK(exact.cell_moments(cell).mean_g(1) == Approx(mean).epsilon(1e-13));
  // second moment: the mean of z^2 (the pieces are linear: integral of z^2 = len (za^2 + za zb + zb^2) / 3)
  auto sq = [](double len, double za, double zb) { return len * (za * za + za * zb + zb * zb) / 3; };
  const double mean2 = (sq(w / 2, 0, R / 4) + sq(w / 2, R / 4, R) + R * R * (x1 - (xe + w))) / (x1 - x0);
  CHECK(exact.cell_moments(cell)(0, 0, 2) == Approx(mean2).epsilon(1e-13));
  // a horizontal face across the wall, and a vertical one inside it at w / 4 (z = R / 8)
  CHECK(exact.face_moments_y(0.455 * mm, x0, x1).mean_g(1) == Approx(mean).epsilon(1e-13));
  CHECK(exact.face_moments_x(xe + w / 4, 0.45 * mm, 0.46 * mm).mean_g(1) == Approx(R / 8).epsilon(1e-13));
  // a face along the edge exactly at the profile's kink (one distance all along it), and at its end
  CHECK(exact.face_moments_x(xe + w / 2, 0.45 * mm, 0.46 * mm).mean_g(1) == Approx(R / 4).epsilon(1e-13));
  CHECK(exact.face_moments_x(xe + w, 0.45 * mm, 0.46 * mm).mean_g(1) == Approx(R).epsilon(1e-13));
  // the adaptive rule at its default tolerance is only close
  SurfaceParams adaptive;
  adaptive.exact_walls = false;
  const double approx = SurfaceModel(g, adaptive).cell_moments(cell).mean_g(1);
  CHECK(approx == Approx(mean).epsilon(1e-3));
}

TEST_CASE("a face along a wall's edge at exactly one of its profile's points takes the profile's value there",
          "[airbearing][surface][walls][faces]") {
  // Binary-exact sizes, so that the face's distance from the edge is exactly the profile's middle point: the face
  // lies on the boundary between two linear pieces of the profile all along its length.
  const double R = 1e-6, e = std::ldexp(1.0, -11), w = std::ldexp(1.0, -17);  // edge at 0.488 mm, wall 7.6 um
  auto g = bare_slider(1 * mm, 1 * mm, R);
  g.wall_profiles.push_back({{0.0, w / 2, w}, {0.0, R / 4, R}});
  g.rails.push_back(rect_rail(std::ldexp(1.0, -12), std::ldexp(1.0, -12), e, e, 0.0, 1));
  const SurfaceModel s(g);
  CHECK(s.face_moments_x(e + w / 2, 0.3 * mm, 0.4 * mm).mean_g(1) == Approx(R / 4).epsilon(1e-13));
  CHECK(s.face_moments_x(e + w, 0.3 * mm, 0.4 * mm).mean_g(1) == Approx(R).epsilon(1e-13));
  CHECK(s.face_moments_x(e + w / 4, 0.3 * mm, 0.4 * mm).mean_g(1) == Approx(R / 8).epsilon(1e-13));
}

TEST_CASE("tfc3 with its walls integrates exactly: the same total on every grid, and cells as fine sampling",
          "[airbearing][surface][walls][tfc3]") {
  // With its wall profiles, crown, camber and twist. An exact rule is additive: the cells of any grid sum to the
  // integral over the whole slider to rounding (the adaptive rule, and node sampling, do not).
  const auto g = read_rail_file(hdi::test::tfc3_rail()).geometry;
  const SurfaceModel s(g);
  const double whole = s.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width;
  CHECK(grid_integral(s, uniform(g, 41, 37)) == Approx(whole).epsilon(1e-12));
  CHECK(grid_integral(s, uniform(g, 97, 89)) == Approx(whole).epsilon(1e-12));
  const hdi::core::Grid2D stretched{hdi::core::make_geometric_series_grid(0, g.length, {61, {}, {}, {1.07}}),
                                    hdi::core::make_geometric_series_grid(0, g.width, {47, {}, {}, {0.95}})};
  CHECK(grid_integral(s, stretched) == Approx(whole).epsilon(1e-12));
  // Cells where several walls meet at rail 1's polyline corners (the strip rule leaves thin unfilled wedges at
  // the convex ones), at the trailing pad and at the leading pads, against midpoint sampling of the exact
  // pointwise surface (SurfaceModel::offset), which errs by O(1/n) at the jumps.
  const Rect cells[] = {{0, 7.0833e-6, 20.19e-6, 33.65e-6},
                        {1.5e-6, 9.5e-6, 24e-6, 31e-6},
                        {0.832 * mm, 0.842 * mm, 0.045 * mm, 0.056 * mm},
                        {0.836 * mm, 0.8405 * mm, 0.30 * mm, 0.33 * mm},
                        {0.10 * mm, 0.12 * mm, 0.15 * mm, 0.17 * mm}};
  // 0.35 of the range over n: with the reference's wall rules the trailing pad's cell (x 0.836 mm) differs from
  // 600^2, 1200^2 and 3000^2 samples by 0.20 of it each time (11.463, 11.383, 11.399 nm against 11.410 nm: jumps
  // along the rows); the adaptive rule of before missed the polyline corners by 10 times a fifth
  for (const auto& c : cells) check_against_sampling(s, c, 600, 0.35);
}

TEST_CASE("the CML Air manual's sample slider (walls into the rail, taper, crown) integrates exactly too",
          "[airbearing][surface][walls]") {
  // Its rails have walls that start 10 um inside their edges (cutting into the rail), a 0.2 mm taper and crown and
  // camber: additivity over grids, and five cells where walls meet edges, a kink, the taper and a corner, against
  // 400^2-point sampling of the pointwise surface.
  const auto g = read_rail_file(hdi::test::data("cmlair_manual_sample_rail.dat")).geometry;
  REQUIRE(g.taper_length > 0);
  const SurfaceModel s(g);
  const double whole = s.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width;
  CHECK(grid_integral(s, uniform(g, 37, 41)) == Approx(whole).epsilon(1e-12));
  CHECK(grid_integral(s, uniform(g, 129, 97)) == Approx(whole).epsilon(1e-12));
  // cells across a straddling wall (rail 3's edge y = 0.15 mm, -10..10 um), across the kink of rail 2's top edge
  // at (1.2, 1.5501) mm, where the taper starts (x = 0.2 mm) over a wall, at the trailing-edge corner of rails 1
  // and 3, and across rail 1's lower edge (its wall 0..20 um outside, onto the base)
  const Rect cells[] = {{1.00 * mm, 1.05 * mm, 0.13 * mm, 0.17 * mm},
                        {1.19 * mm, 1.21 * mm, 1.54 * mm, 1.56 * mm},
                        {0.18 * mm, 0.22 * mm, 0.14 * mm, 0.16 * mm},
                        {2.03 * mm, 2.05 * mm, 0.33 * mm, 0.42 * mm},
                        {0.50 * mm, 0.55 * mm, 0.03 * mm, 0.07 * mm}};
  // a tenth of the tfc3 case's share (these cells' jumps lie across the samples' rows); measured differences 1e-7
  // to 0.028 nm against bounds of 0.05 to 0.2 nm
  for (const Rect& c : cells) check_against_sampling(s, c, 400, 0.02);
}

TEST_CASE("random sliders with walls, ramps, taper, crown, camber and twist integrate exactly",
          "[airbearing][surface][walls][random]") {
  // Fixed seeds. Each slider: 2-5 rails (triangles and convex quadrilaterals anywhere on it, overlapping, step
  // rails and a ramp), every edge with a random wall profile (outside only, straddling the edge, or starting 6 um
  // inside), a taper, crown, camber and twist. Checks: additivity over three grids, and small cells at rail
  // vertices (where strips meet and leave wedges) against 300^2-point sampling of the pointwise surface.
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    std::mt19937 rng(seed);
    auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    auto g = bare_slider(1 * mm, 0.8 * mm, 2.0e-6);
    g.taper_length = 0.1 * mm, g.taper_angle = 1e-3;
    g.crown = 10e-9, g.camber = 5e-9, g.twist = 3e-9;
    g.wall_profiles.push_back({{0.0, 5e-6, 12e-6}, {0.3e-6, 0.9e-6, 1.9e-6}});
    g.wall_profiles.push_back({{-6e-6, 0.0, 6e-6}, {0.0, 0.4e-6, 1.2e-6}});
    g.wall_profiles.push_back({{-6e-6, 2e-6, 9e-6, 20e-6}, {0.1e-6, 0.5e-6, 1.0e-6, 1.5e-6}});
    const int rails = 2 + static_cast<int>(rng() % 4);
    for (int r = 0; r < rails; ++r) {
      Rail rail;
      const double cx = uni(0.2, 0.8) * mm, cy = uni(0.2, 0.6) * mm, rad = uni(0.05, 0.18) * mm;
      const int nv = 3 + static_cast<int>(rng() % 2);
      std::vector<double> ang;
      for (int k = 0; k < nv; ++k) ang.push_back(uni(0, 2 * std::numbers::pi));
      std::sort(ang.begin(), ang.end());
      for (double a : ang) rail.vertices.push_back({cx + rad * std::cos(a), cy + 0.8 * rad * std::sin(a)});
      for (int k = 0; k < nv; ++k) rail.wall.push_back(static_cast<int>(rng() % 4));
      if (r == 0) {  // a ramp
        rail.kind = RailKind::Ramp;
        rail.recess = {uni(0, 0.6e-6), uni(0, 0.6e-6), uni(0, 0.6e-6)};
      } else {
        rail.recess = {uni(0, 1.2e-6), 0, 0};
      }
      g.rails.push_back(rail);
    }
    INFO("seed " << seed);
    // both the strip rule (planes only) and the reference's (rounded corners meeting ramps, the taper and sloped wall
    // pieces along conics, which the angular rule is split at) to 1e-11: measured 3e-15 to 7e-15 with the reference's
    SurfaceParams strip;
    strip.wall_corners = WallCorners::Strip;
    const SurfaceModel ss(g, strip);
    const double whole_strip = ss.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width;
    CHECK(grid_integral(ss, uniform(g, 90, 71)) == Approx(whole_strip).epsilon(1e-11));
    const SurfaceModel s(g);
    const double whole = s.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width;
    CHECK(grid_integral(s, uniform(g, 37, 29)) == Approx(whole).epsilon(1e-11));
    CHECK(grid_integral(s, uniform(g, 90, 71)) == Approx(whole).epsilon(1e-11));
    const hdi::core::Grid2D stretched{hdi::core::make_geometric_series_grid(0, g.length, {53, {}, {}, {1.04}}),
                                      hdi::core::make_geometric_series_grid(0, g.width, {47, {}, {}, {0.97}})};
    CHECK(grid_integral(s, stretched) == Approx(whole).epsilon(1e-11));
    for (int r = 0; r < rails; ++r) {
      const Point2 v = g.rails[static_cast<std::size_t>(r)].vertices[0];
      const double hx = uni(8, 25) * 1e-6, hy = uni(8, 25) * 1e-6;
      const Rect c{std::max(0.0, v.x - hx), std::min(g.length, v.x + hx), std::max(0.0, v.y - hy),
                   std::min(g.width, v.y + hy)};
      INFO("rail " << r + 1 << " vertex 1");
      check_against_sampling(s, c, 300, 0.2);  // the tfc3 case's share
    }
  }
}

TEST_CASE("face moments are exact along steps and average the two sides on an edge", "[airbearing][surface][faces]") {
  auto g = bare_slider(1 * mm, 1 * mm, 1e-6);
  g.rails.push_back(rect_rail(0.2 * mm, 0.3 * mm, 0.6 * mm, 0.7 * mm, 0.0));
  SurfaceModel s(g);
  CHECK(s.face_moments_x(0.4 * mm, 0.2 * mm, 0.5 * mm).mean_g(1) == Approx(1e-6 / 3).epsilon(1e-12));
  CHECK(s.face_moments_x(0.2 * mm, 0.2 * mm, 0.5 * mm).mean_g(1) == Approx(2e-6 / 3).epsilon(1e-9));
  CHECK(s.face_moments_y(0.35 * mm, 0.1 * mm, 0.3 * mm).mean_g(1) == Approx(0.5e-6).epsilon(1e-12));
  CHECK(s.face_moments_y(0.3 * mm, 0.1 * mm, 0.3 * mm).mean_g(1) == Approx(0.75e-6).epsilon(1e-9));
  // first moment along the face: uncovered half at tau < 0 -> mean tau g = -1/4 base
  CHECK(s.face_moments_y(0.35 * mm, 0.1 * mm, 0.3 * mm)(1, 1) == Approx(-0.25e-6).epsilon(1e-12));
}

TEST_CASE("mean powers of the spacing from moments equal direct quadrature and the flat closed form",
          "[airbearing][surface]") {
  auto g = read_rail_file(hdi::test::tfc3_rail()).geometry;
  SurfaceModel s(g);
  Attitude att{6.8718e-9, 117.281e-6, -2.175e-6};
  Rect cell{0.82 * mm, 0.83 * mm, 0.30 * mm, 0.31 * mm};
  auto m = s.cell_moments(cell);
  for (int n = 1; n <= 3; ++n) {
    double direct = s.cell_average(cell, [&](double x, double y, double gv) {
      return std::pow(att.hm + att.pitch * (g.length - x) + att.roll * (g.width / 2 - y) + gv, n);
    });
    CHECK(m.mean_h(n, att, g.length, g.width) == Approx(direct).epsilon(1e-10));
  }
  // A flat slider: mean h^2 = h_c^2 + (pitch a)^2 / 3 + (roll b)^2 / 3 on a cell of half sizes a, b.
  auto flat = bare_slider(1 * mm, 1 * mm, 0.0);
  SurfaceModel f(flat);
  Rect c{0.2 * mm, 0.4 * mm, 0.1 * mm, 0.2 * mm};
  Attitude a2{10e-9, 100e-6, 20e-6};
  const double hc = 10e-9 + 100e-6 * (1 * mm - 0.3 * mm) + 20e-6 * (0.5 * mm - 0.15 * mm);
  const double expected = hc * hc + std::pow(100e-6 * 0.1 * mm, 2) / 3 + std::pow(20e-6 * 0.05 * mm, 2) / 3;
  CHECK(f.cell_moments(c).mean_h(2, a2, 1 * mm, 1 * mm) == Approx(expected).epsilon(1e-13));
  CHECK(f.spacing(a2, 1 * mm, 0.5 * mm) == Approx(10e-9).epsilon(1e-14));  // hm at the trailing-edge centre
}

TEST_CASE("invalid geometry is refused with every problem listed", "[airbearing][surface][errors]") {
  auto g = bare_slider(1 * mm, 1 * mm, 1e-6);
  g.rails.push_back(rect_rail(0.2 * mm, 0.3 * mm, 1.6 * mm, 0.7 * mm, 0.0, 3));
  Rail bow;
  bow.vertices = {{0.1 * mm, 0.1 * mm}, {0.3 * mm, 0.3 * mm}, {0.3 * mm, 0.1 * mm}, {0.1 * mm, 0.3 * mm}};
  bow.wall.assign(4, 0);
  g.rails.push_back(bow);
  auto problems = g.validate();
  CHECK(problems.size() >= 3);  // outside, wall index, self-intersection
  CHECK_THROWS_AS(SurfaceModel(g), hdi::ConfigError);
}

TEST_CASE("the exact minimum spacing is found at corners and at the crown's interior minimum",
          "[airbearing][surface][clearance]") {
  SECTION("a flat rail: the lowest corner at the trailing edge on the side the roll lowers") {
    auto g = bare_slider(1 * mm, 0.8 * mm, 2e-6);
    g.rails.push_back(rect_rail(0.1 * mm, 0.1 * mm, 0.93 * mm, 0.7 * mm, 0.0));
    SurfaceModel s(g);
    Attitude att{10e-9, 100e-6, 5e-6};  // positive roll raises the inner edge: the outer TE corner is lowest
    auto m = s.min_spacing(att);
    const double expected = 10e-9 + 100e-6 * (1e-3 - 0.93e-3) + 5e-6 * (0.4e-3 - 0.7e-3);
    CHECK(m.h == Approx(expected).epsilon(1e-12));
    CHECK(m.x == Approx(0.93e-3).epsilon(1e-12));
    CHECK(m.y == Approx(0.7e-3).epsilon(1e-12));
  }
  SECTION("a crowned flat slider: the minimum of h = hm + pitch (L - x) - 4 C u (1 - u) inside") {
    auto g = bare_slider(1 * mm, 0.8 * mm, 0.0);
    g.crown = 20e-9;
    SurfaceModel s(g);
    Attitude att{10e-9, 20e-6, 0.0};
    // dh/dx = -pitch - 4 C (1 - 2u)/L = 0 -> u = (1 + pitch L / (4 C)) / 2
    const double L = 1e-3, u = 0.5 * (1 + 20e-6 * L / (4 * 20e-9));
    CHECK(u < 1);
    const double expected = 10e-9 + 20e-6 * (L - u * L) - 4 * 20e-9 * u * (1 - u);
    auto m = s.min_spacing(att);
    CHECK(m.h == Approx(expected).epsilon(1e-10));
    CHECK(m.x == Approx(u * L).epsilon(1e-9));
    // no grid node of a 193 x 193 grid does better
    for (int i = 0; i < 193; ++i)
      for (int j = 0; j < 193; ++j) CHECK_FALSE(s.spacing(att, L * i / 192, 0.8e-3 * j / 192) < m.h - 1e-18);
  }
}

TEST_CASE("with crown camber and twist no grid point lies below the exact minimum spacing on tfc3",
          "[airbearing][surface][clearance]") {
  auto g = read_rail_file(hdi::test::tfc3_rail()).geometry;
  g.twist = 3e-9;
  SurfaceModel s(g);
  Attitude att{6.8718e-9, 117.281e-6, -2.175e-6};
  auto m = s.min_spacing(att);
  double grid_min = 1e300;
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j) grid_min = std::min(grid_min, s.spacing(att, g.length * i / 400, g.width * j / 400));
  CHECK(m.h <= grid_min + 1e-18);
  CHECK(m.h > grid_min - 0.2e-9);  // the exact minimum lies within a grid cell's slope of the sampled one
  // the minimum lies on the trailing pad's edge x = 0.84 mm, where the surface steps (the wall beside it ends on that
  // line): the spacing there or just beside it (1 nm, a change of pitch x 1 nm ~ 1.2e-13 m) is the minimum
  double beside = s.spacing(att, m.x, m.y);
  for (double dx : {-1e-9, 1e-9})
    for (double dy : {-1e-9, 1e-9}) beside = std::min(beside, s.spacing(att, m.x + dx, m.y + dy));
  CHECK(beside == Approx(m.h).epsilon(0).margin(2e-13));
}
