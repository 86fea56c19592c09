// The disk surface under the slider: motion of features with the disk, radius bands, track profiles, and the
// grid evaluation against the pointwise one.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "hdi/disk/disk_surface.hpp"

using namespace hdi::disk;
using hdi::units::nm;
using hdi::units::um;
using std::numbers::pi;

namespace {
constexpr double r0 = 20e-3;                    // gravity centre radius [m]
const double omega = 7200 * hdi::units::rpm;    // [rad/s]
SliderPose pose_at(double t, double skew = 0.0) {
  SliderPose p;
  p.time = t, p.radius = r0, p.skew = skew, p.disk_angle = omega * t;
  p.centre_x = 0.6e-3, p.centre_y = 0.35e-3;
  return p;
}
}  // namespace

TEST_CASE("An asperity placed ahead of the slider arrives after distance over speed", "[disk][surface]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  AsperityParams a;
  a.shape = FeatureShape::Sinusoidal, a.height = 10 * nm, a.size_x = 20 * um, a.size_y = 0;
  a.x = 0.5e-3;
  p.asperities = {a};
  DiskSurface disk(p);
  const double t_arrive = a.x / (omega * r0);
  const double dt5 = 5 * um / (omega * r0);  // time to travel 5 um: a quarter of the footprint
  for (double skew : {0.0, 0.2}) {
    auto q = pose_at(0, skew);
    // The gravity centre sees the crest at t = distance / speed and half of it 5 um either side;
    // 1e-9 relative: the arc length is a difference of angles ~1e-2 rad, rounding ~1e-14 rad.
    q = pose_at(t_arrive, skew);
    CHECK(disk.height(q, q.centre_x, q.centre_y) == Approx(10 * nm).epsilon(1e-9));
    q = pose_at(t_arrive - dt5, skew);
    CHECK(disk.height(q, q.centre_x, q.centre_y) == Approx(5 * nm).epsilon(1e-9));
    q = pose_at(t_arrive + dt5, skew);
    CHECK(disk.height(q, q.centre_x, q.centre_y) == Approx(5 * nm).epsilon(1e-9));
    q = pose_at(0, skew);
    CHECK(disk.height(q, q.centre_x, q.centre_y) == 0.0);
  }
  // A point 0.4 mm behind the gravity centre on the slider axis (zero skew) lies at the disk angle
  // atan(0.4 mm / r0) further on: the crest reaches it that much later.
  const double t_trail = (a.x / r0 + std::atan(0.4e-3 / r0)) / omega;
  auto q = pose_at(t_trail);
  CHECK(disk.height(q, q.centre_x + 0.4e-3, q.centre_y) == Approx(10 * nm).epsilon(1e-9));
}

TEST_CASE("A varying disk speed delays the asperity by the integral of the speed", "[disk][surface]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  AsperityParams a;
  a.shape = FeatureShape::Rectangular, a.height = 7 * nm, a.size_x = 2 * um, a.size_y = 2 * um;
  a.x = 0.3e-3;
  p.asperities = {a};
  DiskSurface disk(p);
  // speed ramps from 0 at t = 0 to omega at t1: angle = omega t^2 / (2 t1); arrival at angle = x / r0
  const double t1 = 2e-3;
  DiskSpeed speed({0.0, {0.0, t1}, {0.0, omega}});
  const double t_arrive = std::sqrt(2 * t1 * a.x / (r0 * omega));
  REQUIRE(t_arrive < t1);
  SliderPose q = pose_at(t_arrive);
  q.disk_angle = speed.angle(t_arrive);
  CHECK(disk.height(q, q.centre_x, q.centre_y) == Approx(7 * nm).epsilon(1e-12));
  // 2 um of travel later (speed there omega t/t1) the 2 um box has passed
  q.disk_angle = speed.angle(t_arrive + 1.5 * um / (r0 * omega * t_arrive / t1));
  CHECK(disk.height(q, q.centre_x, q.centre_y) == 0.0);
}

TEST_CASE("A zone profile under the slider follows the local disk radius", "[disk][surface][zone]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  p.zones = {ZoneParams{19.5e-3, 0.0, 20e-3, 30 * nm, 20.5e-3, 0.0}};
  DiskSurface disk(p);
  const double s = 0.15;
  auto q = pose_at(1e-4, s);
  // point at slider offset (dx, dy): disk centre at -r0 (-sin s, cos s) from the gravity centre
  const double dx = 0.3e-3, dy = 0.2e-3;
  // P - C = (dx, dy) + r0 (-sin s, cos s) in the slider frame
  const double radius = std::hypot(dx - r0 * std::sin(s), dy + r0 * std::cos(s));
  const double u = radius - 20e-3;  // parabola with vertex 30 nm at 20 mm and zeros at 19.5 / 20.5 mm
  CHECK(disk.height(q, q.centre_x + dx, q.centre_y + dy) == Approx(30 * nm * (1 - u * u / (0.5e-3 * 0.5e-3))).epsilon(1e-9));
}

TEST_CASE("Waviness exists only between its start and end radius", "[disk][surface][wave]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  WavinessParams w;
  w.shape = FeatureShape::Sinusoidal, w.amplitude = 3 * nm, w.wavelength_y = 50 * um;  // concentric rings
  w.start_radius = 19.9e-3, w.end_radius = 20.1e-3;
  p.waves = {w};
  DiskSurface disk(p);
  auto q = pose_at(3e-4);
  // rings: cos(2 pi (radius - r0) / 50 um) with the radius exact on the zero-skew axis through the centre
  CHECK(disk.height(q, q.centre_x, q.centre_y + 12.5 * um) == Approx(0.0).epsilon(0).margin(1e-9 * nm));  // cos(pi/2) with a radius rounded to 1e-18 m
  CHECK(disk.height(q, q.centre_x, q.centre_y + 25 * um) == Approx(-3 * nm).epsilon(1e-9));
  CHECK(disk.height(q, q.centre_x, q.centre_y + 50 * um) == Approx(3 * nm).epsilon(1e-9));
  CHECK(disk.height(q, q.centre_x, q.centre_y + 0.15e-3) == 0.0);  // radius 20.15 mm: outside the band
  CHECK(disk.height(q, q.centre_x, q.centre_y - 0.15e-3) == 0.0);
}

TEST_CASE("A circumferential wave passes the slider at the disk surface speed", "[disk][surface][wave]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  WavinessParams w;
  w.shape = FeatureShape::Sinusoidal, w.amplitude = 2 * nm, w.wavelength_x = 300 * um;
  w.start_radius = 10e-3, w.end_radius = 30e-3;
  p.waves = {w};
  DiskSurface disk(p);
  for (double t : {0.0, 1e-5, 3.3e-5, 1e-3}) {
    auto q = pose_at(t, 0.1);
    // along-track coordinate of the gravity centre is -r0 omega t
    CHECK(disk.height(q, q.centre_x, q.centre_y) ==
          Approx(2 * nm * std::cos(2 * pi * r0 * omega * t / 300e-6)).epsilon(0).margin(1e-9 * nm));  // phase ~1e3 rad
  }
}

TEST_CASE("The 1-D track profile under the gravity centre starts at dinit and moves with the disk",
          "[disk][surface][track]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  // heights linear in position: linear interpolation is exact, h = 1e-5 * position
  p.track_profile = TrackProfile::along_track({0.1e-3, 2e-3, 10e-3}, {1e-9, 2e-8, 1e-7});
  p.track_profile_offset = 0.5e-3;
  DiskSurface disk(p);
  for (double t : {0.0, 1e-5, 2e-5}) {
    auto q = pose_at(t);
    const double pos = 0.1e-3 + 0.5e-3 + r0 * omega * t;
    CHECK(disk.height(q, q.centre_x, q.centre_y) == Approx(1e-5 * pos).epsilon(1e-9));
    // a point 0.4 mm toward the trailing edge sees the profile position r0 atan(0.4 mm / r0) earlier
    const double back = pos - r0 * std::atan(0.4e-3 / r0);
    CHECK(disk.height(q, q.centre_x + 0.4e-3, q.centre_y) == Approx(1e-5 * back).epsilon(1e-9));
  }
  // beyond the last point the last height holds
  auto q = pose_at(1.0);
  CHECK(disk.height(q, q.centre_x, q.centre_y) == Approx(1e-7).epsilon(1e-12));
}

TEST_CASE("The 2-D track profile interpolates in track position and disk radius", "[disk][surface][track]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  hdi::core::Field2D h(3, 2);
  const std::vector<double> xs{0.0, 1e-3, 3e-3}, ys{19e-3, 21e-3};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 2; ++j) h(i, j) = 1e-5 * xs[i] + 2e-6 * (ys[j] - 19e-3);  // bilinear: exact
  p.track_profile = TrackProfile::two_dimensional(hdi::core::Grid1D(xs), hdi::core::Grid1D(ys), h);
  p.track_profile_offset = 1e-3;
  DiskSurface disk(p);
  auto q = pose_at(2e-6);
  const double pos = 1e-3 + r0 * omega * 2e-6, dy = 0.3e-3;
  CHECK(disk.height(q, q.centre_x, q.centre_y + dy) ==
        Approx(1e-5 * pos + 2e-6 * (r0 + dy - 19e-3)).epsilon(1e-9));
}

TEST_CASE("Flutter lifts the whole disk surface uniformly", "[disk][surface][flutter]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  p.flutter = {true, 0.0, 1.0, 1000.0, 5 * nm};
  DiskSurface disk(p);
  auto q = pose_at(0.25e-3);
  CHECK(disk.height(q, 0.0, 0.0) == Approx(5 * nm).epsilon(1e-12));
  CHECK(disk.height(q, 1e-3, 0.7e-3) == Approx(5 * nm).epsilon(1e-12));
}

TEST_CASE("Grid evaluation of a full disk case equals the pointwise evaluation", "[disk][surface][grid]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  for (int k = 0; k < 5; ++k) {
    WavinessParams w;
    w.shape = static_cast<FeatureShape>(k);
    w.amplitude = (1 + k) * nm, w.angle = 0.3 * k;
    w.wavelength_x = (120 + 10 * k) * um, w.wavelength_y = k % 2 ? 0.0 : 90 * um;
    w.pulse_x = 30 * um, w.pulse_y = k == 3 ? 0.0 : 40 * um;
    w.start_radius = 19.8e-3, w.end_radius = 20.3e-3;
    if (w.shape == FeatureShape::Profile) w.profile = {{0.0, 20 * um}, {2 * nm, 0.0}};
    p.waves.push_back(w);
  }
  for (int k = 0; k < 12; ++k) {
    AsperityParams a;
    a.shape = static_cast<FeatureShape>(k % 5);
    a.height = 5 * nm, a.angle = 0.2 * k;
    a.x = -0.4e-3 + 0.1e-3 * k, a.y = -0.3e-3 + 0.05e-3 * k;
    a.size_x = 60 * um, a.size_y = k == 7 ? 0.0 : 30 * um;
    if (a.shape == FeatureShape::Profile) a.profile = {{0.0, 40 * um}, {6 * nm, 0.0}};
    p.asperities.push_back(a);
  }
  p.zones = {ZoneParams{19.6e-3, 1 * nm, 20e-3, 4 * nm, 20.4e-3, 0.0}};
  p.track_profile = TrackProfile::along_track({0.0, 1e-3, 50e-3}, {0.0, 1 * nm, -1 * nm});
  p.flutter = {true, 0.0, 1.0, 2000.0, 1 * nm};
  DiskSurface disk(p);
  hdi::core::Grid2D grid{hdi::core::make_uniform_grid(0, 1.25e-3, 65), hdi::core::make_uniform_grid(0, 1e-3, 49)};
  for (double t : {0.0, 2.1e-5, 7.7e-4}) {
    auto q = pose_at(t, -0.12);
    q.polar_angle = 0.01;
    auto f = disk.snapshot(q, grid);
    double worst = 0, peak = 0;
    for (std::size_t j = 0; j < grid.ny(); ++j)
      for (std::size_t i = 0; i < grid.nx(); ++i) {
        const double ref = disk.height(q, grid.x[i], grid.y[j]);
        worst = std::max(worst, std::abs(f(i, j) - ref));
        peak = std::max(peak, std::abs(ref));
      }
    CHECK(peak > 5 * nm);     // the case has features under the slider
    CHECK(worst < 1e-6 * nm);  // fast sin/atan paths agree with the library functions far below a nanometre
  }
}

TEST_CASE("Slider topography places waves and asperities in the slider frame", "[disk][surface][slider]") {
  SliderTopographyParams p;
  AsperityParams a;
  a.shape = FeatureShape::Rectangular, a.height = 4 * nm, a.x = 0.5e-3, a.y = 0.3e-3, a.size_x = 20 * um,
  a.size_y = 10 * um;
  WavinessParams w;
  w.shape = FeatureShape::Sinusoidal, w.amplitude = 1 * nm, w.wavelength_x = 100 * um;
  p.asperities = {a};
  p.waves = {w};
  SliderTopography s(p);
  CHECK(s.height(0.505e-3, 0.303e-3) == Approx(4 * nm + 1 * nm * std::cos(2 * pi * 5.05)).epsilon(1e-9));
  CHECK(s.height(0.525e-3, 0.3e-3) == Approx(1 * nm * std::cos(2 * pi * 5.25)).epsilon(0).margin(1e-9 * nm));
  p.asperities[0].shape = FeatureShape::Profile;
  CHECK_THROWS_AS(SliderTopography(p), hdi::ConfigError);
}

TEST_CASE("Disk surface parameters refuse bad features by name", "[disk][surface][validate]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  AsperityParams a;
  a.size_x = 1 * um, a.size_y = -2 * um;
  p.asperities = {AsperityParams{}, a};
  try {
    DiskSurface d(p);
    FAIL("no ConfigError");
  } catch (const hdi::ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Contains("disk asperity 2") && Catch::Contains("size_y"));
  }
  p.asperities.clear();
  p.reference_radius = 0;
  CHECK_THROWS_AS(DiskSurface(p), hdi::ConfigError);
}

TEST_CASE("Disk snapshots are due once at their times", "[disk][surface][snapshot]") {
  DiskSurfaceParams p;
  p.reference_radius = r0;
  p.snapshot_times = {0.08e-3, 0.11e-3, 0.3e-3};
  DiskSurface disk(p);
  CHECK(disk.snapshots_due(0.0, 0.05e-3).empty());
  CHECK(disk.snapshots_due(0.05e-3, 0.11e-3) == std::vector<std::size_t>{0, 1});
  CHECK(disk.snapshots_due(0.11e-3, 0.2e-3).empty());
  CHECK(disk.snapshots_due(0.2e-3, 0.3e-3) == std::vector<std::size_t>{2});
}
