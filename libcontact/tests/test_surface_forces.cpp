// Intermolecular and electrostatic pressure against physics.md.
#include <catch2/catch.hpp>
#include <cmath>

#include "hdi/contact/surface_forces.hpp"
#include "test_util.hpp"

using namespace hdi::contact;
using hdi::test::UniformCells;
constexpr double nm = 1e-9;

TEST_CASE("intermolecular pressure vanishes at the zero crossing of physics.md", "[contact][intermolecular]") {
  const double a = 1e-19, b = 1e-76;
  double h0 = intermolecular_zero(a, b);
  CHECK(h0 == Approx(0.226 * nm).epsilon(3e-3));  // physics.md quotes 3 digits
  // at h0 the two terms cancel: residual below 1e-12 of the attractive term
  double attractive = a / (6 * 3.141592653589793 * h0 * h0 * h0);
  CHECK(std::abs(intermolecular_pressure(h0, a, b)) < 1e-12 * attractive);
  CHECK(intermolecular_pressure(0.99 * h0, a, b) > 0);  // repulsive inside
  CHECK(intermolecular_pressure(1.01 * h0, a, b) < 0);  // attractive outside
}

TEST_CASE("intermolecular pressure matches physics.md at 1 2 and 5 nm", "[contact][intermolecular]") {
  SurfaceForces f(SurfaceForceParams{});
  // 3 significant digits quoted: 1e-3 relative covers the rounding
  CHECK(f.pressure(1 * nm) == Approx(-5.30e6).epsilon(1e-3));
  CHECK(f.pressure(2 * nm) == Approx(-6.63e5).epsilon(1e-3));
  CHECK(f.pressure(5 * nm) == Approx(-4.24e4).epsilon(1e-3));
}

TEST_CASE("electrostatic pressure is minus eps0 V squared over twice h squared", "[contact][intermolecular]") {
  SurfaceForceParams p;
  p.intermolecular = false;
  p.potential = 0.5;
  SurfaceForces f(p);
  // 8.8541878128e-12 * 0.25 / (2 * 1e-16) = 11067.7 Pa, computed by hand
  CHECK(f.pressure(10 * nm) == Approx(-11067.7347).epsilon(1e-8));
  p.intermolecular = true;
  SurfaceForces both(p);
  CHECK(both.pressure(3 * nm) == Approx(intermolecular_pressure(3 * nm, 1e-19, 1e-76) - 8.8541878128e-12 * 0.25 / (2 * 9 * nm * nm)).epsilon(1e-12));
}

TEST_CASE("surface pressure is held at the clearance floor below it", "[contact][intermolecular]") {
  SurfaceForceParams p;
  p.min_clearance = 0.3 * nm;
  SurfaceForces f(p);
  CHECK(f.pressure(-2 * nm) == f.pressure(0.3 * nm));
  CHECK(f.pressure(0.0) == f.pressure(0.3 * nm));
  // continuous at the floor: the value just above differs by the slope times the step
  CHECK(f.pressure(0.3 * nm * (1 + 1e-9)) == Approx(f.pressure(0.3 * nm)).epsilon(1e-7));
}

TEST_CASE("surface force moments vanish for gaps symmetric about the point", "[contact][intermolecular]") {
  SurfaceForceParams p;
  p.potential = 1.0;
  SurfaceForces f(p);
  const double x0 = 5e-4, y0 = 2e-4;
  UniformCells u(12, x0 - 6e-5, y0 - 6e-5, 12e-5, [&](double x, double y) {
    double dx = (x - x0) / 1e-5, dy = (y - y0) / 1e-5;
    return (2.0 + 0.3 * dx * dx + 0.1 * dy * dy - 0.05 * dx * dy) * nm;
  });
  auto r = f.evaluate(u.cells(), {x0, y0, 1e-3});
  REQUIRE(r.force < 0);  // attractive
  CHECK(std::abs(r.moment[0]) < 1e-9 * std::abs(r.force) * 6e-5);
  CHECK(std::abs(r.moment[1]) < 1e-9 * std::abs(r.force) * 6e-5);
  CHECK(r.friction[0] == 0.0);  // no friction from non-contact forces
  // and the force is the sum of p A
  double sum = 0;
  for (std::size_t i = 0; i < u.h.size(); ++i) sum += f.pressure(u.h[i]) * u.area[i];
  CHECK(r.force == Approx(sum).epsilon(1e-12));
}
