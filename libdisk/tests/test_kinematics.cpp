// Disk speed, actuator geometry, seek integrals, slider velocity and acceleration, track.dat records.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <sstream>

#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "hdi/disk/actuator.hpp"

using namespace hdi::disk;
using hdi::units::deg;
using hdi::units::rpm;

namespace {
ActuatorParams inline_actuator() {
  ActuatorParams p;
  p.inline_actuator = true;
  p.arm_length = 38e-3;
  p.reference_radius = 23e-3;
  p.reference_skew = -9.1 * deg;
  p.inner_radius = 10e-3, p.outer_radius = 30e-3;
  return p;
}
}  // namespace

TEST_CASE("Disk rpm interpolates linearly between points and holds after the last one", "[disk][kinematics][rpm]") {
  DiskSpeed s({0.0, {0.0, 1e-3, 3e-3}, {0.0, 3600 * rpm, 7200 * rpm}});
  CHECK(s.rpm(-1.0) == Approx(0.0).margin(1e-12));
  CHECK(s.rpm(0.5e-3) == Approx(1800).epsilon(1e-12));
  CHECK(s.rpm(2e-3) == Approx(5400).epsilon(1e-12));
  CHECK(s.rpm(3e-3) == Approx(7200).epsilon(1e-12));
  CHECK(s.rpm(5e-3) == Approx(7200).epsilon(1e-12));
  // angle to 4 ms: triangle + trapezoid + rectangle of the speed curve
  const double expect = 0.5 * 1e-3 * 3600 * rpm + 0.5 * (3600 + 7200) * rpm * 2e-3 + 7200 * rpm * 1e-3;
  CHECK(s.angle(4e-3) == Approx(expect).epsilon(1e-12));
  CHECK(s.angle(0.5e-3) == Approx(0.5 * 0.5e-3 * 1800 * rpm).epsilon(1e-12));
  DiskSpeed c({5400 * rpm, {}, {}});
  CHECK(c.angle(2e-3) == Approx(5400 * rpm * 2e-3).epsilon(1e-14));
  CHECK_THROWS_AS(DiskSpeed({0.0, {0.0, 0.0}, {1.0, 2.0}}), hdi::ConfigError);
  CHECK_THROWS_AS(DiskSpeed({0.0, {0.0, 1.0}, {1.0, -2.0}}), hdi::ConfigError);
}

TEST_CASE("Skew and radius from the actuator geometry satisfy the law of cosines", "[disk][kinematics][actuator]") {
  auto p = inline_actuator();
  const double L = p.arm_length, R0 = p.reference_radius, s0 = p.reference_skew;
  // pivot - disk centre distance from the reference triangle (slider axis along the arm)
  const double D2 = R0 * R0 + L * L + 2 * R0 * L * std::sin(s0);
  const double D = std::sqrt(D2);
  const double gamma0 = std::acos((D2 + L * L - R0 * R0) / (2 * D * L));  // angle at the pivot
  for (double dact : {-0.15, -0.05, 0.0, 0.07, 0.2}) {
    p.initial_angle = dact;
    p.inner_radius = 1e-3, p.outer_radius = 60e-3;
    Actuator act(p);
    auto s = act.state(0.0);
    const double r = s.radius;
    // the pivot angle changes by the arm angle; + dact (toward the ID) shortens the radius
    const double gamma = std::acos((D2 + L * L - r * r) / (2 * D * L));
    CHECK(std::abs(gamma - gamma0) == Approx(std::abs(dact)).epsilon(0).margin(1e-9));  // acos near 0.5 rad: 1e-9
    if (dact > 0) CHECK(r < R0);
    if (dact < 0) CHECK(r > R0);
    CHECK(std::sin(s.skew) == Approx((D2 - r * r - L * L) / (2 * r * L)).epsilon(0).margin(1e-12));
    CHECK(s.polar_angle == Approx(0.0).margin(1e-15));  // measured from the position at t = 0
  }
}

TEST_CASE("Seek kinematics match the analytic integrals of a trapezoidal acceleration", "[disk][kinematics][seek]") {
  auto p = inline_actuator();
  const double A = 2000.0, t1 = 1e-3, t2 = 2e-3, t3 = 3.5e-3, v0 = 0.1, d0 = 0.01;
  p.initial_angle = d0, p.initial_velocity = v0;
  p.seek_times = {0.0, t1, t2, t3};
  p.seek_accelerations = {0.0, A, A, 0.0};
  Actuator act(p);
  auto expect = [&](double t, double& a, double& w, double& th) {
    const double w1 = A * t1 / 2, th1 = A * t1 * t1 / 6;
    const double w2 = w1 + A * (t2 - t1), th2 = th1 + w1 * (t2 - t1) + A * (t2 - t1) * (t2 - t1) / 2;
    const double T3 = t3 - t2;
    const double w3 = w2 + A * T3 / 2, th3 = th2 + w2 * T3 + A * T3 * T3 / 3;
    if (t <= t1) {
      a = A * t / t1, w = A * t * t / (2 * t1), th = A * t * t * t / (6 * t1);
    } else if (t <= t2) {
      const double u = t - t1;
      a = A, w = w1 + A * u, th = th1 + w1 * u + A * u * u / 2;
    } else if (t <= t3) {
      const double u = t - t2;
      a = A * (1 - u / T3), w = w2 + A * u - A * u * u / (2 * T3), th = th2 + w2 * u + A * u * u / 2 - A * u * u * u / (6 * T3);
    } else {
      a = 0, w = w3, th = th3 + w3 * (t - t3);
    }
    w += v0, th += d0 + v0 * t;
  };
  for (double t : {0.0, 0.4e-3, 1e-3, 1.7e-3, 2.6e-3, 3.5e-3, 5e-3}) {
    double a, w, th;
    expect(t, a, w, th);
    auto s = act.state(t);
    CHECK(s.angular_acceleration == Approx(a).epsilon(0).margin(1e-9));  // rad/s^2 values ~1e3: rounding ~1e-13
    CHECK(s.angular_velocity == Approx(w).epsilon(1e-12).margin(1e-15));
    CHECK(s.angle == Approx(th).epsilon(1e-12));
  }
  // radial velocity and acceleration are the time derivatives of the radius (central differences, O(h^2) ~ 1e-8)
  for (double t : {0.7e-3, 2.9e-3}) {
    const double h = 1e-6;
    const double rm = act.state(t - h).radius, r = act.state(t).radius, rp = act.state(t + h).radius;
    auto s = act.state(t);
    CHECK(s.radial_velocity == Approx((rp - rm) / (2 * h)).epsilon(1e-6));
    CHECK(s.radial_acceleration == Approx((rp - 2 * r + rm) / (h * h)).epsilon(1e-3));  // FD noise ~1e-16/h^2 m
  }
}

TEST_CASE("Slider acceleration during a seek has its tangential and centripetal parts", "[disk][kinematics][seek]") {
  auto p = inline_actuator();
  p.initial_velocity = 3.0;
  p.seek_times = {0.0, 1e-3};
  p.seek_accelerations = {500.0, 500.0};
  Actuator act(p);
  auto s = act.state(0.5e-3);
  const double L = p.arm_length, w = 3.0 + 500.0 * 0.5e-3;
  auto a = act.point_acceleration(s, 0.0, 0.0);
  CHECK(a.x == Approx(-L * w * w).epsilon(1e-12));  // toward the pivot
  CHECK(a.y == Approx(-L * 500.0).epsilon(1e-12));  // + toward the ID is -y
  auto v = act.point_velocity(s, 0.0, 0.0);
  CHECK(v.x == Approx(0.0).margin(1e-15));
  CHECK(v.y == Approx(-L * w).epsilon(1e-12));
  // a suspension point 10 mm nearer the pivot: both parts scale with its distance from the pivot
  auto b = act.point_acceleration(s, -10e-3, 0.0);
  CHECK(b.x == Approx(-(L - 10e-3) * w * w).epsilon(1e-12));
  CHECK(b.y == Approx(-(L - 10e-3) * 500.0).epsilon(1e-12));
}

TEST_CASE("Disk velocity at a slider point is the rigid rotation about the disk centre", "[disk][kinematics][velocity]") {
  SliderPose pose;
  pose.radius = 23e-3, pose.skew = 0.2, pose.centre_x = 0.6e-3, pose.centre_y = 0.4e-3;
  const double w = 5400 * rpm;
  // at the gravity centre: speed w r along (cos s, sin s); positive skew = flow from inner to outer rail (+y)
  auto v0 = disk_velocity(pose, w, nullptr, nullptr, pose.centre_x, pose.centre_y);
  CHECK(v0.x == Approx(w * 23e-3 * std::cos(0.2)).epsilon(1e-14));
  CHECK(v0.y == Approx(w * 23e-3 * std::sin(0.2)).epsilon(1e-14));
  // disk centre in the slider frame: the gravity centre minus r times the outward radial (-sin s, cos s)
  const double cx = pose.centre_x + 23e-3 * std::sin(0.2), cy = pose.centre_y - 23e-3 * std::cos(0.2);
  for (auto [x, y] : {std::pair{0.0, 0.0}, std::pair{1.2e-3, 0.0}, std::pair{0.3e-3, 0.9e-3}}) {
    auto v = disk_velocity(pose, w, nullptr, nullptr, x, y);
    const double dx = x - cx, dy = y - cy;
    CHECK(std::hypot(v.x, v.y) == Approx(w * std::hypot(dx, dy)).epsilon(1e-12));  // speed = w * local radius
    CHECK(v.x * dx + v.y * dy == Approx(0.0).margin(1e-12 * w * 23e-3 * 23e-3));   // tangential
  }
  // farther out (+y) the disk is faster; downstream (+x) it turns toward the ID (-y)
  auto vo = disk_velocity(pose, w, nullptr, nullptr, pose.centre_x, pose.centre_y + 1e-3);
  CHECK(std::hypot(vo.x, vo.y) > std::hypot(v0.x, v0.y));
}

TEST_CASE("Effective skew adds the seek velocity to the disk velocity", "[disk][kinematics][track]") {
  auto p = inline_actuator();
  p.initial_velocity = 20.0;
  Actuator act(p);
  DiskSpeed speed({7200 * rpm, {}, {}});
  auto rec = track_record(act, speed, 1e-4);
  auto s = act.state(1e-4);
  const double u = 7200 * rpm * s.radius;
  // the slider moves toward the ID (-y) at L w: the disk seen from the slider gains + L w along y
  const double expect = std::atan2(u * std::sin(s.skew) + p.arm_length * 20.0, u * std::cos(s.skew)) / deg;
  CHECK(rec.effective_skew_deg == Approx(expect).epsilon(1e-12));
  CHECK(rec.skew_deg == Approx(s.skew / deg).epsilon(1e-14));
  CHECK(rec.rpm == Approx(7200).epsilon(1e-14));
  CHECK(rec.velocity < 0);  // toward the ID
  std::istringstream line(format_track_line(rec));
  std::vector<double> cols;
  for (double v; line >> v;) cols.push_back(v);
  REQUIRE(cols.size() == 7);
  CHECK(cols[1] == Approx(rec.radius).epsilon(1e-7));  // printed with 8 digits
}

TEST_CASE("Radii outside the flyable band are refused", "[disk][kinematics][validate]") {
  auto p = inline_actuator();
  p.reference_radius = 35e-3;
  try {
    Actuator a(p);
    FAIL("no ConfigError");
  } catch (const hdi::ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Contains("reference_radius") && Catch::Contains("flyable band"));
  }
  p = inline_actuator();
  p.initial_velocity = 200.0;  // 200 rad/s * 38 mm: leaves the band within ~1 ms
  Actuator a(p);
  CHECK_NOTHROW(a.check_flyable(1e-5, 1e-6));
  CHECK_THROWS_WITH(a.check_flyable(5e-3, 1e-5), Catch::Contains("flyable band"));
  p = inline_actuator();
  p.inline_actuator = false;
  p.seek_times = {0.0};
  p.seek_accelerations = {1.0};
  CHECK_THROWS_WITH(Actuator(p), Catch::Contains("inline actuator"));
  p = inline_actuator();
  p.arm_length = -1;
  CHECK_THROWS_WITH(Actuator(p), Catch::Contains("arm_length"));
}

TEST_CASE("Without an actuator the slider stays at the reference radius and skew", "[disk][kinematics][actuator]") {
  auto p = inline_actuator();
  p.inline_actuator = false;
  Actuator a(p);
  auto s = a.state(1e-3);
  CHECK(s.radius == p.reference_radius);
  CHECK(s.skew == p.reference_skew);
  CHECK(s.radial_velocity == 0.0);
}
