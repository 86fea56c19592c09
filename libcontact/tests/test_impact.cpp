// The 421.40 elastic-plastic impact model: Hertz limit, yield, continuity, energy dissipation on a drop.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/contact/impact.hpp"
#include "test_util.hpp"

using namespace hdi::contact;
using hdi::test::UniformCells;
constexpr double pi = std::numbers::pi;

namespace {
ImpactParams sample() {
  ImpactParams p;  // 421.40 example: I_ey 100 GPa, I_ydst 10 GPa, I_rad 10 um
  p.elastic_modulus = 100e9;
  p.yield_strength = 10e9;
  p.impact_radius = 10e-6;
  p.poisson_ratio = 0.3;
  return p;
}

struct Drop {
  double ke_in, ke_out, max_interference;
};

// A rigid mass m falls at v0 onto the disk; velocity Verlet on m z'' = F(-z), the state committed every step.
template <class ForceOf>
Drop drop(double m, double v0, double contact_time, ForceOf force_of) {
  const double dt = contact_time / 20000;
  double z = 0, v = -v0, a = 0, dmax = 0;
  ImpactState state;
  for (int step = 0; step < 1000000; ++step) {
    double vh = v + 0.5 * dt * a;
    z += dt * vh;
    auto [f, next] = force_of(-z, state);
    state = next;
    a = f / m;
    v = vh + 0.5 * dt * a;
    dmax = std::max(dmax, -z);
    if (z > 0 && v > 0 && f == 0) break;
  }
  return {0.5 * m * v0 * v0, 0.5 * m * v * v, dmax};
}

// Hertz contact duration 2.87 (m^2 / (R E^2 v))^(1/5) (Johnson, Contact Mechanics, eq. 11.24), for the step size.
double hertz_time(double m, double r, double e, double v) { return 2.87 * std::pow(m * m / (r * e * e * v), 0.2); }
}  // namespace

TEST_CASE("impact force is Hertzian below yield", "[contact][impact]") {
  ImpactModel model(sample());
  for (double d : {1e-9, 1e-8, 1e-7}) {
    auto pt = model.point(d, {});
    // F = (4/3) E sqrt(R) d^3/2, a = sqrt(R d), p0 = 2 E a / (pi R)
    CHECK(pt.force == Approx(4.0 / 3 * 100e9 * std::sqrt(10e-6) * std::pow(d, 1.5)).epsilon(1e-13));
    CHECK(pt.contact_radius == Approx(std::sqrt(10e-6 * d)).epsilon(1e-13));
    CHECK(pt.max_pressure == Approx(2 * 100e9 * std::sqrt(10e-6 * d) / (pi * 10e-6)).epsilon(1e-13));
  }
}

TEST_CASE("impact yield starts where the Hertz peak pressure reaches K H", "[contact][impact]") {
  ImpactModel model(sample());
  double dy = model.yield_interference();
  double kh = (1.282 + 1.158 * 0.3) * 10e9;  // physics.md
  CHECK(model.limiting_pressure() == Approx(kh).epsilon(1e-14));
  CHECK(2 * 100e9 * std::sqrt(10e-6 * dy) / (pi * 10e-6) == Approx(kh).epsilon(1e-12));
  // force and slope are continuous at yield (the plastic slope pi p_y R equals the Hertz slope 2 E a there)
  double eps = 1e-7 * dy;
  double f_lo = model.point(dy - eps, {}).force, f_hi = model.point(dy + eps, {}).force;
  CHECK(f_hi == Approx(f_lo).epsilon(1e-6));
  double slope_hi = (model.point(dy + 2 * eps, {}).force - f_hi) / eps;
  CHECK(slope_hi == Approx(pi * kh * 10e-6).epsilon(1e-5));
  CHECK(model.point(3 * dy, {}).max_pressure == Approx(kh).epsilon(1e-14));
}

TEST_CASE("impact force is continuous at first touch", "[contact][impact]") {
  ImpactModel model(sample());
  const double r_slider = 10e-6;
  double prev = 0, worst = 0;
  const double dz = 1e-12;
  for (int k = 0; k <= 2000; ++k) {
    double z = 1e-9 - k * dz;  // lowest clearance from +1 nm to -1 nm
    UniformCells u(9, -2e-6, -2e-6, 4e-6, [&](double x, double y) { return z + (x * x + y * y) / (2 * r_slider); });
    auto res = model.evaluate(u.cells(), {}, {});
    double f = res.contact.force;
    if (z > 0) REQUIRE(f == 0.0);
    worst = std::max(worst, std::abs(f - prev));
    prev = f;
  }
  // the largest step is the Hertz slope 2 E sqrt(R d) at d = 1 nm times the step
  CHECK(worst <= 1.01 * 2 * 100e9 * std::sqrt(10e-6 * 1e-9) * dz);
  // and it vanishes with the interference: (4/3) E sqrt(R) d^3/2 = 4.2e-14 N at d = 1 fm
  CHECK(model.point(1e-15, {}).force < 1e-13);
  CHECK(model.point(0.0, {}).force == 0.0);
}

TEST_CASE("a drop onto the disk dissipates no energy while elastic and some when plastic", "[contact][impact]") {
  ImpactModel model(sample());
  const double m = 1.6e-6;  // a pico slider [kg]
  auto force = [&](double d, const ImpactState& s) {
    auto p = model.point(d, s);
    return std::pair{p.force, p.state};
  };
  for (double v0 : {0.05, 0.2, 0.6, 2.0}) {
    auto r = drop(m, v0, hertz_time(m, 10e-6, 100e9, v0), force);
    CAPTURE(v0, r.max_interference / model.yield_interference());
    // velocity Verlet with 20000 steps per contact conserves energy to ~1e-6: 1e-5 allows for it
    CHECK(r.ke_in - r.ke_out >= -1e-5 * r.ke_in);
    if (r.max_interference <= model.yield_interference()) {
      CHECK(r.ke_out == Approx(r.ke_in).epsilon(1e-5));
    } else {
      CHECK(r.ke_out < 0.99 * r.ke_in);  // yielding makes the rebound measurably slower
    }
  }
}

TEST_CASE("impact on a cell field gives the point model force moment and friction", "[contact][impact]") {
  auto params = sample();
  params.friction_coefficient = 0.2;
  ImpactModel model(params);
  const double depth = 2e-8, x0 = 3e-6, y0 = -1e-6;
  // a spherical cap of radius 10 um centred at (x0, y0) pressed 20 nm into the disk
  UniformCells u(21, x0 - 2e-6, y0 - 2e-6, 4e-6,
                 [&](double x, double y) { return -depth + ((x - x0) * (x - x0) + (y - y0) * (y - y0)) / 2e-5; });
  auto res = model.evaluate(u.cells(), {0, 0, 1e-4}, {});
  double f = model.point(depth, {}).force;
  CHECK(res.contact.force == Approx(f).epsilon(1e-12));
  CHECK(res.state.max_interference == Approx(depth).epsilon(1e-14));
  // symmetric cap: the force acts at (x0, y0), friction mu F along +x at the contact plane 0.1 mm below the point
  CHECK(res.contact.moment[0] == Approx(y0 * f).epsilon(1e-9));
  CHECK(res.contact.moment[1] == Approx(-x0 * f - 1e-4 * 0.2 * f).epsilon(1e-9));
  CHECK(res.contact.friction[0] == Approx(0.2 * f).epsilon(1e-12));
  for (double p : res.contact.pressure) CHECK(p >= 0.0);
}

TEST_CASE("impact drop on a cell field follows the point model", "[contact][impact]") {
  ImpactModel model(sample());
  const double m = 1.6e-6, v0 = 2.0;
  auto point_force = [&](double d, const ImpactState& s) {
    auto p = model.point(d, s);
    return std::pair{p.force, p.state};
  };
  auto field_force = [&](double d, const ImpactState& s) {
    UniformCells u(5, -1e-6, -1e-6, 2e-6, [&](double x, double y) { return -d + (x * x + y * y) / 2e-5; });
    auto r = model.evaluate(u.cells(), {}, s);
    return std::pair{r.contact.force, r.state};
  };
  double t = hertz_time(m, 10e-6, 100e9, v0);
  auto a = drop(m, v0, t, point_force), b = drop(m, v0, t, field_force);
  CHECK(b.ke_out == Approx(a.ke_out).epsilon(1e-12));  // same force law through the state plumbing
  CHECK(b.ke_out < b.ke_in);
}
