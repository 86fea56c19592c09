#include "hdi/disk/actuator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "util.hpp"

namespace hdi::disk {
namespace {
bool finite(double v) { return std::isfinite(v); }
double wrap_pi(double a) {
  const double two_pi = 2 * std::numbers::pi;
  return a - two_pi * std::round(a / two_pi);
}
}  // namespace

std::vector<std::string> ActuatorParams::validate() const {
  std::vector<std::string> p;
  if (!finite(reference_radius) || reference_radius <= 0)
    p.push_back(fmt::format("actuator: reference_radius (ra) = {:g} m (allowed: > 0)", reference_radius));
  if (!finite(reference_skew) || std::abs(reference_skew) >= std::numbers::pi / 2)
    p.push_back(fmt::format("actuator: reference_skew (ske) = {:g} deg (allowed: -90 < skew < 90 deg)",
                            reference_skew / units::deg));
  if (!finite(inner_radius) || !finite(outer_radius) || inner_radius < 0 || !(outer_radius > inner_radius))
    p.push_back(fmt::format("actuator: flyable band [inner_radius, outer_radius] = [{:g}, {:g}] m (allowed: 0 <= "
                            "inner < outer)",
                            inner_radius, outer_radius));
  else if (finite(reference_radius) && (reference_radius < inner_radius || reference_radius > outer_radius))
    p.push_back(fmt::format("actuator: reference_radius (ra) = {:g} m lies outside the flyable band [{:g}, {:g}] m",
                            reference_radius, inner_radius, outer_radius));
  if (!finite(initial_angle)) p.push_back("actuator: initial_angle (dact) is not finite");
  if (!finite(initial_velocity)) p.push_back("actuator: initial_velocity (vact) is not finite");
  if (inline_actuator) {
    if (!finite(arm_length) || arm_length <= 0)
      p.push_back(fmt::format("actuator: arm_length (xact) = {:g} m (allowed: > 0 for an inline actuator)",
                              arm_length));
  } else {
    if (initial_angle != 0.0 || initial_velocity != 0.0)
      p.push_back("actuator: initial_angle (dact) and initial_velocity (vact) must be 0 without an inline actuator "
                  "(iact = 0)");
    if (!seek_times.empty())
      p.push_back("actuator: a track seek profile (nap > 0) needs an inline actuator (iact = 1)");
  }
  if (seek_times.size() != seek_accelerations.size())
    p.push_back(fmt::format("actuator: seek profile has {} times but {} accelerations", seek_times.size(),
                            seek_accelerations.size()));
  for (std::size_t i = 0; i < seek_times.size(); ++i) {
    if (!finite(seek_times[i])) p.push_back(fmt::format("actuator: seek time {} is not finite", i + 1));
    if (i > 0 && !(seek_times[i] > seek_times[i - 1]))
      p.push_back(fmt::format("actuator: seek time {} = {:g} s does not exceed seek time {} = {:g} s (must increase "
                              "strictly)",
                              i + 1, seek_times[i], i, seek_times[i - 1]));
  }
  for (std::size_t i = 0; i < seek_accelerations.size(); ++i)
    if (!finite(seek_accelerations[i]))
      p.push_back(fmt::format("actuator: seek acceleration {} is not finite", i + 1));
  return p;
}

Actuator::Actuator(ActuatorParams params) : p_(std::move(params)) {
  detail::throw_if_problems("ActuatorParams", p_.validate());
  const auto& T = p_.seek_times;
  const auto& A = p_.seek_accelerations;
  a1_.assign(T.size(), 0.0);
  a2_.assign(T.size(), 0.0);
  for (std::size_t k = 1; k < T.size(); ++k) {
    const double h = T[k] - T[k - 1];
    a1_[k] = a1_[k - 1] + 0.5 * (A[k - 1] + A[k]) * h;
    a2_[k] = a2_[k - 1] + a1_[k - 1] * h + A[k - 1] * h * h / 2 + (A[k] - A[k - 1]) * h * h / 6;
  }
  if (p_.inline_actuator) {
    double r, s, pol, d1, d2;
    geometry(p_.initial_angle, r, s, pol, d1, d2);
    polar0_ = pol;
    if (r < p_.inner_radius || r > p_.outer_radius)
      throw ConfigError(fmt::format("ActuatorParams: the initial arm angle (dact) = {:g} rad puts the gravity centre "
                                    "at radius {:g} m, outside the flyable band [{:g}, {:g}] m",
                                    p_.initial_angle, r, p_.inner_radius, p_.outer_radius));
  }
}

// Reference plane = slider frame at the reference position, gravity centre G0 at the origin. Disk centre
// C = (R0 sin s0, -R0 cos s0), pivot Q = (-L, 0) (leading edge toward the pivot); the arm turned by
// phi = -angle (counter-clockwise in this plane = toward the OD) puts G at Q + L (cos phi, sin phi).
void Actuator::geometry(double arm_angle, double& radius, double& skew, double& polar, double& dr_da,
                        double& d2r_da2) const {
  const double R0 = p_.reference_radius, s0 = p_.reference_skew, L = p_.arm_length;
  const double phi = -arm_angle;
  const double c = std::cos(phi), s = std::sin(phi);
  const double dx = -L + L * c - R0 * std::sin(s0);
  const double dy = L * s + R0 * std::cos(s0);
  radius = std::hypot(dx, dy);
  // disk velocity direction (the disk turns clockwise in this plane): (dy, -dx)
  const double vx = dy, vy = -dx;
  skew = std::atan2(-vx * s + vy * c, vx * c + vy * s);
  polar = -std::atan2(dy, dx);
  const double dr_dphi = (dx * (-L * s) + dy * (L * c)) / radius;
  const double d2r_dphi2 = (L * L - L * (dx * c + dy * s) - dr_dphi * dr_dphi) / radius;
  dr_da = -dr_dphi;
  d2r_da2 = d2r_dphi2;
}

ActuatorState Actuator::state(double t) const {
  ActuatorState st;
  st.time = t;
  if (!p_.inline_actuator) {
    st.radius = p_.reference_radius;
    st.skew = p_.reference_skew;
    st.in_flyable_band = st.radius >= p_.inner_radius && st.radius <= p_.outer_radius;
    return st;
  }
  // Integrals of the piecewise-linear acceleration (zero outside the profile): A1 = int alpha, A2 = int A1.
  const auto& T = p_.seek_times;
  const auto& A = p_.seek_accelerations;
  auto integrals = [&](double tt, double& alpha, double& i1, double& i2) {
    alpha = i1 = i2 = 0.0;
    if (T.empty() || tt <= T.front()) return;
    if (tt >= T.back()) {
      i1 = a1_.back();
      i2 = a2_.back() + a1_.back() * (tt - T.back());
      return;
    }
    std::size_t k = static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), tt) - T.begin()) - 1;
    const double h = tt - T[k], span = T[k + 1] - T[k], slope = (A[k + 1] - A[k]) / span;
    alpha = A[k] + slope * h;
    i1 = a1_[k] + A[k] * h + slope * h * h / 2;
    i2 = a2_[k] + a1_[k] * h + A[k] * h * h / 2 + slope * h * h * h / 6;
  };
  double alpha, i1, i2, alpha0, j1, j2;
  integrals(t, alpha, i1, i2);
  integrals(0.0, alpha0, j1, j2);
  st.angular_acceleration = alpha;
  st.angular_velocity = p_.initial_velocity + (i1 - j1);
  st.angle = p_.initial_angle + p_.initial_velocity * t + (i2 - j2) - j1 * t;
  double dr, d2r, polar;
  geometry(st.angle, st.radius, st.skew, polar, dr, d2r);
  st.polar_angle = wrap_pi(polar - polar0_);
  st.radial_velocity = dr * st.angular_velocity;
  st.radial_acceleration = d2r * st.angular_velocity * st.angular_velocity + dr * st.angular_acceleration;
  st.in_flyable_band = st.radius >= p_.inner_radius && st.radius <= p_.outer_radius;
  return st;
}

void Actuator::check_flyable(double t_end, double dt) const {
  if (!(dt > 0) || !std::isfinite(t_end))
    throw ConfigError(fmt::format("Actuator::check_flyable: dt = {:g} s (allowed: > 0)", dt));
  auto check = [&](double t) {
    auto s = state(t);
    if (!s.in_flyable_band)
      throw ConfigError(fmt::format("actuator: the seek takes the gravity centre to radius {:g} m at t = {:g} s, "
                                    "outside the flyable band [inner_radius, outer_radius] = [{:g}, {:g}] m",
                                    s.radius, t, p_.inner_radius, p_.outer_radius));
  };
  const auto n = static_cast<long>(std::floor(t_end / dt));
  for (long i = 0; i <= n; ++i) check(static_cast<double>(i) * dt);
  check(t_end);
  for (double t : p_.seek_times)
    if (t >= 0 && t <= t_end) check(t);
}

Vec2 Actuator::point_velocity(const ActuatorState& s, double dx, double dy) const {
  if (!p_.inline_actuator) return {};
  const double w = -s.angular_velocity;  // counter-clockwise rate in the slider frame
  return {-w * dy, w * (p_.arm_length + dx)};
}

Vec2 Actuator::point_acceleration(const ActuatorState& s, double dx, double dy) const {
  if (!p_.inline_actuator) return {};
  const double w = -s.angular_velocity, a = -s.angular_acceleration;
  const double rx = p_.arm_length + dx, ry = dy;  // position from the pivot
  return {-a * ry - w * w * rx, a * rx - w * w * ry};
}

Vec2 disk_velocity(const SliderPose& pose, double omega, const Actuator* actuator, const ActuatorState* state,
                   double x, double y) {
  const double dx = x - pose.centre_x, dy = y - pose.centre_y;
  Vec2 v{omega * (pose.radius * std::cos(pose.skew) + dy), omega * (pose.radius * std::sin(pose.skew) - dx)};
  if (actuator && state) {
    const Vec2 s = actuator->point_velocity(*state, dx, dy);
    v.x -= s.x;
    v.y -= s.y;
  }
  return v;
}

SliderPose slider_pose(const ActuatorState& s, const DiskSpeed& speed, double centre_x, double centre_y) {
  SliderPose p;
  p.time = s.time;
  p.radius = s.radius;
  p.skew = s.skew;
  p.polar_angle = s.polar_angle;
  p.disk_angle = speed.angle(s.time);
  p.centre_x = centre_x;
  p.centre_y = centre_y;
  return p;
}

TrackRecord track_record(const Actuator& actuator, const DiskSpeed& speed, double t) {
  const auto s = actuator.state(t);
  const double w = speed.omega(t);
  TrackRecord r;
  r.time = t;
  r.radius = s.radius;
  r.velocity = s.radial_velocity;
  r.acceleration = s.radial_acceleration;
  r.skew_deg = s.skew / units::deg;
  SliderPose pose;
  pose.radius = s.radius;
  pose.skew = s.skew;
  const Vec2 v = disk_velocity(pose, w, &actuator, &s, 0.0, 0.0);
  r.effective_skew_deg = (v.x == 0.0 && v.y == 0.0 ? s.skew : std::atan2(v.y, v.x)) / units::deg;
  r.rpm = w / units::rpm;
  return r;
}

std::string format_track_line(const TrackRecord& r) {
  return fmt::format("{:15.7e} {:15.7e} {:15.7e} {:15.7e} {:15.7e} {:15.7e} {:15.7e}", r.time, r.radius, r.velocity,
                     r.acceleration, r.skew_deg, r.effective_skew_deg, r.rpm);
}

}  // namespace hdi::disk
