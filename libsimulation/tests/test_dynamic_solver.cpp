#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/simulation/dynamic_solver.hpp"

using namespace hdi::airbearing;
using namespace hdi::simulation;

namespace {
// tfc3 (examples/tfc3: 0.8 g at 63 um behind the centre, 0.32 uN m pitch torque, 10000 rpm at 27 mm and 5.5 deg
// skew, FK slip, standard air) on a coarse uniform grid, with a femto slider's mass and inertias and the example
// suspension's vertical stiffness.
struct Tfc3 {
  SliderGeometry g;
  std::unique_ptr<SurfaceModel> surface;
  GridGeometry gg;
  DiskMotion motion;
  DynamicSuspensionParams sp;
  explicit Tfc3(std::size_t n) {
    g = read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
    surface = std::make_unique<SurfaceModel>(g);
    gg = build_grid_geometry(*surface, {hdi::core::make_uniform_grid(0, g.length, n),
                                        hdi::core::make_uniform_grid(0, g.width, n)});
    const double pi = std::numbers::pi;
    motion = DiskMotion{10000 * 2 * pi / 60, 27e-3, 5.5 * pi / 180, g.length / 2, g.width / 2};
    sp.preload = 0.8 * 9.80665e-3;
    sp.x = g.length / 2 + 63e-6, sp.y = g.width / 2;
    sp.pitch_torque = 0.32e-6;
    sp.vertical_stiffness = 19.4;
  }
  DynamicSolver solver(DynamicOptions opt) const {
    return DynamicSolver(gg, g, motion, standard_air_25c(), FlowFactor(FlowModel::FukuiKaneko),
                         ConvectionScheme::PowerLaw, sp, opt);
  }
  SteadyReport steady(std::vector<double>& P) const {
    SteadySolver s(gg, g, motion, standard_air_25c(), FlowFactor(FlowModel::FukuiKaneko));
    SteadyOptions o;
    o.load_tolerance = 1e-8;
    o.reynolds.tolerance = 1e-11;
    auto rep = s.solve({6e-9, 120e-6, -5e-6}, sp.steady_load(), o);
    P = s.last_pressure();
    return rep;
  }
};
}  // namespace

namespace {
// Poles of the sampled multichannel signal y[c][k] (time step h) by the matrix pencil method (Hua and Sarkar, IEEE
// Trans. ASSP 38 (1990) 814): the right singular vectors of the stacked Hankel matrices, shifted by one sample.
std::vector<std::complex<double>> matrix_pencil(const std::vector<std::vector<double>>& y, double h, int order) {
  const auto n = static_cast<Eigen::Index>(y.front().size());
  const Eigen::Index lp = n / 3, rows = n - lp;
  Eigen::MatrixXd Y(rows * static_cast<Eigen::Index>(y.size()), lp + 1);
  for (std::size_t c = 0; c < y.size(); ++c) {
    double scale = 0;  // each channel to a largest value of 1, so that none dominates the singular vectors
    for (double v : y[c]) scale = std::max(scale, std::abs(v));
    for (Eigen::Index k = 0; k < rows; ++k)
      for (Eigen::Index j = 0; j <= lp; ++j)
        Y(static_cast<Eigen::Index>(c) * rows + k, j) = y[c][static_cast<std::size_t>(k + j)] / scale;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeThinV);
  const Eigen::MatrixXd V = svd.matrixV().leftCols(order);
  const Eigen::MatrixXd V1 = V.topRows(lp), V2 = V.bottomRows(lp);
  const Eigen::MatrixXd A = V1.completeOrthogonalDecomposition().pseudoInverse() * V2;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<std::complex<double>> s;
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) s.push_back(std::log(es.eigenvalues()[k]) / h);
  return s;
}
std::complex<double> nearest(const std::vector<std::complex<double>>& poles, std::complex<double> s) {
  std::complex<double> best = poles.front();
  for (auto p : poles)
    if (std::abs(p - s) < std::abs(best - s)) best = p;
  return best;
}
}  // namespace

TEST_CASE("started 10 % off in hm and pitch, tfc3 settles to the steady solver's attitude on the same grid",
          "[simulation][dynamic]") {
  Tfc3 f(65);
  // Dashpots give the modes 10-20 % of damping, so that the slider settles within a few hundred steps; they do not
  // move the equilibrium, which is the steady balance.
  f.sp.vertical_damping = 0.5, f.sp.pitch_damping = 5e-9, f.sp.roll_damping = 5e-9;
  std::vector<double> P;
  const auto steady = f.steady(P);
  REQUIRE(steady.converged());
  f.sp.reference_spacing = to_load_point(steady.attitude, f.g, f.sp.x, f.sp.y)[0];
  DynamicOptions opt;
  opt.dt = 2e-7;
  opt.coupling_tolerance = 1e-13;
  opt.reynolds.threads = 1;
  auto solver = f.solver(opt);
  Attitude start = steady.attitude;
  start.hm *= 1.1, start.pitch *= 1.1;
  solver.start(start);
  const auto last = solver.run_until(150e-6);
  INFO(last.message);
  REQUIRE(last.ok());
  const auto& a = solver.state().attitude;
  INFO("steady " << to_string(steady.attitude) << ", dynamic " << to_string(a));
  // The bounds; the steady balance is solved to 1e-8 of the load, far inside them.
  CHECK(std::abs(a.hm / steady.attitude.hm - 1) < 2e-3);
  CHECK(std::abs(a.pitch / steady.attitude.pitch - 1) < 2e-3);
  CHECK(std::abs(a.roll - steady.attitude.roll) < 0.2e-6);
  // At rest the slider carries the load: the air bearing force is the preload.
  CHECK(solver.state().loads.total_force() == Approx(f.sp.preload).epsilon(2e-3));
}

TEST_CASE("small impulses in z, pitch and roll ring at the modes the linearized Reynolds equation predicts",
          "[simulation][dynamic]") {
  Tfc3 f(65);
  // A lighter roll inertia moves the roll mode away from the pitch mode (at tfc3's own inertias they lie within
  // 0.2 %, too close to tell apart in a few periods), and light dashpots make every mode decay.
  f.sp.roll_inertia = 1.3e-14;
  f.sp.vertical_damping = 0.05, f.sp.pitch_damping = 5e-10, f.sp.roll_damping = 2e-10;
  std::vector<double> P;
  const auto steady = f.steady(P);
  REQUIRE(steady.converged());
  BearingLinearization lin(f.gg, f.g, f.motion, standard_air_25c(), FlowFactor(FlowModel::FukuiKaneko),
                           ConvectionScheme::PowerLaw, f.sp, steady.attitude, P);
  const auto modes = predict_modes(lin, f.sp);
  REQUIRE(modes.size() == 3);
  for (const auto& m : modes) {
    INFO("mode " << m.frequency << " Hz, zeta " << m.damping_ratio << ", " << m.iterations << " updates");
    REQUIRE(m.converged);
  }
  DynamicOptions opt;
  opt.dt = 4e-8;
  opt.coupling_tolerance = 1e-16;
  opt.reynolds.tolerance = 1e-11;
  f.sp.reference_spacing = to_load_point(steady.attitude, f.g, f.sp.x, f.sp.y)[0];
  opt.reynolds.threads = 1;
  auto solver = f.solver(opt);
  // About 0.01 nm and 0.01 urad of response: linear to 1e-4.
  solver.start(steady.attitude, {2e-5, 2e-5, 4e-5}, 0.0, P);
  const auto q0 = solver.state().q;
  std::vector<std::vector<double>> y(3);
  const int every = 2;
  long k = 0;
  const auto last = solver.run_until(40e-6, [&](const DynamicState& s, const DynamicStepReport&) {
    if (++k % every == 0 && s.time > 2e-6) {  // after the film's own fast transient
      y[0].push_back(s.q[0] - q0[0]);
      y[1].push_back((s.q[1] - q0[1]) * f.g.length);
      y[2].push_back((s.q[2] - q0[2]) * f.g.width);
    }
    return true;
  });
  REQUIRE(last.ok());
  const auto poles = matrix_pencil(y, every * opt.dt, 10);
  for (const auto& m : modes) {
    const auto p = nearest(poles, m.s);
    const double f_fit = p.imag() / (2 * std::numbers::pi), zeta_fit = -p.real() / std::abs(p);
    INFO("predicted " << m.frequency << " Hz, zeta " << m.damping_ratio << "; fitted " << f_fit << " Hz, zeta "
                      << zeta_fit);
    // 2 %, the bound; the time discretization's own share is (w dt)^2 / 12 = 2.5e-3 at the highest mode.
    CHECK(f_fit == Approx(m.frequency).epsilon(0.02));
    CHECK(zeta_fit == Approx(m.damping_ratio).epsilon(0.02));
  }
}

TEST_CASE("an impulse response converges in the time step with order 2 (BDF2 film, Newmark structure)",
          "[simulation][dynamic]") {
  // The order is a property of the time discretization alone: a coarse grid serves (the same discrete system).
  Tfc3 f(33);
  std::vector<double> P;
  const auto steady = f.steady(P);
  REQUIRE(steady.converged());
  auto hm_at = [&](double dt, double t_end) {
    DynamicOptions opt;
    opt.dt = dt;
    opt.coupling_tolerance = 1e-17;
    opt.reynolds.tolerance = 1e-12;
    opt.reynolds.threads = 1;
    auto solver = f.solver(opt);
    solver.start(steady.attitude, {1e-3, 0.0, 0.0}, 0.0, P);
    const auto last = solver.run_until(t_end);
    REQUIRE(last.ok());
    REQUIRE(solver.state().time == Approx(t_end).epsilon(1e-12));
    return solver.state().attitude.hm;
  };
  const double t_end = 2e-6, ref = hm_at(2.5e-9, t_end);
  const double e1 = std::abs(hm_at(4e-8, t_end) - ref), e2 = std::abs(hm_at(2e-8, t_end) - ref),
               e3 = std::abs(hm_at(1e-8, t_end) - ref);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3 << " m: observed orders " << p1 << ", " << p2);
  // The asymptotic range is reached at these steps (w dt <= 0.18 at the highest mode); the reference's own error is
  // (1/4)^2 of the finest run's, 6 % of it.
  CHECK(p2 == Approx(2.0).margin(0.15));
  CHECK(p1 == Approx(2.0).margin(0.2));
}

TEST_CASE("the film force under a prescribed squeeze converges with order 2 for BDF2 and 1 for backward Euler",
          "[simulation][dynamic]") {
  // A slider of 1 kg moves at its initial velocity (the bearing's millinewtons change it by 1e-15 m in 2 us), which
  // Newmark integrates exactly: the force's time error is the film's alone. In the coupled impulse response above,
  // backward Euler's first-order film term is 30 times smaller than Newmark's second-order one at these steps.
  Tfc3 f(33);
  f.sp.mass = 1.0, f.sp.pitch_inertia = 1.0, f.sp.roll_inertia = 1.0;
  std::vector<double> P;
  const auto steady = f.steady(P);
  REQUIRE(steady.converged());
  auto force_at = [&](TimeScheme scheme, double dt, double t_end) {
    DynamicOptions opt;
    opt.dt = dt;
    opt.film_scheme = scheme;
    opt.coupling_tolerance = 1e-17;
    opt.reynolds.tolerance = 1e-12;
    opt.reynolds.threads = 1;
    auto solver = f.solver(opt);
    solver.start(steady.attitude, {2e-4, 2e-3, 0.0}, 0.0, P);  // 0.4 nm and 4 urad in 2 us
    const auto last = solver.run_until(t_end);
    REQUIRE(last.ok());
    return solver.state().loads.force;
  };
  const double t_end = 2e-6, ref = force_at(TimeScheme::Bdf2, 2.5e-9, t_end);
  for (auto [scheme, order] : {std::pair{TimeScheme::Bdf2, 2.0}, {TimeScheme::BackwardEuler, 1.0}}) {
    const double e1 = std::abs(force_at(scheme, 4e-8, t_end) - ref), e2 = std::abs(force_at(scheme, 2e-8, t_end) - ref),
                 e3 = std::abs(force_at(scheme, 1e-8, t_end) - ref);
    const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
    INFO("scheme order " << order << ": errors " << e1 << " " << e2 << " " << e3 << " N, observed orders " << p1 << ", "
                         << p2);
    // Asymptotic at these steps; the reference's error is under (1/4)^2 of the finest BDF2 run's.
    CHECK(p2 == Approx(order).margin(0.15));
    CHECK(p1 == Approx(order).margin(0.2));
  }
}
