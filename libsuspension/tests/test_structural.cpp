#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/suspension/generator.hpp"
#include "hdi/suspension/spring_damper.hpp"
#include "hdi/suspension/structural.hpp"

using namespace hdi::suspension;
using std::numbers::pi;

namespace {
// Error at t_end of Newmark on m x'' + c x' + k x = F0 sin(w t), x(0) = x0, v(0) = 0, against the closed form.
double forced_error(double dt, double t_end) {
  const double m = 1.0, k = 400.0, c = 2.0, f0 = 3.0, w = 7.0;
  Eigen::MatrixXd M(1, 1), C(1, 1), K(1, 1);
  M << m, C << c, K << k;
  NewmarkIntegrator in(M, C, K);
  const double x0 = 0.01;
  in.set_state(Eigen::VectorXd::Constant(1, x0), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  const int n = static_cast<int>(std::lround(t_end / dt));
  for (int i = 1; i <= n; ++i) in.step(Eigen::VectorXd::Constant(1, f0 * std::sin(w * i * dt)), dt);
  // Closed form: particular X sin(wt - phi) plus the damped homogeneous part fitted to x(0), v(0).
  const double wn = std::sqrt(k / m), z = c / (2 * std::sqrt(k * m)), wd = wn * std::sqrt(1 - z * z);
  const double X = f0 / std::sqrt((k - m * w * w) * (k - m * w * w) + (c * w) * (c * w));
  const double phi = std::atan2(c * w, k - m * w * w);
  const double xp0 = X * std::sin(-phi), vp0 = X * w * std::cos(-phi);
  const double A = x0 - xp0, B = (0 - vp0 + z * wn * A) / wd;
  const double t = n * dt;
  const double exact = std::exp(-z * wn * t) * (A * std::cos(wd * t) + B * std::sin(wd * t)) + X * std::sin(w * t - phi);
  return std::abs(in.u()(0) - exact);
}
}  // namespace

TEST_CASE("Newmark is second order in the time step for a forced damped oscillator", "[suspension][newmark]") {
  const double e1 = forced_error(4e-3, 1.0), e2 = forced_error(2e-3, 1.0), e3 = forced_error(1e-3, 1.0);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3);
  // average acceleration is exactly second order: observed orders within 0.1 of 2 once in the asymptotic range
  CHECK(p1 == Approx(2.0).margin(0.1));
  CHECK(p2 == Approx(2.0).margin(0.1));
}

TEST_CASE("Newmark conserves the energy of an undamped two DOF system", "[suspension][newmark]") {
  Eigen::MatrixXd M(2, 2), K(2, 2);
  M << 2.0, 0.3, 0.3, 1.0;
  K << 500.0, -200.0, -200.0, 300.0;
  NewmarkIntegrator in(M, Eigen::MatrixXd::Zero(2, 2), K);
  in.set_state(Eigen::Vector2d(0.01, -0.02), Eigen::Vector2d(0.3, 0.1), Eigen::VectorXd::Zero(2));
  const double e0 = in.energy();
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    in.step(Eigen::VectorXd::Zero(2), 0.013);  // a coarse step: conservation holds for any dt
    worst = std::max(worst, std::abs(in.energy() - e0) / e0);
  }
  // gamma 1/2, beta 1/4 conserves the quadratic energy exactly: only round-off remains
  CHECK(worst < 1e-11);
}

TEST_CASE("Two DOF free response matches the closed form modal solution", "[suspension][newmark]") {
  // M = m I, K = k [[2, -1], [-1, 1]]: w^2 = (k/m)(3 -+ sqrt 5)/2, modes (1, (1 +- sqrt 5)/2) (closed form).
  const double m = 0.5, k = 200.0;
  Eigen::MatrixXd M = m * Eigen::MatrixXd::Identity(2, 2), K(2, 2);
  K << 2 * k, -k, -k, k;
  const double s5 = std::sqrt(5.0);
  const double w1 = std::sqrt(k / m * (3 - s5) / 2), w2 = std::sqrt(k / m * (3 + s5) / 2);
  const Eigen::Vector2d p1(1.0, (1 + s5) / 2), p2(1.0, (1 - s5) / 2);
  const Eigen::Vector2d u0(0.01, 0.0);
  // modal amplitudes from u0 = a1 p1 + a2 p2 (the modes are orthogonal for M = m I)
  const double a1 = u0.dot(p1) / p1.dot(p1), a2 = u0.dot(p2) / p2.dot(p2);
  NewmarkIntegrator in(M, Eigen::MatrixXd::Zero(2, 2), K);
  in.set_state(u0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  const double dt = 1e-5;
  for (int i = 0; i < 50000; ++i) in.step(Eigen::Vector2d::Zero(), dt);
  const double t = 50000 * dt;
  const Eigen::Vector2d exact = a1 * std::cos(w1 * t) * p1 + a2 * std::cos(w2 * t) * p2;
  // phase error of Newmark ~ (w dt)^2 w t / 12 = 1.3e-6 rad for w2 over 0.5 s: 1e-8 m on a 1e-2 m amplitude
  CHECK((in.u() - exact).norm() < 1e-7);
}

TEST_CASE("Spring damper suspension follows the analytic damped free response", "[suspension][springdamper]") {
  SpringDamperParams p;
  p.mass = 1.6e-6, p.pitch_inertia = 6e-13, p.roll_inertia = 4.6e-13;
  p.vertical_stiffness = 20.0, p.vertical_damping = 2e-4;  // zeta = c / (2 sqrt(k m)) = 0.0177
  p.pitch_stiffness = 7e-5, p.pitch_damping = 0.0;
  p.preload = 0.0, p.static_pitch = 1e-4;
  SpringDamperSuspension s(p);
  const double z0 = 1e-6, p0 = 2e-4;
  s.set_state(z0, p0, p.static_roll, 0, 0, 0);
  const double dt = 2e-7;
  const int n = 25000;
  for (int i = 0; i < n; ++i) s.step({}, dt);
  const double t = n * dt;
  const double wn = std::sqrt(p.vertical_stiffness / p.mass), z = p.vertical_damping / (2 * std::sqrt(p.vertical_stiffness * p.mass));
  const double wd = wn * std::sqrt(1 - z * z);
  const double exact_z = z0 * std::exp(-z * wn * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
  const double wp = std::sqrt(p.pitch_stiffness / p.pitch_inertia);
  const double exact_p = p.static_pitch + (p0 - p.static_pitch) * std::cos(wp * t);
  // Newmark phase error (w dt)^2 w t / 12: z 1.3e-4 rad, pitch 2e-3 rad; times the amplitudes 1e-6 m and 1e-4 rad
  CHECK(s.motion().displacement[idx(SliderDof::Z)] == Approx(exact_z).epsilon(0).margin(3e-10));
  CHECK(s.motion().displacement[idx(SliderDof::Pitch)] == Approx(exact_p).epsilon(0).margin(3e-7));
}

TEST_CASE("Spring damper suspension reaches the harmonic steady state amplitude", "[suspension][springdamper]") {
  SpringDamperParams p;
  p.mass = 1.6e-6, p.vertical_stiffness = 20.0, p.vertical_damping = 2e-3;  // zeta 0.18: transients decay fast
  p.preload = 0.02;
  SpringDamperSuspension s(p);
  s.set_state(-p.preload / p.vertical_stiffness, 0, 0, 0, 0, 0);  // static equilibrium under the preload
  const double f0 = 1e-4, w = 2 * pi * 400.0, dt = 1e-6;
  double zmax = -1e9, zmin = 1e9;
  for (int i = 1; i <= 200000; ++i) {
    SliderLoads l;
    l.slider[idx(SliderDof::Z)] = f0 * std::sin(w * i * dt);
    s.step(l, dt);
    if (i > 150000) {
      zmax = std::max(zmax, s.motion().displacement[idx(SliderDof::Z)]);
      zmin = std::min(zmin, s.motion().displacement[idx(SliderDof::Z)]);
    }
  }
  const double k = p.vertical_stiffness, m = p.mass, c = p.vertical_damping;
  const double X = f0 / std::sqrt((k - m * w * w) * (k - m * w * w) + (c * w) * (c * w));
  // transients have decayed by exp(-zeta wn t) < 1e-30 after 0.15 s; sampling 1 us at 400 Hz misses a peak by
  // at most (w dt)^2 / 2 = 3e-6 relative
  CHECK(0.5 * (zmax - zmin) == Approx(X).epsilon(1e-4));
  CHECK(0.5 * (zmax + zmin) == Approx(-p.preload / k).epsilon(1e-4));
}

TEST_CASE("Spring damper parameters are validated field by field", "[suspension][springdamper]") {
  SpringDamperParams p;
  p.mass = -1;
  p.vertical_damping = -2;
  const auto e = p.validate();
  REQUIRE(e.size() == 2);
  CHECK_THROWS_AS(SpringDamperSuspension(p), hdi::ConfigError);
  CHECK_THROWS_WITH(SpringDamperSuspension(p), Catch::Contains("mass") && Catch::Contains("vertical_damping"));
}

TEST_CASE("Rayleigh coefficients give the requested damping ratio at both frequencies", "[suspension][rayleigh]") {
  // The manual's example: 10 % at 10 Hz and 50 kHz. Check on one-DOF oscillators tuned to each frequency:
  // zeta = c / (2 sqrt(k m)) with c = alpha m + beta k (independent of RayleighDamping::damping_ratio).
  const RayleighDamping r = rayleigh_from_ratios(0.10, 10.0, 0.10, 50e3);
  for (double f : {10.0, 50e3}) {
    const double m = 1e-3, k = m * (2 * pi * f) * (2 * pi * f);
    const double c = r.alpha * m + r.beta * k;
    CHECK(c / (2 * std::sqrt(k * m)) == Approx(0.10).epsilon(1e-12));  // exact algebra: round-off only
  }
  // Measured decay of the 10 Hz oscillator: logarithmic decrement over one damped period.
  Eigen::MatrixXd M(1, 1), C(1, 1), K(1, 1);
  const double w = 2 * pi * 10.0;
  M << 1.0, K << w * w, C << r.alpha + r.beta * w * w;
  NewmarkIntegrator in(M, C, K);
  in.set_state(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  const double td = 2 * pi / (w * std::sqrt(1 - 0.01)), dt = td / 20000;
  for (int i = 0; i < 20000; ++i) in.step(Eigen::VectorXd::Zero(1), dt);
  // x(Td)/x(0) = exp(-zeta w Td) for the free decay from rest at maximum (velocity term vanishes after a period)
  const double zeta = -std::log(in.u()(0)) / (w * td);
  CHECK(zeta == Approx(0.10).epsilon(1e-4));  // Newmark phase error (w dt)^2/12 ~ 1e-8 per period
}

TEST_CASE("Legacy CML Rayleigh convention reproduces the manual coefficients", "[suspension][rayleigh]") {
  // CMLAir 8.01 manual: "for 5% damping at 10Hz and 50 KHz we would have a1 = 0.9998 a2 = 2.0e-6".
  const RayleighDamping r = rayleigh_from_ratios(0.05, 10.0, 0.05, 50e3, RayleighConvention::CmlHertz);
  CHECK(r.alpha == Approx(0.9998).epsilon(1e-4));  // the manual prints 4 digits
  CHECK(r.beta == Approx(2.0e-6).epsilon(5e-4));  // printed with 2 digits
  // With those coefficients the true modal damping at 10 Hz is far below 5 %: why AngularFrequency is default.
  CHECK(r.damping_ratio(2 * pi * 10.0) < 0.01);
  CHECK_THROWS_AS(rayleigh_from_ratios(0.05, 10.0, 0.05, 10.0), hdi::ConfigError);
}

namespace {
// Cantilever of n elements along x, clamped at x = 0; returns the uz, ry sub-model (exactly decoupled).
FeModelData cantilever(int n, double L, const Section& s, const Material& m) {
  FrameModel fm;
  int prev = fm.add_node({0, 0, 0});
  fm.clamp(prev);
  for (int i = 1; i <= n; ++i) {
    const int nn = fm.add_node({L * i / n, 0, 0});
    fm.add_beam(prev, nn, s, m);
    prev = nn;
  }
  return fm.assemble();
}
}  // namespace

TEST_CASE("Modal frequencies of a cantilever beam match Euler-Bernoulli values", "[suspension][modal]") {
  const Material m;
  const double L = 10e-3, w = 1e-3, t = 0.1e-3;
  const Section s = Section::strip(w, t);
  const FeModelData d = cantilever(20, L, s, m);
  std::vector<Eigen::Index> bend;
  for (std::size_t i = 0; i < d.dof_types.size(); ++i)
    if (d.dof_types[i] == 3 || d.dof_types[i] == 5) bend.push_back(static_cast<Eigen::Index>(i));
  const ModalResult r = modal_analysis(d.mass(bend, bend), d.stiffness(bend, bend), 4);
  const double lambda[4] = {1.875104069, 4.694091133, 7.854757438, 10.99554073};  // cos l cosh l = -1
  const double c = std::sqrt(m.young * w * t * t * t / 12.0 / (m.density * w * t));
  for (int i = 0; i < 4; ++i) {
    const double f = lambda[i] * lambda[i] / (2 * pi * L * L) * c;
    INFO("mode " << i + 1 << " FE " << r.frequency(i) << " Hz, Euler-Bernoulli " << f << " Hz");
    // consistent-mass Hermite elements converge as h^4: 20 elements give < 1e-5 (mode 1) to ~1e-4 (mode 4)
    CHECK(r.frequency(i) == Approx(f).epsilon(2e-4));
  }
  // mass normalization of the shapes
  CHECK((r.shapes.transpose() * d.mass(bend, bend) * r.shapes - Eigen::MatrixXd::Identity(4, 4)).norm() < 1e-9);
}

TEST_CASE("Guyan reduction is exact for static loads at master DOFs", "[suspension][guyan]") {
  const FeModelData d = cantilever(12, 10e-3, Section::strip(1e-3, 0.1e-3), Material{});
  // masters: uz of every third node, the tip rotation ry and an in-plane DOF
  std::vector<int> masters;
  for (int node = 2; node < 12; node += 3) masters.push_back(6 * node + 2);
  masters.push_back(6 * 11 + 4);
  masters.push_back(6 * 11 + 1);
  const GuyanResult g = guyan_reduce(d.mass, d.stiffness, masters);
  Eigen::VectorXd fr(static_cast<Eigen::Index>(masters.size()));
  for (Eigen::Index i = 0; i < fr.size(); ++i) fr(i) = 1e-3 * std::cos(1.7 * static_cast<double>(i) + 0.3);
  fr(fr.size() - 2) *= 1e-3;  // a moment [N m]
  Eigen::VectorXd f = Eigen::VectorXd::Zero(d.stiffness.rows());
  for (std::size_t i = 0; i < masters.size(); ++i) f(masters[i]) = fr(static_cast<Eigen::Index>(i));
  const Eigen::VectorXd u = d.stiffness.ldlt().solve(f);
  const Eigen::VectorXd ur = g.stiffness.ldlt().solve(fr);
  for (std::size_t i = 0; i < masters.size(); ++i) {
    // Guyan is exact for master loads; the remaining error is round-off of cond(K) ~ 1e10 times 1e-16
    CHECK(ur(static_cast<Eigen::Index>(i)) == Approx(u(masters[i])).epsilon(1e-6));
  }
  // the expansion T ur recovers the full displacement field
  CHECK((g.transformation * ur - u).norm() < 1e-6 * u.norm());
  CHECK_THROWS_AS(guyan_reduce(d.mass, d.stiffness, {0, 0}), hdi::ConfigError);
}
