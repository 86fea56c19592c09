// Transient Reynolds with rarefied flow (first-order slip, Fukui-Kaneko) and the multigrid solver:
// conservation of gas mass under BDF2 (closed and open boxes) and the observed order of BDF2 and backward
// Euler.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "hdi/airbearing/reynolds.hpp"
#include "hdi/core/grid.hpp"

using namespace hdi::airbearing;
using hdi::core::Field2D;

namespace {
// 65 x 33 nodes on [0, 1] x [0, 0.5] (five multigrid levels), Lambda = (20, 3), sigma = 5; D0 = 1: Kn = 0.89
// at P = H = 1, where slip multiplies the Poiseuille flow by Q = 6.3 (first order) and 9.2 (Fukui-Kaneko).
ReynoldsProblem box(FlowModel model, BoundaryKind sides) {
  ReynoldsProblem p;
  p.grid = {hdi::core::make_uniform_grid(0, 1, 65), hdi::core::make_uniform_grid(0, 0.5, 33)};
  p.west = p.east = sides;
  p.south = p.north = BoundaryKind::Symmetry;
  p.set_uniform_bearing_number(20.0, 3.0);
  p.flow = FlowFactor(model);
  p.D0 = 1.0;
  p.sigma = 5.0;
  return p;
}
// A wedge with a bump that travels downstream and a breathing amplitude: film and pressure change every step.
FilmField moving_film(const ReynoldsProblem& p, double T) {
  Field2D h(p.grid.nx(), p.grid.ny());
  for (std::size_t j = 0; j < p.grid.ny(); ++j)
    for (std::size_t i = 0; i < p.grid.nx(); ++i) {
      const double X = p.grid.x[i], Y = p.grid.y[j], c = 0.3 + 0.2 * T;
      h(i, j) = 1.0 + 0.6 * (1 - X) -
                (0.3 + 0.1 * std::sin(3 * T)) * std::exp(-40 * ((X - c) * (X - c) + (Y - 0.25) * (Y - 0.25)));
    }
  return film_from_nodes(p.grid, h);
}
SolverOptions multigrid() {
  SolverOptions o;
  o.method = SolverOptions::Method::Multigrid;
  o.tolerance = 1e-11;
  o.fallback_to_direct = false;  // the multigrid answer itself is checked
  return o;
}
// sum over the unknown nodes of A x
double sum_unknown(const ReynoldsOperator& op, const std::vector<double>& x) {
  double s = 0;
  for (std::size_t j = 0; j < op.problem().grid.ny(); ++j)
    for (std::size_t i = 0; i < op.problem().grid.nx(); ++i)
      if (!op.fixed(i, j)) s += x[i + op.problem().grid.nx() * j];
  return s;
}

// Runs `steps` steps of dt (the first backward Euler, then `scheme`) and checks after each BDF2 step that the
// rate of change of the film's gas mass balances the outflow through the ambient sides:
//   sum_n sigma A_n (3 m_n - 4 m_n' + m_n'') / (2 dt) + outflow = sum_n R_n,
// the sum of the residuals of the unknown nodes; |sum R_n| <= sqrt(N) ||R||, and ||R|| <= tolerance ||R(P =
// 1)||.
void check_balance(FlowModel model, BoundaryKind sides) {
  auto p = box(model, sides);
  p.dt = 0.02;
  const std::size_t n = p.grid.nx() * p.grid.ny();
  std::vector<double> P(n, 1.0), m_old, m_older;
  p.film = moving_film(p, 0.0);
  double mass0 = 0;
  {
    ReynoldsProblem q = p;
    q.sigma = 0;  // only the control-volume areas are needed
    ReynoldsOperator op(q);
    for (std::size_t k = 0; k < n; ++k) mass0 += op.area(k) * p.film.cell[k] * P[k];
  }
  double worst = 0, worst_bound = 0, outflow_scale = 0;
  for (int s = 1; s <= 12; ++s) {
    std::vector<double> m(n);
    for (std::size_t k = 0; k < n; ++k) m[k] = p.film.cell[k] * P[k];
    m_older = m_old.empty() ? m : m_old;
    m_old = m;
    p.mass_old = m_old, p.mass_older = m_older;
    p.time_scheme = s == 1 ? TimeScheme::BackwardEuler : TimeScheme::Bdf2;
    p.film = moving_film(p, s * p.dt);
    const auto rep = solve_reynolds(p, P, multigrid());
    REQUIRE(rep.converged());
    CHECK(rep.iterations > 0);
    if (s == 1) continue;
    ReynoldsOperator op(p);
    std::vector<double> rate(n);
    for (std::size_t k = 0; k < n; ++k)
      rate[k] = p.sigma * op.area(k) * (3 * p.film.cell[k] * P[k] - 4 * m_old[k] + m_older[k]) / (2 * p.dt);
    const double outflow = op.boundary_outflow(P);
    const double balance = sum_unknown(op, rate) + outflow;
    const double bound =
        std::sqrt(static_cast<double>(n)) * rep.residual * op.residual_norm(std::vector<double>(n, 1.0));
    worst = std::max(worst, std::abs(balance) / bound);
    worst_bound = std::max(worst_bound, bound);
    outflow_scale = std::max(outflow_scale, std::abs(outflow));
    if (sides == BoundaryKind::Symmetry) {
      CHECK(outflow == 0.0);  // no fixed node, no face into one
      // BDF2 conserves sum A m exactly when it starts from a backward Euler step that did
      double mass = 0;
      for (std::size_t k = 0; k < n; ++k) mass += op.area(k) * p.film.cell[k] * P[k];
      CHECK(mass == Approx(mass0).epsilon(1e-10));  // solver tolerance 1e-11 over 12 steps
    }
  }
  INFO("largest |balance| / its bound " << worst << "; bound " << worst_bound << ", |outflow| up to "
                                        << outflow_scale);
  CHECK(worst <= 1.0);
  if (sides == BoundaryKind::Ambient) CHECK(outflow_scale > 1e3 * worst_bound);  // the balance is not 0 = 0
}

// H = 1 + 0.3 sin(T) (1 - 0.5 X) + 0.1 sin(2 T) Y on the box, from T = 0 to 1: P(T = 1).
std::vector<double> smooth_run(FlowModel model, double dt, TimeScheme scheme) {
  auto p = box(model, BoundaryKind::Ambient);
  p.grid = {hdi::core::make_uniform_grid(0, 1, 33), hdi::core::make_uniform_grid(0, 0.5, 17)};
  p.set_uniform_bearing_number(2.0, 0.5);
  p.dt = dt;
  auto film = [&](double T) {
    Field2D h(p.grid.nx(), p.grid.ny());
    for (std::size_t j = 0; j < p.grid.ny(); ++j)
      for (std::size_t i = 0; i < p.grid.nx(); ++i)
        h(i, j) = 1 + 0.3 * std::sin(T) * (1 - 0.5 * p.grid.x[i]) + 0.1 * std::sin(2 * T) * p.grid.y[j];
    return film_from_nodes(p.grid, h);
  };
  const std::size_t n = p.grid.nx() * p.grid.ny();
  std::vector<double> P(n, 1.0), m_old, m_older;
  p.film = film(0.0);
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  for (int s = 1; s <= steps; ++s) {
    std::vector<double> m(n);
    for (std::size_t k = 0; k < n; ++k) m[k] = p.film.cell[k] * P[k];
    m_older = m_old.empty() ? m : m_old;
    m_old = m;
    p.mass_old = m_old, p.mass_older = m_older;
    p.time_scheme = (scheme == TimeScheme::Bdf2 && s == 1) ? TimeScheme::BackwardEuler : scheme;
    p.film = film(s * dt);
    REQUIRE(solve_reynolds(p, P, multigrid()).converged());
  }
  return P;
}
double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}
}  // namespace

TEST_CASE("a closed transient box with slip or Fukui-Kaneko flow keeps its gas mass under BDF2 and multigrid",
          "[airbearing][reynolds][transient][slip][multigrid]") {
  for (FlowModel model : {FlowModel::FirstOrderSlip, FlowModel::FukuiKaneko}) {
    INFO(to_string(model));
    check_balance(model, BoundaryKind::Symmetry);
  }
}

TEST_CASE(
    "an open transient bearing's film mass change balances its outflow under BDF2 with slip or Fukui-Kaneko "
    "flow",
    "[airbearing][reynolds][transient][slip][multigrid]") {
  for (FlowModel model : {FlowModel::FirstOrderSlip, FlowModel::FukuiKaneko}) {
    INFO(to_string(model));
    check_balance(model, BoundaryKind::Ambient);
  }
}

TEST_CASE(
    "with slip and Fukui-Kaneko flow on multigrid, BDF2 is second order in the time step and backward Euler "
    "first",
    "[airbearing][reynolds][transient][slip][multigrid]") {
  for (FlowModel model : {FlowModel::FirstOrderSlip, FlowModel::FukuiKaneko}) {
    INFO(to_string(model));
    // reference at dt = 1/640: its error is 1/256 of BDF2's at 0.025 and 1/16 of backward Euler's, which
    // moves the latter's observed order by +0.05
    const auto ref = smooth_run(model, 1.0 / 640, TimeScheme::Bdf2);
    const double b1 = max_diff(smooth_run(model, 0.05, TimeScheme::Bdf2), ref),
                 b2 = max_diff(smooth_run(model, 0.025, TimeScheme::Bdf2), ref);
    const double e1 = max_diff(smooth_run(model, 0.05, TimeScheme::BackwardEuler), ref),
                 e2 = max_diff(smooth_run(model, 0.025, TimeScheme::BackwardEuler), ref);
    INFO("BDF2 errors " << b1 << " " << b2 << "; BE errors " << e1 << " " << e2);
    // the margins of the continuum test (test_reynolds.cpp): the asymptotic range is reached only roughly at
    // 20 steps
    CHECK(std::log2(b1 / b2) == Approx(2.0).margin(0.3));
    CHECK(std::log2(e1 / e2) == Approx(1.0).margin(0.2));
    CHECK(b2 < 1e-2 * e2);  // and BDF2 is far more accurate
  }
}
