// Greenwood-Williamson and Chang-Etsion-Bogy asperity contact against physics.md, limits, friction and moments.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/contact/asperity.hpp"
#include "test_util.hpp"

using namespace hdi::contact;
using hdi::test::UniformCells;
constexpr double nm = 1e-9;
constexpr double pi = std::numbers::pi;

namespace {
// physics.md worked example: E 100 GPa composite, sigma 2 nm, eta 2e11 m^-2, R 1 um
AsperityContactParams worked(AsperityModel model, IntegralAccuracy acc) {
  AsperityContactParams p;
  p.model = model;
  p.accuracy = acc;
  p.material.elastic_modulus = 100e9;
  p.zones = {RoughnessZone{}};
  p.zones[0].sigma = 2 * nm;
  p.zones[0].density = 2e11;
  p.zones[0].radius = 1e-6;
  p.gating = GlideGating::None;
  return p;
}
}  // namespace

TEST_CASE("GW pressure and area reproduce the worked numbers of physics.md", "[contact][asperity]") {
  for (auto acc : {IntegralAccuracy::Fast, IntegralAccuracy::Accurate}) {
    AsperityContact gw(worked(AsperityModel::GreenwoodWilliamson, acc));
    // physics.md gives 5 digits (4 for 629.6): 1e-4 relative covers the rounding
    CHECK(gw.pressure(2 * nm) == Approx(1.8048e5).epsilon(1e-4));
    CHECK(gw.pressure(4 * nm) == Approx(1.5857e4).epsilon(1e-4));
    CHECK(gw.pressure(6 * nm) == Approx(629.6).epsilon(1e-4));
    CHECK(gw.area_ratio(2 * nm) == Approx(1.047e-4).epsilon(5e-4));  // 4 digits quoted
  }
}

TEST_CASE("fast contact pressure is within 1e-6 of the accurate one over the whole clearance range",
          "[contact][asperity]") {
  for (auto model : {AsperityModel::GreenwoodWilliamson, AsperityModel::ChangEtsionBogy}) {
    auto pf = worked(model, IntegralAccuracy::Fast);
    auto pa = worked(model, IntegralAccuracy::Accurate);
    // a soft material gives a critical interference of ~0.3 sigma, so that the CEB plastic terms matter
    pf.material.yield_strength = pa.material.yield_strength = 1e9;
    AsperityContact fast(pf), accurate(pa);
    double worst_p = 0, worst_a = 0;
    for (double s = -11.0; s < 29.9; s += 0.0173) {
      double h = s * 2 * nm;
      worst_p = std::max(worst_p, std::abs(fast.pressure(h) / accurate.pressure(h) - 1));
      worst_a = std::max(worst_a, std::abs(fast.area_ratio(h) / accurate.area_ratio(h) - 1));
    }
    CHECK(worst_p < 1e-6);  // the requirement
    CHECK(worst_a < 1e-6);
  }
}

TEST_CASE("contact pressure is continuous and decreasing in clearance", "[contact][asperity]") {
  for (auto model : {AsperityModel::GreenwoodWilliamson, AsperityModel::ChangEtsionBogy}) {
    auto p = worked(model, IntegralAccuracy::Fast);
    p.material.yield_strength = 1e9;
    AsperityContact c(p);
    const double sigma = 2 * nm, ds = 1e-3;
    double prev = c.pressure(-12 * sigma);
    for (double s = -12 + ds; s < 29.5; s += ds) {
      double cur = c.pressure(s * sigma);
      REQUIRE(cur < prev);
      // continuity: the step in ln p is bounded by ds times the slope of ln p, which is below 1.5 s + 5 here
      REQUIRE(std::log(prev / cur) < ds * (1.5 * std::abs(s) + 5));
      prev = cur;
    }
    // across the switch from quadrature to table at s = -10: relative jump below the table error
    double below = c.pressure(-10 * sigma * (1 + 1e-12)), above = c.pressure(-10 * sigma * (1 - 1e-12));
    CHECK(std::abs(below / above - 1) < 1e-6);
  }
}

TEST_CASE("CEB equals GW when the critical interference is large", "[contact][asperity]") {
  auto pg = worked(AsperityModel::GreenwoodWilliamson, IntegralAccuracy::Accurate);
  auto pc = worked(AsperityModel::ChangEtsionBogy, IntegralAccuracy::Accurate);
  // default material (Y 10 GPa, nu 0.3): w_c = 65.5 nm = 32.8 sigma, so plastic summits have weight < 1e-150
  AsperityContact gw(pg), ceb(pc);
  CHECK(critical_interference(1e-6, pc.material) / (2 * nm) > 30);
  for (double s : {-4.0, -1.0, 0.0, 1.0, 3.0, 6.0}) {
    CHECK(ceb.pressure(s * 2 * nm) == Approx(gw.pressure(s * 2 * nm)).epsilon(1e-12));
    CHECK(ceb.area_ratio(s * 2 * nm) == Approx(gw.area_ratio(s * 2 * nm)).epsilon(1e-12));
  }
}

TEST_CASE("CEB summit force jumps by three halves at the critical interference", "[contact][asperity]") {
  ContactMaterial m;
  const double r = 1e-6, wc = critical_interference(r, m);
  // w_c = R (pi K H / 2E)^2 with K H = (1.282 + 1.158 nu) Y (physics.md)
  double kh = (1.282 + 1.158 * 0.3) * 10e9;
  CHECK(wc == Approx(r * std::pow(pi * kh / (2 * 100e9), 2)).epsilon(1e-14));
  double below = ceb_summit_force(wc * (1 - 1e-9), r, m), above = ceb_summit_force(wc * (1 + 1e-9), r, m);
  // Hertz (4/3) E sqrt(R) w_c^3/2 = (2/3) pi K H R w_c against plastic pi K H R w_c: ratio 3/2
  CHECK(above / below == Approx(1.5).epsilon(1e-8));
  CHECK(ceb_summit_area(wc * (1 + 1e-9), r, m) / ceb_summit_area(wc * (1 - 1e-9), r, m) == Approx(1.0).epsilon(1e-8));
  // far above w_c the area is pi R (2w - w_c) and the force K H times it
  CHECK(ceb_summit_force(3 * wc, r, m) == Approx(kh * pi * r * 5 * wc).epsilon(1e-12));
}

TEST_CASE("CEB pressure is the Gaussian average of the summit law with its jump", "[contact][asperity]") {
  // independent check of the statistical formula: Simpson integration of eta P(z - d) phi over summit heights,
  // split at the critical interference where P jumps
  auto p = worked(AsperityModel::ChangEtsionBogy, IntegralAccuracy::Fast);
  p.material.yield_strength = 1e9;  // w_c ~ 0.33 sigma
  AsperityContact ceb(p);
  const auto& z = p.zones[0];
  const double wc = critical_interference(z.radius, p.material) / z.sigma;
  auto simpson = [](auto f, double a, double b, int n) {
    double h = (b - a) / n, sum = f(a) + f(b);
    for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4 : 2);
    return sum * h / 3;
  };
  for (double s : {-2.0, 0.0, 1.5, 3.0}) {
    auto integrand = [&](double x) {
      return ceb_summit_force((x - s) * z.sigma, z.radius, p.material) * std::exp(-0.5 * x * x) / std::sqrt(2 * pi);
    };
    // the (x - s)^3/2 endpoint makes Simpson converge as n^-2.5: 2e5 panels give ~1e-9 relative
    double direct = z.density * (simpson(integrand, s, s + wc * (1 - 1e-15), 200000) +
                                 simpson(integrand, s + wc * (1 + 1e-15), s + 14, 200000));
    CHECK(ceb.pressure(s * z.sigma) == Approx(direct).epsilon(1e-6));
  }
}

TEST_CASE("friction follows the disk velocity and adds the moment of its arm", "[contact][asperity]") {
  auto p = worked(AsperityModel::GreenwoodWilliamson, IntegralAccuracy::Fast);
  p.material.friction_coefficient = 0.25;
  AsperityContact c(p);
  // uniform clearance on cells symmetric about the moment point (0, 0)
  UniformCells u(8, -4e-6, -4e-6, 8e-6, [](double, double) { return 3 * nm; });
  auto cells = u.cells();
  const double th = 0.6;
  cells.uniform_velocity = {2 * std::cos(th), 2 * std::sin(th)};
  MomentPoint pt{0, 0, 0.3e-3};
  auto r = c.evaluate(cells, pt);
  double f = c.pressure(3 * nm) * 64e-12;
  REQUIRE(r.force == Approx(f).epsilon(1e-12));
  CHECK(r.friction[0] == Approx(0.25 * f * std::cos(th)).epsilon(1e-12));
  CHECK(r.friction[1] == Approx(0.25 * f * std::sin(th)).epsilon(1e-12));
  // r x F with arm (0, 0, -z0) for the friction: M_x = z0 F_fy, M_y = -z0 F_fx; normal moments cancel by symmetry
  CHECK(r.moment[0] == Approx(0.3e-3 * 0.25 * f * std::sin(th)).epsilon(1e-9));
  CHECK(r.moment[1] == Approx(-0.3e-3 * 0.25 * f * std::cos(th)).epsilon(1e-9));
  CHECK(std::abs(r.moment[2]) < 1e-12 * f * 4e-6);
}

TEST_CASE("a disk velocity circling the moment point gives the yaw moment mu p A r", "[contact][asperity]") {
  auto p = worked(AsperityModel::GreenwoodWilliamson, IntegralAccuracy::Fast);
  p.material.friction_coefficient = 0.4;
  AsperityContact c(p);
  UniformCells u(6, -3e-6, -3e-6, 6e-6, [](double, double) { return 2 * nm; });
  std::vector<double> vx, vy;
  double expected = 0;
  for (std::size_t i = 0; i < u.x.size(); ++i) {
    vx.push_back(-u.y[i]);
    vy.push_back(u.x[i]);
    expected += 0.4 * c.pressure(2 * nm) * u.area[i] * std::hypot(u.x[i], u.y[i]);
  }
  auto cells = u.cells();
  cells.velocity_x = vx;
  cells.velocity_y = vy;
  auto r = c.evaluate(cells);
  CHECK(r.moment[2] == Approx(expected).epsilon(1e-12));
  CHECK(std::abs(r.friction[0]) < 1e-12 * r.force);  // tangential pieces cancel around the circle
}

TEST_CASE("contact moments vanish for gaps symmetric about the point", "[contact][asperity]") {
  AsperityContact c(worked(AsperityModel::ChangEtsionBogy, IntegralAccuracy::Fast));
  const double x0 = 1e-4, y0 = -2e-5;
  UniformCells u(10, x0 - 5e-6, y0 - 5e-6, 10e-6, [&](double x, double y) {
    double dx = (x - x0) / 1e-6, dy = (y - y0) / 1e-6;
    return (1.0 + 0.08 * dx * dx + 0.03 * dy * dy + 0.02 * dx * dy) * nm;  // point-symmetric about (x0, y0)
  });
  auto r = c.evaluate(u.cells(), {x0, y0, 0});
  REQUIRE(r.force > 0);
  // a relative 1e-9 of force times half-width allows for rounding in the sum
  CHECK(std::abs(r.moment[0]) < 1e-9 * r.force * 5e-6);
  CHECK(std::abs(r.moment[1]) < 1e-9 * r.force * 5e-6);
}

TEST_CASE("radial zones apply their own roughness and cells outside every zone carry no contact",
          "[contact][asperity]") {
  auto p = worked(AsperityModel::GreenwoodWilliamson, IntegralAccuracy::Fast);
  RoughnessZone inner{2 * nm, 2e11, 1e-6, 10e-3, 20e-3};
  RoughnessZone outer{3 * nm, 1e11, 2e-6, 20e-3, 30e-3};
  p.zones = {inner, outer};
  AsperityContact c(p);
  UniformCells u(3, 0, 0, 3e-6, [](double, double) { return 4 * nm; });
  u.radius = {15e-3, 25e-3, 35e-3, 15e-3, 25e-3, 35e-3, 15e-3, 25e-3, 35e-3};
  auto r = c.evaluate(u.cells());
  // independent GW formula (4/3) eta E sigma sqrt(R sigma) F3/2(h / sigma) for each zone
  auto gw = [](const RoughnessZone& z) {
    return 4.0 / 3 * z.density * 100e9 * z.sigma * std::sqrt(z.radius * z.sigma) * asperity_integral(1.5, 4 * nm / z.sigma);
  };
  CHECK(r.pressure[0] == Approx(gw(inner)).epsilon(1e-6));
  CHECK(r.pressure[1] == Approx(gw(outer)).epsilon(1e-6));
  CHECK(r.pressure[2] == 0.0);
  CHECK(r.active_cells == 6);
  double area_expected = 3 * 1e-12 * pi * (inner.density * inner.radius * inner.sigma * asperity_f1(2.0) +
                                            outer.density * outer.radius * outer.sigma * asperity_f1(4.0 / 3));
  CHECK(r.real_area == Approx(area_expected).epsilon(1e-6));
}

TEST_CASE("glide height switches a zone on only below it as the dynamic simulators do", "[contact][asperity]") {
  auto p = worked(AsperityModel::GreenwoodWilliamson, IntegralAccuracy::Fast);
  p.zones[0].glide_height = 5 * nm;
  p.gating = GlideGating::Slider;
  AsperityContact slider(p);
  p.gating = GlideGating::Cell;
  AsperityContact cell(p);
  p.gating = GlideGating::None;
  AsperityContact none(p);
  auto field = [](double hmin) {
    // columns at hmin, hmin + 1, + 2, + 3 nm
    return UniformCells(4, 0, 0, 4e-6, [hmin](double x, double) { return hmin + (x - 0.5e-6) * 1e-3; });
  };
  auto above = field(5.2 * nm), below = field(4.8 * nm);
  auto ra = slider.evaluate(above.cells());
  CHECK(ra.force == 0.0);
  CHECK(ra.status == ContactStatus::Gated);
  // below the glide height every cell contributes, including those above it
  auto rb = slider.evaluate(below.cells());
  CHECK(rb.status == ContactStatus::Contact);
  CHECK(rb.force == Approx(none.evaluate(below.cells()).force).epsilon(1e-14));
  // per-cell gating keeps only the cells below the glide height: the first column (4 cells at 4.8 nm)
  auto rc = cell.evaluate(below.cells());
  CHECK(rc.active_cells == 4);
  CHECK(rc.force == Approx(4 * 1e-12 * none.pressure(4.8 * nm)).epsilon(1e-12));
}
