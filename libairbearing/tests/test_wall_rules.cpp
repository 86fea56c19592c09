// The reference's rules for rail.dat walls (docs/geometry.md, "Walls"): the zone of each walled edge (rounded convex
// corners, walls ending on an unwalled neighbour's line, concave corners split along the line to the offset lines'
// crossing, nearly collinear neighbours), which walls show where rails touch (WallVisibility), and rail points a
// little outside the outline. Closed forms on small constructed sliders, additivity over grids, sampling, model1.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;
using hdi::test::bare_slider;
using hdi::test::rect_rail;

namespace {
constexpr double mm = 1e-3;
constexpr double pi = std::numbers::pi;
double whole(const SurfaceModel& s) {
  const auto& g = s.geometry();
  return s.cell_moments({0, g.length, 0, g.width}).mean_g(1) * g.length * g.width;
}
double grid_integral(const SurfaceModel& s, const hdi::core::Grid2D& grid) {
  auto gg = build_grid_geometry(s, grid);
  double sum = 0;
  for (const auto& c : gg.cells) sum += c.rect.area() * c.mean_g(1);
  return sum;
}
hdi::core::Grid2D uniform(const SliderGeometry& g, std::size_t nx, std::size_t ny) {
  return {hdi::core::make_uniform_grid(0, g.length, nx), hdi::core::make_uniform_grid(0, g.width, ny)};
}
hdi::core::Grid2D stretched(const SliderGeometry& g) {
  return {hdi::core::make_geometric_series_grid(0, g.length, {61, {}, {}, {1.07}}),
          hdi::core::make_geometric_series_grid(0, g.width, {47, {}, {}, {0.95}})};
}
// Additivity over three grids (uniform, another uniform, stretched), to rel.
void check_additive(const SurfaceModel& s, double expected, double rel) {
  const auto& g = s.geometry();
  CHECK(grid_integral(s, uniform(g, 41, 37)) == Approx(expected).epsilon(rel));
  CHECK(grid_integral(s, uniform(g, 97, 89)) == Approx(expected).epsilon(rel));
  CHECK(grid_integral(s, stretched(g)) == Approx(expected).epsilon(rel));
}
// The exact cell mean against midpoint sampling of the pointwise surface at n x n points, within share of the
// samples' range over n (sampling errs by O(1/n) at the surface's jumps and kinks).
void check_against_sampling(const SurfaceModel& s, const Rect& c, int n, double share) {
  double sum = 0, lo = 1, hi = -1;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double z = s.offset(c.x0 + (i + 0.5) * (c.x1 - c.x0) / n, c.y0 + (j + 0.5) * (c.y1 - c.y0) / n);
      sum += z, lo = std::min(lo, z), hi = std::max(hi, z);
    }
  const double sampled = sum / (double(n) * n), exact = s.cell_moments(c).mean_g(1);
  INFO("cell x " << c.x0 * 1e3 << ".." << c.x1 * 1e3 << " mm, y " << c.y0 * 1e3 << ".." << c.y1 * 1e3 << " mm: exact "
                 << std::setprecision(12) << exact * 1e9 << " nm, sampled " << sampled * 1e9 << " nm");
  CHECK(std::abs(exact - sampled) <= share * (hi - lo) / n + 1e-15 * std::abs(exact));
}
SurfaceParams rule(WallCorners c, WallVisibility v = WallVisibility::Reference) {
  SurfaceParams p;
  p.wall_corners = c, p.wall_visibility = v;
  return p;
}
}  // namespace

TEST_CASE("a square rail walled all round gets rounded convex corners: area and volume in closed form",
          "[airbearing][surface][walls][corners]") {
  // Rail top 0 on a base at R; the wall falls linearly from 0 at the edge to R at w outside. Deficit of recess against
  // a vertical edge: R w / 2 per unit length of edge, and at each convex corner the quarter disc of radius w with the
  // profile in the distance to the vertex: integral of R (1 - rho / w) rho drho dtheta = pi R w^2 / 12.
  const double R = 1e-6, w = 20e-6, side = 0.4 * mm;
  auto g = bare_slider(1 * mm, 1 * mm, R);
  g.wall_profiles.push_back({{0.0, w}, {0.0, R}});
  g.rails.push_back(rect_rail(0.3 * mm, 0.3 * mm, 0.7 * mm, 0.7 * mm, 0.0, 1));
  const double strip = R * (1 * mm * 1 * mm - side * side) - 4 * side * R * w / 2;
  const double rounded = strip - 4 * pi * R * w * w / 12;
  const SurfaceModel s(g);  // the default is the reference's rule
  CHECK(whole(s) == Approx(rounded).epsilon(1e-13));  // an annular sector: exact to rounding
  // the cells of three grids cut the quarter discs anywhere; the angular rule is graded towards the cuts
  check_additive(s, rounded, 1e-12);
  // the integral of g^2: the straight part R^2 w / 3 per unit length against R^2 w for the base, the corner
  // int (R rho / w)^2 rho drho dtheta = pi R^2 w^2 / 8 against pi R^2 w^2 / 4
  const double sq = R * R * (1 * mm * 1 * mm - side * side) - 4 * side * R * R * (w - w / 3) -
                    4 * (pi * R * R * w * w / 4 - pi * R * R * w * w / 8);
  CHECK(s.cell_moments({0, g.length, 0, g.width}).mean_g(2) * g.length * g.width == Approx(sq).epsilon(1e-12));
  // at 45 degrees from the corner, half the reach out: half the profile
  CHECK(s.recess(0.7 * mm + w / (2 * std::sqrt(2.0)), 0.7 * mm + w / (2 * std::sqrt(2.0))) ==
        Approx(R / 2).epsilon(1e-12));
  // a face across the corner's cap at w / 2 beyond the right edge: rho = sqrt((w/2)^2 + tau^2), tau = y - 0.7 mm,
  // R rho / w up to tau* = w sqrt(3) / 2, the base beyond; int_0^tau* sqrt(a^2 + tau^2) = (tau* w + a^2 asinh(sqrt
  // 3)) / 2 with a = w / 2
  const double a = w / 2, ts = w * std::sqrt(3.0) / 2;
  const auto f = s.face_moments_x(0.7 * mm + a, 0.7 * mm, 0.7 * mm + w);
  CHECK(f.mean_g(1) == Approx((R / w * (ts * w + a * a * std::asinh(std::sqrt(3.0))) / 2 + R * (w - ts)) / w)
                           .epsilon(1e-12));
  CHECK(f.mean_g(2) == Approx((R * R / (w * w) * (a * a * ts + ts * ts * ts / 3) + R * R * (w - ts)) / w).epsilon(1e-12));
  // the strip rule leaves the quarter discs empty (the rule of before; this test fails with it)
  CHECK(whole(SurfaceModel(g, rule(WallCorners::Strip))) == Approx(strip).epsilon(1e-13));
  CHECK(std::abs(whole(s) - strip) > 1e-3 * (strip - rounded) + (strip - rounded) * 0.99);
}

TEST_CASE("a wall beside an unwalled edge ends on that edge's line, not on the perpendicular",
          "[airbearing][surface][walls][corners]") {
  // Rail A(0.3, 0.3) B(0.7, 0.3) C(0.7, 0.7) D(0.4, 0.7) mm; only AB has a wall (linear 0 -> R over w, outside:
  // y < 0.3 mm). At A the unwalled DA continues beyond A in the direction (-1, -4): AB's zone reaches past A's
  // perpendicular up to DA's line, a wedge of angle alpha = atan(1/4) where the profile runs in the distance to A
  // (deficit R w^2 alpha / 6). At B the unwalled BC is perpendicular: the wall ends on x = 0.7 mm.
  const double R = 1e-6, w = 20e-6, alpha = std::atan(0.25);
  auto g = bare_slider(1 * mm, 1 * mm, R);
  g.wall_profiles.push_back({{0.0, w}, {0.0, R}});
  Rail r;
  r.vertices = {{0.3 * mm, 0.3 * mm}, {0.7 * mm, 0.3 * mm}, {0.7 * mm, 0.7 * mm}, {0.4 * mm, 0.7 * mm}};
  r.wall = {1, 0, 0, 0};
  r.recess = {0, 0, 0};
  g.rails.push_back(r);
  const double base = R * (1 * mm * 1 * mm - 0.14 * mm * mm);
  const double expected = base - (0.4 * mm * R * w / 2 + R * w * w * alpha / 6);
  const SurfaceModel s(g);
  CHECK(whole(s) == Approx(expected).epsilon(1e-13));
  check_additive(s, expected, 1e-12);
  // in the wedge, half the reach from A at half its angle: half the profile; beyond DA's line: the base
  CHECK(s.recess(0.3 * mm - 0.5 * w * std::sin(alpha / 2), 0.3 * mm - 0.5 * w * std::cos(alpha / 2)) ==
        Approx(R / 2).epsilon(1e-12));
  CHECK(s.recess(0.3 * mm - 0.5 * w * std::sin(1.5 * alpha), 0.3 * mm - 0.5 * w * std::cos(1.5 * alpha)) == R);
  CHECK(s.recess(0.7 * mm + 1e-7, 0.3 * mm - w / 2) == R);  // past B: no cap
  // the strip rule stops at A's perpendicular, and puts AB's wall also outside DA next to A, on the inner side of
  // AB's line (the triangle x - 0.3 mm < y' / 4, y' = y - 0.3 mm < w: deficit R w^2 / 24)
  CHECK(whole(SurfaceModel(g, rule(WallCorners::Strip))) ==
        Approx(base - (0.4 * mm * R * w / 2 + R * w * w / 24)).epsilon(1e-13));
  // cells across the wedge against sampling (a tenth of the range over n: the wedge's edges are straight)
  check_against_sampling(s, {0.29 * mm, 0.305 * mm, 0.275 * mm, 0.302 * mm}, 400, 0.1);
}

TEST_CASE("at a concave corner the two walls' overlap is split along the line to their offset lines' crossing",
          "[airbearing][surface][walls][corners]") {
  // L-shaped rail with its reflex vertex V = (0.5, 0.5) mm: edge e (0.8, 0.5) -> V (wall 1, reach w1, outward +y)
  // and q: V -> (0.5, 0.8) (wall 2, reach w2, outward +x). Beyond V both strips overlap on [0, w2] x [0, w1]; the
  // offset lines cross at (w2, w1), so e's wall holds where x'/w2 >= y'/w1 (x', y' from V) and q's elsewhere. With
  // s = x'/w2, t = y'/w1, wall 1 = f1(t) (0, 3R/4 at 1/2, R at 1) and wall 2 = R s, the cell's mean is
  // int_0^1 f1(t)(1 - t) dt + int_0^1 R s (1 - s) ds = 11 R / 48 + R / 6 = 19 R / 48. (The strip rule, the shallower
  // of the two walls everywhere, gives less: f1 > R s on part of e's side.)
  const double R = 1e-6, w1 = 16e-6, w2 = 10e-6;
  auto g = bare_slider(1 * mm, 1 * mm, R);
  g.wall_profiles.push_back({{0.0, w1 / 2, w1}, {0.0, 0.75 * R, R}});
  g.wall_profiles.push_back({{0.0, w2}, {0.0, R}});
  Rail l;
  l.vertices = {{0.2 * mm, 0.2 * mm}, {0.8 * mm, 0.2 * mm}, {0.8 * mm, 0.5 * mm},
                {0.5 * mm, 0.5 * mm}, {0.5 * mm, 0.8 * mm}, {0.2 * mm, 0.8 * mm}};
  l.wall = {0, 0, 1, 2, 0, 0};
  l.recess = {0, 0, 0};
  g.rails.push_back(l);
  const SurfaceModel s(g);
  const Rect overlap{0.5 * mm, 0.5 * mm + w2, 0.5 * mm, 0.5 * mm + w1};
  CHECK(s.cell_moments(overlap).mean_g(1) == Approx(19 * R / 48).epsilon(1e-12));
  const double strip = SurfaceModel(g, rule(WallCorners::Strip)).cell_moments(overlap).mean_g(1);
  CHECK(strip < 19 * R / 48 * (1 - 1e-3));
  // on the split line, at a third of the way: both walls agree on nothing; e's side just below it takes f1
  CHECK(s.recess(0.5 * mm + 0.6 * w2, 0.5 * mm + 0.3 * w1) == Approx(0.75 * R * 0.6).epsilon(1e-12));
  check_against_sampling(s, overlap, 400, 0.1);
  check_additive(s, whole(s), 1e-12);
}

TEST_CASE("nearly collinear neighbours with different reaches cut the wider wall's end along the line to their "
          "crossing", "[airbearing][surface][walls][corners]") {
  // Rail A(0.3, 0.3) B(0.6, 0.3) C(0.9, 0.3 + 0.3 tan b) D(0.9, 0.7) E(0.3, 0.7) mm, b = 0.1 rad: AB carries a wall
  // of reach we = 20 um, BC one of reach wq = 10 um (both linear 0 -> R), the rest none. The offset lines of AB and
  // BC cross (we cos b - wq) / sin b = 99 um behind B: AB's zone is u <= len + kb s (s the distance from AB, kb =
  // (wq - we cos b) / (we sin b)), deficit R (len we / 2 + kb we^2 / 6); BC's zone reaches back from B to the same
  // crossing: a sector of angle gamma (between BC's outward normal and the direction to the crossing) where its
  // profile runs in the distance to B, deficit R wq^2 gamma / 6; at C its wall ends on the vertical CD: kc = -tan b.
  const double R = 1e-6, we = 20e-6, wq = 10e-6, b = 0.1;
  auto g = bare_slider(1.2 * mm, 1 * mm, R);
  g.wall_profiles.push_back({{0.0, we}, {0.0, R}});
  g.wall_profiles.push_back({{0.0, wq}, {0.0, R}});
  Rail r;
  r.vertices = {{0.3 * mm, 0.3 * mm}, {0.6 * mm, 0.3 * mm}, {0.9 * mm, 0.3 * mm + 0.3 * mm * std::tan(b)},
                {0.9 * mm, 0.7 * mm}, {0.3 * mm, 0.7 * mm}};
  r.wall = {1, 2, 0, 0, 0};
  r.recess = {0, 0, 0};
  g.rails.push_back(r);
  const double len_e = 0.3 * mm, len_q = 0.3 * mm / std::cos(b);
  const double kb = (wq - we * std::cos(b)) / (we * std::sin(b));
  const double back = (we * std::cos(b) - wq) / std::sin(b);  // the crossing: (0.6 mm - back, 0.3 mm - we)
  const double nqx = std::sin(b), nqy = -std::cos(b);          // BC's outward normal
  const double gamma = std::acos((nqx * -back + nqy * -we) / std::hypot(back, we));
  const double deficit = R * (len_e * we / 2 + kb * we * we / 6) + R * wq * wq * gamma / 6 +
                         R * (len_q * wq / 2 - std::tan(b) * wq * wq / 6);
  const double expected = R * (g.length * g.width - std::abs(signed_area(r.vertices))) - deficit;
  const SurfaceModel s(g);
  CHECK(back == Approx(99.2e-6).epsilon(1e-3));  // the crossing lies within AB: most of its wall's end is dropped
  CHECK(whole(s) == Approx(expected).epsilon(1e-12));
  check_additive(s, expected, 1e-12);
  // past the cut, near B at three quarters of AB's reach: no wall (base); before it, the profile
  CHECK(s.recess(0.6 * mm - 10e-6, 0.3 * mm - 0.75 * we) == R);
  CHECK(s.recess(0.6 * mm - 0.9 * back, 0.3 * mm - 0.05 * we) == Approx(0.05 * R).epsilon(1e-12));
  check_against_sampling(s, {0.49 * mm, 0.62 * mm, 0.275 * mm, 0.302 * mm}, 500, 0.1);
}

TEST_CASE("model1 of flying-td: walls of every step rail show (the reorder equivalence), sums additive, mean recess",
          "[airbearing][surface][walls][model1]") {
  // model1 lists its 0-nm pads first and the deeper fills after them, touching them. Under the reference's
  // visibility every step rail's walls stand on the finished surface outside its polygon; under rail order a later
  // polygon removes earlier walls inside it. With the rails reordered deepest first, rail order gives the
  // reference's surface (issue 26): the integrals agree to rounding, here under the strip rule (the two orders'
  // walls see other neighbours, so their zones differ under the reference's corners).
  auto file = read_rail_file(hdi::test::data("flying_td_model1_rail.dat"));
  auto g = file.geometry;
  g.crown = g.camber = g.twist = 0;  // the mean recess
  const double area = g.length * g.width;
  const SurfaceModel ref(g, rule(WallCorners::Strip, WallVisibility::Reference));
  auto sorted = g;
  std::stable_sort(sorted.rails.begin(), sorted.rails.end(),
                   [](const Rail& a, const Rail& b) { return a.recess[0] > b.recess[0]; });
  const SurfaceModel reordered(sorted, rule(WallCorners::Strip, WallVisibility::RailOrder));
  CHECK(whole(ref) == Approx(whole(reordered)).epsilon(1e-13));
  // issue 26's figures, from another computation (quoted to 0.001 nm; measured here 1133.9987 and 1137.7611)
  CHECK(whole(ref) / area == Approx(1133.997e-9).margin(0.005e-9));
  CHECK(whole(SurfaceModel(g, rule(WallCorners::Strip, WallVisibility::RailOrder))) / area ==
        Approx(1137.760e-9).margin(0.005e-9));
  // the default (the reference's corners and visibility): additive over grids; its cells match sampling at the
  // nearly collinear edges of rails 3 and 5 (rail.dat lines 20-28 and 102-117)
  const SurfaceModel s(file.geometry);
  check_additive(s, whole(s), 1e-12);
  check_against_sampling(s, {0.355 * mm, 0.402 * mm, 0.325 * mm, 0.336 * mm}, 400, 0.35);
  check_against_sampling(s, {0.630 * mm, 0.660 * mm, 0.365 * mm, 0.380 * mm}, 400, 0.35);
}

TEST_CASE("rail points a little outside the outline are moved onto it with a warning, far ones refused",
          "[airbearing][rail][walls]") {
  const std::string path = hdi::test::data("flying_td_model1_rail.dat");
  const auto file = read_rail_file(path);
  // rail 1 (a ramp) has two points at y = 701 um on the 700 um slider, lines 8 and 9
  REQUIRE(file.warnings.size() >= 2);
  CHECK(file.warnings[0].find(path + ":8: rail 1 point 3") == 0);
  CHECK(file.warnings[1].find(path + ":9: rail 1 point 4") == 0);
  const auto& ramp = file.geometry.rails[0];
  CHECK(ramp.vertices[2].y == 0.7e-3);
  CHECK(ramp.vertices[3].y == 0.7e-3);
  // the ramp keeps its plane: the one through its first three points as written (rail.dat lines 6-8, 10)
  Rail written;
  written.kind = RailKind::Ramp;
  written.vertices = {{1e-7, 688.1e-6}, {843.5e-6, 688.1e-6}, {843.5e-6, 701e-6}};
  written.recess = {1.524e-6, 1.524e-6, 2.54e-5};
  for (int k = 0; k < 3; ++k) CHECK(ramp.plane()[static_cast<std::size_t>(k)] == Approx(written.plane()[static_cast<std::size_t>(k)]).epsilon(1e-12));
  // 11 um outside (1.6 % of the width) is refused, naming the line and the limit
  std::string text = hdi::test::slurp(path);
  const std::string was = "8.4350E-004      7.0100E-004", now = "8.4350E-004      7.1100E-004";
  const auto at = text.find(was);
  REQUIRE(at != std::string::npos);
  text.replace(at, was.size(), now);
  try {
    (void)parse_rail_file("bad.dat", text);
    FAIL("a point 11 um outside was accepted");
  } catch (const hdi::InputError& e) {
    CHECK(e.line() == 8);
    CHECK(std::string(e.what()).find("by more than 1 % of its size") != std::string::npos);
  }
}
