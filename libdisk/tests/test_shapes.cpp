// Asperity, waviness, zone and flutter shapes against hand-computed heights.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "hdi/disk/topography.hpp"

using namespace hdi::disk;
using hdi::units::nm;
using hdi::units::um;
using std::numbers::pi;

namespace {
AsperityParams asperity(FeatureShape shape, double height, double sx, double sy, double angle = 0.0) {
  AsperityParams a;
  a.shape = shape, a.height = height, a.size_x = sx, a.size_y = sy, a.angle = angle;
  return a;
}
// Heights are products of a few double operations: 1e-12 relative covers rounding.
const double rel = 1e-12;
}  // namespace

TEST_CASE("Rectangular asperity is flat inside its footprint and zero outside", "[disk][shape]") {
  auto a = asperity(FeatureShape::Rectangular, 10 * nm, 50 * um, 20 * um);
  CHECK(a.local_height(0, 0) == Approx(10 * nm).epsilon(rel));
  CHECK(a.local_height(24.9 * um, -9.9 * um) == Approx(10 * nm).epsilon(rel));
  CHECK(a.local_height(25.1 * um, 0) == 0.0);
  CHECK(a.local_height(0, 10.1 * um) == 0.0);
}

TEST_CASE("Rotated rectangular asperity follows its own axes", "[disk][shape]") {
  const double ang = 30 * hdi::units::deg;
  auto a = asperity(FeatureShape::Rectangular, 5 * nm, 100 * um, 10 * um, ang);
  // 40 um along the rotated x axis is inside the 100 um long footprint
  CHECK(a.local_height(40 * um * std::cos(ang), 40 * um * std::sin(ang)) == Approx(5 * nm).epsilon(rel));
  // 40 um along the unrotated axis is 20 um off the rotated axis: outside the 10 um width
  CHECK(a.local_height(40 * um, 0) == 0.0);
  // across the rotated axis by 4 um (inside) and 6 um (outside)
  CHECK(a.local_height(-4 * um * std::sin(ang), 4 * um * std::cos(ang)) == Approx(5 * nm).epsilon(rel));
  CHECK(a.local_height(-6 * um * std::sin(ang), 6 * um * std::cos(ang)) == 0.0);
}

TEST_CASE("Sinusoidal asperity is a raised cosine over its footprint", "[disk][shape]") {
  const double A = 8 * nm, sx = 40 * um, sy = 24 * um;
  auto a = asperity(FeatureShape::Sinusoidal, A, sx, sy);
  CHECK(a.local_height(0, 0) == Approx(A).epsilon(rel));
  CHECK(a.local_height(sx / 4, 0) == Approx(A / 2).epsilon(rel));          // (1 + cos(pi/2)) / 2
  CHECK(a.local_height(sx / 4, sy / 4) == Approx(A / 4).epsilon(rel));     // product of two halves
  CHECK(a.local_height(-sx / 6, 0) == Approx(0.75 * A).epsilon(rel));      // (1 + cos(pi/3)) / 2
  CHECK(a.local_height(sx / 2 * 1.001, 0) == 0.0);
  // infinite radial size: a ridge
  auto ridge = asperity(FeatureShape::Sinusoidal, A, sx, 0);
  CHECK(ridge.local_height(sx / 4, 1.0) == Approx(A / 2).epsilon(rel));
}

TEST_CASE("Ellipsoidal asperity is a half ellipsoid and rotates with its angle", "[disk][shape]") {
  const double A = 6 * nm, sx = 40 * um, sy = 20 * um;
  auto a = asperity(FeatureShape::Ellipsoidal, A, sx, sy);
  CHECK(a.local_height(sx / 4, 0) == Approx(A * std::sqrt(0.75)).epsilon(rel));
  CHECK(a.local_height(sx / 4, sy / 4) == Approx(A * std::sqrt(0.5)).epsilon(rel));
  CHECK(a.local_height(0, sy / 2 * 1.01) == 0.0);
  auto turned = asperity(FeatureShape::Ellipsoidal, A, sx, sy, pi / 2);
  // turned by 90 deg its long axis lies along `across`
  CHECK(turned.local_height(0, sx / 4) == Approx(A * std::sqrt(0.75)).epsilon(rel));
  CHECK(turned.local_height(sy / 2 * 1.01, 0) == 0.0);
}

TEST_CASE("Cylindrical asperity is flat over an elliptical footprint", "[disk][shape]") {
  const double A = 3 * nm, sx = 50 * um, sy = 30 * um;
  auto cyl = asperity(FeatureShape::Cylindrical, A, sx, sy);
  auto box = asperity(FeatureShape::Rectangular, A, sx, sy);
  CHECK(cyl.local_height(0.3 * sx, 0.3 * sy) == Approx(A).epsilon(rel));  // (0.6^2 + 0.6^2 = 0.72) inside
  // (0.72^2 + 0.72^2 = 1.04) outside the ellipse but inside the box
  CHECK(cyl.local_height(0.36 * sx, 0.36 * sy) == 0.0);
  CHECK(box.local_height(0.36 * sx, 0.36 * sy) == Approx(A).epsilon(rel));
}

TEST_CASE("Profile asperity interpolates its radial cross section", "[disk][shape]") {
  AsperityParams a;
  a.shape = FeatureShape::Profile;
  a.profile = {{0.0, 1 * um}, {0.5 * um, 0.0}};  // the manual's cone: radius 1 um, height 0.5 um
  a.angle = 0.7;                                 // axisymmetric: the angle changes nothing
  CHECK(a.local_height(0.25 * um, 0) == Approx(0.375 * um).epsilon(rel));
  CHECK(a.local_height(0.3 * um, -0.4 * um) == Approx(0.25 * um).epsilon(rel));  // radius 0.5 um
  CHECK(a.local_height(0.8 * um, 0.8 * um) == 0.0);
  CHECK(a.reach() == Approx(1 * um));
}

TEST_CASE("Sinusoidal waviness is a cosine of the rotated coordinates", "[disk][shape][wave]") {
  WavinessParams w;
  w.shape = FeatureShape::Sinusoidal;
  w.amplitude = 2 * nm;
  w.wavelength_x = 400 * um;
  CHECK(w.local_height(50 * um, 123 * um) == Approx(2 * nm * std::cos(pi / 4)).epsilon(rel));
  w.angle = pi / 4;
  w.wavelength_y = 100 * um;
  const double d = 60 * um;  // a point along `along`: xi = d cos45, eta = -d sin45
  const double expect = 2 * nm * std::cos(2 * pi * d * std::cos(pi / 4) / 400e-6) *
                        std::cos(2 * pi * (-d * std::sin(pi / 4)) / 100e-6);
  CHECK(w.local_height(d, 0) == Approx(expect).epsilon(rel));
}

TEST_CASE("Rectangular pulse waviness repeats with its wavelength", "[disk][shape][wave]") {
  WavinessParams w;
  w.shape = FeatureShape::Rectangular;
  w.amplitude = 4 * nm;
  w.wavelength_x = 100 * um;
  w.pulse_x = 20 * um;
  CHECK(w.local_height(205 * um, 7.0) == Approx(4 * nm).epsilon(rel));  // 5 um from the pulse centre at 200 um
  CHECK(w.local_height(215 * um, 0) == 0.0);
  CHECK(w.local_height(-195 * um, 0) == Approx(4 * nm).epsilon(rel));
  CHECK(w.local_height(-189 * um, 0) == 0.0);
}

TEST_CASE("Two dimensional ellipsoidal pulse waviness is a lattice of bumps", "[disk][shape][wave]") {
  WavinessParams w;
  w.shape = FeatureShape::Ellipsoidal;
  w.amplitude = 1 * nm;
  w.wavelength_x = w.wavelength_y = 100 * um;
  w.pulse_x = w.pulse_y = 40 * um;
  // offsets (10, 5) um from the lattice point (300, -100) um: q = (0.5, 0.25)
  CHECK(w.local_height(310 * um, -95 * um) == Approx(1 * nm * std::sqrt(1 - 0.25 - 0.0625)).epsilon(rel));
  CHECK(w.local_height(350 * um, 0) == 0.0);
  w.angle = pi / 2;  // a 90 deg turn maps the lattice onto itself with x and y swapped
  CHECK(w.local_height(-95 * um, 310 * um) == Approx(1 * nm * std::sqrt(1 - 0.25 - 0.0625)).epsilon(rel));
}

TEST_CASE("Profile waviness repeats the radial cross section", "[disk][shape][wave]") {
  WavinessParams w;
  w.shape = FeatureShape::Profile;
  w.wavelength_x = 10 * um;
  w.profile = {{0.0, 2 * um}, {1 * nm, 0.0}};
  CHECK(w.local_height(30.5 * um, 0) == Approx(0.75 * nm).epsilon(rel));  // 0.5 um from the cone at 30 um
  CHECK(w.local_height(35 * um, 0) == 0.0);
}

TEST_CASE("Zone parabola passes through its three points", "[disk][shape][zone]") {
  ZoneParams z{10e-3, 0.0, 11e-3, 20 * nm, 12e-3, 10 * nm};
  CHECK(z.height(10e-3) == Approx(0.0).margin(1e-20));
  CHECK(z.height(11e-3) == Approx(20 * nm).epsilon(1e-10));  // 1e-10: cancellation of radii ~1e-2 m squared
  CHECK(z.height(12e-3) == Approx(10 * nm).epsilon(1e-10));
  // Lagrange weights at 10.5 mm: 0.375, 0.75, -0.125
  CHECK(z.height(10.5e-3) == Approx(0.75 * 20 * nm - 0.125 * 10 * nm).epsilon(1e-10));
  CHECK(z.height(9.9e-3) == 0.0);
  CHECK(z.height(12.1e-3) == 0.0);
}

TEST_CASE("Flutter is a sinusoid between its start and end time", "[disk][shape][flutter]") {
  FlutterParams f{true, 1e-3, 2e-3, 10e3, 10 * nm};
  CHECK(f.height(0.5e-3) == 0.0);
  CHECK(f.height(1e-3 + 0.25e-4) == Approx(10 * nm).epsilon(1e-12));  // a quarter period after the start
  CHECK(f.height(1e-3 + 0.75e-4) == Approx(-10 * nm).epsilon(1e-12));
  CHECK(f.height(2.1e-3) == 0.0);
  f.enabled = false;
  CHECK(f.height(1e-3 + 0.25e-4) == 0.0);
}

TEST_CASE("Feature parameters name every bad field", "[disk][shape][validate]") {
  auto a = asperity(FeatureShape::Rectangular, 1 * nm, -1 * um, 1 * um);
  auto p = a.validate("disk asperity 2");
  REQUIRE(p.size() == 1);
  CHECK_THAT(p[0], Catch::Contains("disk asperity 2") && Catch::Contains("size_x"));
  AsperityParams prof;
  prof.shape = FeatureShape::Profile;
  prof.profile = {{0.0}, {1 * nm}};
  CHECK_THAT(prof.validate("a")[0], Catch::Contains("at least 2"));
  WavinessParams w;
  w.shape = FeatureShape::Rectangular;
  w.wavelength_x = 10 * um, w.pulse_x = 20 * um, w.start_radius = 20e-3, w.end_radius = 10e-3;
  auto q = w.validate("disk wave 1", true);
  CHECK(q.size() == 2);
  ZoneParams z{11e-3, 0, 10e-3, 0, 12e-3, 0};
  CHECK_THAT(z.validate("disk zone 1")[0], Catch::Contains("r1 < r2 < r3"));
  CHECK_THROWS_AS(feature_shape_from_code(5, "iatype"), hdi::ConfigError);
  CHECK(feature_shape_from_code(4, "iatype") == FeatureShape::Profile);
}
