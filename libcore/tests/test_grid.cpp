#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "hdi/core/error.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/core/interpolation.hpp"

using namespace hdi::core;

TEST_CASE("a uniform grid has equal spacing and exact end points", "[core][grid]") {
  auto g = make_uniform_grid(0.0, 0.85e-3, 193);
  REQUIRE(g.size() == 193);
  CHECK(g.front() == 0.0);
  CHECK(g.back() == 0.85e-3);
  for (std::size_t i = 0; i + 1 < g.size(); ++i) CHECK(g.spacing(i) == Approx(0.85e-3 / 192).epsilon(1e-12));
}

TEST_CASE("one geometric section has the closed-form spacings d r^k", "[core][grid]") {
  // n intervals with ratio r on a length L: d_k = L r^k (r - 1) / (r^n - 1).
  const double L = 1.0, r = 1.1;
  const std::size_t n = 20;
  GeometricSeriesSpec spec{n + 1, {}, {}, {r}};
  auto g = make_geometric_series_grid(0.0, L, spec);
  REQUIRE(g.size() == n + 1);
  for (std::size_t k = 0; k < n; ++k)
    CHECK(g.spacing(k) == Approx(L * std::pow(r, double(k)) * (r - 1) / (std::pow(r, double(n)) - 1)).epsilon(1e-12));
}

TEST_CASE("sectioned series put the control indices on the control points", "[core][grid]") {
  // run.dat style: nsx = 3, xnt(2..3), nxt(2..3), dxr(1..3)
  GeometricSeriesSpec spec{65, {0.2, 0.9}, {20, 50}, {0.9, 1.0, 1.05}};
  auto g = make_geometric_series_grid(0.0, 1.0, spec);
  REQUIRE(g.size() == 65);
  CHECK(g[19] == Approx(0.2).epsilon(1e-14));
  CHECK(g[49] == Approx(0.9).epsilon(1e-14));
  CHECK(g.spacing(20) == Approx(0.7 / 30).epsilon(1e-12));  // middle section uniform
  CHECK(g.spacing(1) / g.spacing(0) == Approx(0.9).epsilon(1e-12));
  CHECK(g.spacing(51) / g.spacing(50) == Approx(1.05).epsilon(1e-12));
}

TEST_CASE("an invalid series spec lists every problem", "[core][grid]") {
  GeometricSeriesSpec spec{65, {0.9, 0.2}, {50, 20}, {1.0, -1.0, 1.0}};
  auto problems = spec.validate(0.0, 1.0);
  CHECK(problems.size() >= 3);
  CHECK_THROWS_AS(make_geometric_series_grid(0.0, 1.0, spec), hdi::ConfigError);
  CHECK_THROWS_AS(Grid1D({0.0, 1.0, 1.0}), hdi::ConfigError);
}

TEST_CASE("a mirrored half grid is symmetric about its last node", "[core][grid]") {
  const Grid1D half(std::vector<double>{0.0, 0.1, 0.25, 0.5});
  const auto g = mirror_grid(half);
  REQUIRE(g.size() == 7);
  const double expected[] = {0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0};
  for (std::size_t i = 0; i < 7; ++i) CHECK(g[i] == Approx(expected[i]).epsilon(0).margin(1e-15));
  CHECK(mirror_grid(Grid1D(std::vector<double>{2.0, 3.0})).nodes() == std::vector<double>{2.0, 3.0, 4.0});
}

TEST_CASE("x.dat round trip keeps the nodes (normalized by the length on disk)", "[core][grid][io]") {
  auto g = make_geometric_series_grid(0.0, 0.85e-3, {33, {0.5e-3}, {10}, {1.2, 0.95}});
  const std::string path = "test_core_x.dat";
  write_grid_file(path, g, 0.85e-3);
  auto back = read_grid_file(path, 0.85e-3);
  REQUIRE(back.size() == g.size());
  for (std::size_t i = 0; i < g.size(); ++i) CHECK(back[i] == Approx(g[i]).epsilon(1e-14));
  std::remove(path.c_str());
}

TEST_CASE("a linear table interpolates and holds its end values", "[core][interpolation]") {
  LinearTable t({0.0, 1.0, 3.0}, {0.0, 7200.0, 7200.0});
  CHECK(t(0.5) == Approx(3600.0));
  CHECK(t(-1.0) == 0.0);
  CHECK(t(10.0) == 7200.0);
  CHECK_THROWS_AS(LinearTable({0.0, 0.0}, {1.0, 2.0}), hdi::ConfigError);
}

TEST_CASE("bilinear interpolation is exact for bilinear fields", "[core][interpolation]") {
  Grid2D grid{make_geometric_series_grid(0, 1, {9, {}, {}, {1.3}}), make_uniform_grid(0, 2, 5)};
  Field2D f(grid.nx(), grid.ny());
  auto fn = [](double x, double y) { return 1 + 2 * x - 3 * y + 0.5 * x * y; };
  for (std::size_t j = 0; j < grid.ny(); ++j)
    for (std::size_t i = 0; i < grid.nx(); ++i) f(i, j) = fn(grid.x[i], grid.y[j]);
  CHECK(interpolate_bilinear(grid, f, 0.37, 1.21) == Approx(fn(0.37, 1.21)).epsilon(1e-13));
}

TEST_CASE("empty grids and tables, NaN look-ups and mismatched fields are errors, not reads past the end",
          "[core][grid][errors]") {
  const Grid1D empty;
  CHECK_THROWS_AS(empty.front(), hdi::ConfigError);
  CHECK_THROWS_AS(empty.back(), hdi::ConfigError);
  CHECK_THROWS_AS(empty.locate(0.0), hdi::ConfigError);
  CHECK_THROWS_AS(empty.dual_edges(), hdi::ConfigError);
  CHECK_THROWS_AS(LinearTable{}(0.5), hdi::ConfigError);
  const LinearTable t({0.0, 1.0, 2.0}, {0.0, 10.0, 0.0});
  CHECK(t(0.25) == Approx(2.5));
  CHECK(t(-1.0) == 0.0);  // end values held outside
  CHECK_THROWS_AS(t(std::nan("")), hdi::ConfigError);
  const Grid2D g{make_uniform_grid(0, 1, 5), make_uniform_grid(0, 1, 5)};
  Field2D f(5, 5, 2.0);
  CHECK(interpolate_bilinear(g, f, 0.3, 0.7) == Approx(2.0));
  CHECK_THROWS_AS(interpolate_bilinear(g, Field2D(2, 2), 0.3, 0.7), hdi::ConfigError);
  CHECK_THROWS_AS(interpolate_bilinear(g, f, std::nan(""), 0.7), hdi::ConfigError);
  CHECK_THROWS_AS(interpolate_bilinear(Grid2D{}, Field2D{}, 0.3, 0.7), hdi::ConfigError);
  CHECK_THROWS_AS(Field2D(std::size_t{1} << 33, std::size_t{1} << 31), std::length_error);
  CHECK_THROWS_AS(read_matrix_file("none.dat", std::size_t{1} << 32, std::size_t{1} << 32), hdi::ConfigError);
}
