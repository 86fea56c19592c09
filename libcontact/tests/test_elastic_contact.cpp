// The 5.1 quasi-static elastic contact model against Love's square, Hertz and the Boussinesq flat punch.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/contact/elastic_contact.hpp"
#include "hdi/core/grid.hpp"

using namespace hdi::contact;
using hdi::core::Field2D;
using hdi::core::Grid2D;
using hdi::core::make_uniform_grid;
constexpr double pi = std::numbers::pi;
constexpr double e_star = 100e9;

namespace {
// Uniform square grid of n x n cells on [-half, half]^2 and the cell-averaged clearance of a paraboloid
// h = -d + (x^2 + y^2) / (2R) (mean of x^2 over [a, b] is (a^2 + ab + b^2) / 3).
struct Case {
  Grid2D edges;
  Field2D h;
};
Case sphere(std::size_t n, double half, double d, double r) {
  Case c{{make_uniform_grid(-half, half, n + 1), make_uniform_grid(-half, half, n + 1)}, Field2D(n, n)};
  const auto& x = c.edges.x.nodes();
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      double mx = (x[i] * x[i] + x[i] * x[i + 1] + x[i + 1] * x[i + 1]) / 3;
      double my = (x[j] * x[j] + x[j] * x[j + 1] + x[j + 1] * x[j + 1]) / 3;
      c.h(i, j) = -d + (mx + my) / (2 * r);
    }
  return c;
}
}  // namespace

TEST_CASE("rectangle influence matches Love at the centre of a square and a point load far away",
          "[contact][elastic]") {
  const double a = 1e-6;
  // centre of a square of side 2a: w = 8 a ln(1 + sqrt 2) p / (pi E*) (Johnson, Contact Mechanics, sec. 3.4)
  CHECK(rectangle_influence(0, 0, -a, a, -a, a, e_star) == Approx(8 * a * std::log(1 + std::sqrt(2.0)) / (pi * e_star)).epsilon(1e-13));
  // far field: the resultant 4a^2 p acts as a point load, w = P / (pi E* r); the next term is O((a/r)^2) ~ 1e-4
  double r = 100 * a;
  CHECK(rectangle_influence(r, 0, -a, a, -a, a, e_star) == Approx(4 * a * a / (pi * e_star * r)).epsilon(2e-4));
  // corner of a rectangle: a quarter of the centre value of the doubled rectangle (superposition)
  CHECK(rectangle_influence(0, 0, 0, a, 0, 2 * a, e_star) ==
        Approx(0.25 * rectangle_influence(0, 0, -a, a, -2 * a, 2 * a, e_star)).epsilon(1e-13));
}

TEST_CASE("elastic sphere on flat force follows Hertz within two percent", "[contact][elastic]") {
  ElasticContact model(ElasticContactParams{});
  const double r = 5e-3;
  // one grid for the whole force-indentation curve: 46^2 cells on [-12.4, 12.4] um, so that the smallest contact
  // radius (5.5 um at 6 nm) spans 10 cells and the largest interfering disc (11 um) ~1300 unknowns
  auto base = sphere(46, 12.4e-6, 0.0, r);
  for (double d : {6e-9, 9e-9, 12e-9}) {
    double a = std::sqrt(r * d);
    Field2D h = base.h;
    for (auto& v : h.values()) v -= d;
    auto res = model.evaluate(base.edges, h);
    CAPTURE(d, res.contact.iterations, res.unknowns);
    REQUIRE(res.contact.status == ContactStatus::Contact);
    REQUIRE(res.block_size == 1);
    double hertz = 4.0 / 3 * e_star * std::sqrt(r) * std::pow(d, 1.5);
    CHECK(res.contact.force == Approx(hertz).epsilon(0.02));  // the 2 %
    // the peak lies at the centre cell, which averages the Hertz profile over a tenth of a: 3 % covers it
    CHECK(res.contact.max_pressure == Approx(2 * e_star * a / (pi * r)).epsilon(0.03));
    // contact area pi a^2, resolved to one ring of cells (2 pi a dx / (pi a^2) = 2 / 10): 20 %
    CHECK(res.contact.real_area == Approx(pi * a * a).epsilon(0.2));
    // the interfering disc is twice the contact area, so tensile points must have been removed
    CHECK(res.contact.iterations > 1);
    for (double p : res.contact.pressure) REQUIRE(p >= 0.0);
  }
}

TEST_CASE("elastic flat punch pressure follows the Boussinesq solution", "[contact][elastic]") {
  ElasticContact model(ElasticContactParams{});
  const double a = 10e-6, d = 10e-9;
  const std::size_t n = 40;
  Grid2D edges{make_uniform_grid(-1.25 * a, 1.25 * a, n + 1), make_uniform_grid(-1.25 * a, 1.25 * a, n + 1)};
  Field2D h(n, n);
  const double dx = 2.5 * a / n;
  std::size_t inside = 0;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      double x = -1.25 * a + (static_cast<double>(i) + 0.5) * dx, y = -1.25 * a + (static_cast<double>(j) + 0.5) * dx;
      bool in = x * x + y * y < a * a;
      h(i, j) = in ? -d : 1e-6;
      inside += in;
    }
  auto res = model.evaluate(edges, h);
  REQUIRE(res.contact.status == ContactStatus::Contact);
  // compare with the punch of the same area as the staircase of cells
  double ae = std::sqrt(static_cast<double>(inside) * dx * dx / pi);
  // F = 2 E* a d; piecewise-constant pressure under the inverse-square-root edge: 3 %
  CHECK(res.contact.force == Approx(2 * e_star * ae * d).epsilon(0.03));
  // p(r) = E* d / (pi sqrt(a^2 - r^2)) away from the edge (r <= 0.7 a): 5 %
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      double x = -1.25 * a + (static_cast<double>(i) + 0.5) * dx, y = -1.25 * a + (static_cast<double>(j) + 0.5) * dx;
      double rr = std::hypot(x, y);
      if (rr > 0.7 * a) continue;
      CHECK(res.contact.pressure[i + n * j] == Approx(e_star * d / (pi * std::sqrt(ae * ae - rr * rr))).epsilon(0.05));
    }
  for (double p : res.contact.pressure) REQUIRE(p >= 0.0);
}

TEST_CASE("elastic contact of a wavy surface has no tensile pressure and a closed gap", "[contact][elastic]") {
  ElasticContact model(ElasticContactParams{});
  const std::size_t n = 30;
  const double half = 15e-6;
  Grid2D edges{make_uniform_grid(-half, half, n + 1), make_uniform_grid(-half, half, n + 1)};
  Field2D h(n, n);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      double x = -half + (static_cast<double>(i) + 0.5) * 1e-6, y = -half + (static_cast<double>(j) + 0.5) * 1e-6;
      h(i, j) = -5e-9 + 8e-9 * (1 - std::cos(2 * pi * x / 10e-6) * std::cos(2 * pi * y / 14e-6)) / 2;
    }
  auto res = model.evaluate(edges, h);
  REQUIRE(res.contact.status == ContactStatus::Contact);
  for (double p : res.contact.pressure) REQUIRE(p >= 0.0);
  // complementarity, checked independently: deformed gap h + C p is ~0 where p > 0 and >= 0 everywhere
  std::vector<double> w(n * n, 0.0);
  for (std::size_t b = 0; b < n * n; ++b) {
    double pb = res.contact.pressure[b];
    if (pb == 0) continue;
    double bx = -half + static_cast<double>(b % n) * 1e-6, by = -half + static_cast<double>(b / n) * 1e-6;
    for (std::size_t k = 0; k < n * n; ++k) {
      double x = -half + (static_cast<double>(k % n) + 0.5) * 1e-6, y = -half + (static_cast<double>(k / n) + 0.5) * 1e-6;
      w[k] += pb * rectangle_influence(x, y, bx, bx + 1e-6, by, by + 1e-6, e_star);
    }
  }
  for (std::size_t k = 0; k < n * n; ++k) {
    double gap = h.values()[k] + w[k];
    if (res.contact.pressure[k] > 0) CHECK(std::abs(gap) < 1e-6 * 5e-9);  // solved to round-off of the LU
    else CHECK(gap > -1e-6 * 5e-9);
  }
}

TEST_CASE("elastic contact on a reduced grid stays close to Hertz", "[contact][elastic]") {
  ElasticContactParams p;
  p.max_unknowns = 1000;  // forces 2 x 2 blocks for the ~3600 interfering cells
  ElasticContact model(p);
  const double r = 5e-3, d = 8e-9, a = std::sqrt(r * d);
  auto c = sphere(76, 1.6 * a, d, r);
  auto res = model.evaluate(c.edges, c.h);
  CHECK(res.block_size > 1);
  CHECK(res.unknowns <= 1000);
  // 2 x 2 blocks of the 76^2 grid are the 38^2 grid of the full-resolution test: the same 2 %
  CHECK(res.contact.force == Approx(4.0 / 3 * e_star * std::sqrt(r) * std::pow(d, 1.5)).epsilon(0.02));
}

TEST_CASE("elastic contact without interference carries no pressure", "[contact][elastic]") {
  ElasticContact model(ElasticContactParams{});
  auto c = sphere(10, 1e-5, -1e-9, 5e-3);  // lowest point 1 nm above the disk
  auto res = model.evaluate(c.edges, c.h);
  CHECK(res.contact.status == ContactStatus::NoContact);
  CHECK(res.contact.force == 0.0);
}
