// Suspensions under a half-sine base acceleration (shock) in relative coordinates, against the closed-form
// base-excitation response of a damped oscillator (and its modal superposition for a two-mass chain).
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/suspension/fe_suspension.hpp"
#include "hdi/suspension/modal_suspension.hpp"
#include "hdi/suspension/multistate.hpp"
#include "hdi/suspension/spring_damper.hpp"

using namespace hdi::suspension;
using std::numbers::pi;

namespace {
// Relative displacement of x'' + 2 zeta w x' + w^2 x = -A sin(pi t / T) on [0, T], free afterwards, from rest:
// particular P sin + Q cos plus the damped homogeneous solution fitted to x(0) = x'(0) = 0; then the free
// damped vibration from the state at T.
double half_sine_response(double w, double zeta, double A, double T, double t) {
  const double om = pi / T, wd = w * std::sqrt(1 - zeta * zeta), s = zeta * w;
  const double det = (w * w - om * om) * (w * w - om * om) + 4 * s * s * om * om;
  const double P = -A * (w * w - om * om) / det, Q = A * 2 * s * om / det;
  const double c1 = -Q, c2 = (s * c1 - om * P) / wd;
  auto forced = [&](double tt, double& x, double& v) {
    const double e = std::exp(-s * tt), c = std::cos(wd * tt), sn = std::sin(wd * tt);
    x = e * (c1 * c + c2 * sn) + P * std::sin(om * tt) + Q * std::cos(om * tt);
    v = e * ((-s * c1 + wd * c2) * c + (-s * c2 - wd * c1) * sn) + om * P * std::cos(om * tt) -
        om * Q * std::sin(om * tt);
  };
  double x, v;
  if (t <= T) {
    forced(t, x, v);
    return x;
  }
  forced(T, x, v);
  const double u = t - T;
  return std::exp(-s * u) * (x * std::cos(wd * u) + (v + s * x) / wd * std::sin(wd * u));
}

// Maximum deviation of the spring-damper slider z from the closed form over 3 pulse widths, step dt.
double spring_damper_error(double dt, double* peak = nullptr) {
  SpringDamperParams p;  // the 4.21 defaults: 1.6 mg, 20 N/m (563 Hz)
  const double zeta = 0.05, w = std::sqrt(p.vertical_stiffness / p.mass);
  p.vertical_damping = 2 * zeta * std::sqrt(p.vertical_stiffness * p.mass);
  SpringDamperSuspension s(p);
  const double T = 1e-3, A = 200 * 9.80665;
  const int n = static_cast<int>(std::lround(3 * T / dt));
  double err = 0, big = 0;
  for (int k = 1; k <= n; ++k) {
    const double t = k * dt;
    SliderLoads l;
    l.base_acceleration = t <= T ? A * std::sin(pi * t / T) : 0.0;
    s.step(l, dt);
    const double ref = half_sine_response(w, zeta, A, T, t);
    err = std::max(err, std::abs(s.motion().displacement[idx(SliderDof::Z)] - ref));
    big = std::max(big, std::abs(ref));
  }
  if (peak) *peak = big;
  return err;
}
}  // namespace

TEST_CASE("A spring-damper slider under a half-sine base pulse follows the closed-form response",
          "[suspension][shock]") {
  double peak = 0;
  const double e1 = spring_damper_error(2e-6, &peak), e2 = spring_damper_error(1e-6);
  INFO("peak relative displacement " << peak << " m, errors " << e1 << " " << e2 << " m");
  // quasi-static estimate of the peak: A / w^2 = 157 um; dynamic amplification about 1.5 for w T = 3.5
  CHECK(peak > 1.57e-4);
  // average-acceleration Newmark: phase error (w dt)^2 / 12 = 1e-6 per radian over ~10 radians (seen 5e-6)
  CHECK(e2 < 1e-5 * peak);
  CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.1));  // second order in dt
}

TEST_CASE("A two-mass FE chain under a half-sine base pulse follows its modal closed form", "[suspension][shock]") {
  // base - k1 - m1 - k2 - m2 (the slider z), Rayleigh damping
  const double m1 = 2e-5, m2 = 1.6e-6, k1 = 400, k2 = 50;
  FeSuspensionParams p;
  p.mass = Eigen::Vector2d(m1, m2).asDiagonal();
  p.stiffness.resize(2, 2);
  p.stiffness << k1 + k2, -k2, -k2, k2;
  p.dof_types = {3, 3};
  p.coords = {{{0, 0, 0}}, {{0.01, 0, 0}}};
  p.slider_dofs = {-1, -1, 1, -1, -1, -1};
  p.damping.alpha = 50, p.damping.beta = 2e-6;
  FeSuspension fe(p);
  // modes: K phi = w^2 M phi, mass-normalized; participation G = phi' M e, modal damping alpha/2w + beta w/2
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ges(p.stiffness, p.mass);
  const Eigen::Vector2d e(1, 1);
  const double T = 0.5e-3, A = 300 * 9.80665, dt = 1e-6;
  double err = 0, big = 0;
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * dt;
    SliderLoads l;
    l.base_acceleration = t <= T ? A * std::sin(pi * t / T) : 0.0;
    REQUIRE(fe.step(l, dt).status == StepStatus::Ok);
    double ref = 0;
    for (int j = 0; j < 2; ++j) {
      const double w = std::sqrt(ges.eigenvalues()[j]);
      const Eigen::Vector2d phi = ges.eigenvectors().col(j);
      const double g = phi.dot(p.mass * e), zeta = p.damping.alpha / (2 * w) + p.damping.beta * w / 2;
      ref += phi[1] * half_sine_response(w, zeta, g * A, T, t);
    }
    err = std::max(err, std::abs(fe.motion().displacement[idx(SliderDof::Z)] - ref));
    big = std::max(big, std::abs(ref));
  }
  INFO("peak " << big << " m, max error " << err << " m");
  // modes 656 and 965 Hz: w dt <= 0.0061, Newmark phase error (w dt)^2 / 12 = 3e-6 per radian over ~12 radians
  // (seen 1.6e-5 of the peak)
  CHECK(err < 5e-5 * big);
  CHECK(big > 0);
}

TEST_CASE("Suspensions without the data for a base acceleration refuse it", "[suspension][shock]") {
  FeSuspensionParams p;
  p.mass = Eigen::Vector2d(1e-5, 1e-6).asDiagonal();
  p.stiffness = Eigen::Vector2d(100, 10).asDiagonal();
  p.slider_dofs = {-1, -1, 1, -1, -1, -1};
  FeSuspension fe(p);  // no dof_types: the rigid translation is unknown
  SliderLoads l;
  l.base_acceleration = 9.8;
  CHECK_THROWS_AS(fe.step(l, 1e-6), hdi::ConfigError);
  ModalSuspensionParams mp;
  SuspensionMode m;
  m.frequency = 1000, m.slider[idx(SliderDof::Z)] = 100;
  mp.modes = {m};
  ModalSuspension modal(mp);
  CHECK_THROWS_AS(modal.step(l, 1e-6), hdi::ConfigError);
  l.base_acceleration = 0;
  CHECK(modal.step(l, 1e-6).status == StepStatus::Ok);
}

TEST_CASE("The free four-DOF slider under a half-sine base pulse follows the closed-form response",
          "[suspension][shock]") {
  // no ramp: the free state, the slider on skz and scz (the 421.40 defaults: 1.62 mg, 13.82 N/m, 4.73e-5 N s/m)
  MultiStateParams p;
  p.ramp = RampMotion::None;
  ContactStateParams st;  // one ramp state (unused without a ramp): the manual's state 1 block
  st.upper_force = 1.0, st.lower_force = -1.0;
  st.stiffness << 4.7059e+02, -6.4629e+02, -5.1956e-03, 5.3608e-03, -6.4629e+02, 9.0224e+02, 1.4907e-02,
      -7.3546e-03, -5.1956e-03, 1.4907e-02, 7.3044e-05, -4.3056e-08, 5.3608e-03, -7.3546e-03, -4.3056e-08, 7.0547e-05;
  p.states = {st};
  MultiStateSuspension ms(p);
  const double w = std::sqrt(p.vertical_stiffness / p.mass);
  const double zeta = p.vertical_damping / (2 * std::sqrt(p.vertical_stiffness * p.mass));
  const double T = 1e-3, A = 200 * 9.80665, dt = 1e-6;
  double err = 0, big = 0;
  for (int k = 1; k <= 3000; ++k) {
    const double t = k * dt;
    SliderLoads l;
    l.base_acceleration = t <= T ? A * std::sin(pi * t / T) : 0.0;
    REQUIRE(ms.step(l, dt).status == StepStatus::Ok);
    const double ref = half_sine_response(w, zeta, A, T, t);
    err = std::max(err, std::abs(ms.motion().displacement[idx(SliderDof::Z)] - ref));
    big = std::max(big, std::abs(ref));
  }
  INFO("peak " << big << " m, max error " << err << " m");
  CHECK(ms.state() == 1);
  // Newmark's phase error (w dt)^2 / 12 = 6e-7 per radian over ~9 radians (seen 5e-6 of the peak)
  CHECK(err < 1e-5 * big);
  CHECK(big > 0);
}
