// The gas: the Fukui-Kaneko flow factor against an independent 40-digit evaluation, and the dimensionless
// numbers of the Reynolds equation from SI inputs against hand values.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/gas.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;

namespace {
struct FkRow {
  double D, qp, dqp;
};
// tools/fk_reference.py: the physics.md closed form with the Abramowitz functions by mpmath tanh-sinh
// quadrature at 40+ digits (not gas.cpp's series or trapezoidal rule), dQp/dD by a high-precision central
// difference.
std::vector<FkRow> fk_reference() {
  std::ifstream in(hdi::test::data("fk_qp_reference.txt"));
  std::vector<FkRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    FkRow r{};
    s >> r.D >> r.qp >> r.dqp;
    if (s) rows.push_back(r);
  }
  return rows;
}
double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}
}  // namespace

TEST_CASE("the Fukui-Kaneko closed form agrees with a 40-digit evaluation over [1e-5, 1e7]",
          "[airbearing][gas][slip]") {
  const auto ref = fk_reference();
  REQUIRE(ref.size() > 190);  // 16 points per decade over 12 decades and the points near D = 0.00306
  double worst = 0, worst_d = 0;
  for (const auto& r : ref) {
    const double e = rel(fukui_kaneko_qp_exact(r.D), r.qp);
    if (e > worst) worst = e, worst_d = r.D;
  }
  INFO("worst relative error " << worst << " at D = " << worst_d);
  // double precision: the series is well conditioned (sum |terms| / |sum| <= 26), the closed form cancels
  // little where it is used; 7e-16 seen
  CHECK(worst < 1e-13);
}

TEST_CASE("the solver's Fukui-Kaneko flow factor and its slope agree with a 40-digit evaluation",
          "[airbearing][gas][slip]") {
  const FlowFactor fk(FlowModel::FukuiKaneko);
  double worst_q = 0, worst_dq = 0;
  for (const auto& r : fk_reference()) {
    double q, dq;
    fk.q_and_derivative(r.D, q, dq);
    const double q_ref = 6 * r.qp / r.D, dq_ref = 6 * (r.dqp * r.D - r.qp) / (r.D * r.D);  // Q = Qp / (D/6)
    INFO("D = " << r.D);
    worst_q = std::max(worst_q, rel(q, q_ref));
    worst_dq = std::max(worst_dq, rel(dq, dq_ref));
  }
  INFO("worst relative error of Q " << worst_q << ", of dQ/dD " << worst_dq);
  // cubic Hermite on 64 pieces per octave: (1/64)^4 / 384 times D^4 Q''''/Q (24 for Q ~ 1/D) is 4e-9 for the
  // value; the slope's error is one order of w lower, (1/64)^3 D^4 Q''''/(Q 72 sqrt 3) ~ 1e-6 at worst
  CHECK(worst_q < 5e-9);
  CHECK(worst_dq < 2e-6);
}

TEST_CASE("the Fukui-Kaneko flow factor falls monotonically with D over [1e-5, 1e7]",
          "[airbearing][gas][slip]") {
  const FlowFactor fk(FlowModel::FukuiKaneko);
  // The solver's form: 4000 points per decade (finer than its 64 pieces per octave) and steps of 1e-7 across
  // D = 0.00306-0.00308; its slope negative.
  std::vector<double> sweep;
  for (int k = 0; k <= 12 * 4000; ++k) sweep.push_back(std::pow(10.0, -5 + k / 4000.0));
  for (int k = 0; k <= 200; ++k) sweep.push_back(0.00306 + 1e-7 * k);
  std::sort(sweep.begin(), sweep.end());
  sweep.erase(std::unique(sweep.begin(), sweep.end()), sweep.end());
  double q_prev = std::numeric_limits<double>::infinity(), D_bad = 0;
  int rises = 0, positive_slopes = 0;
  for (double D : sweep) {
    double q, dq;
    fk.q_and_derivative(D, q, dq);
    if (!(q < q_prev)) ++rises, D_bad = D;
    if (!(dq < 0)) ++positive_slopes, D_bad = D;
    q_prev = q;
  }
  INFO("last failure at D = " << D_bad);
  CHECK(rises == 0);
  CHECK(positive_slopes == 0);
  // The closed form itself, 400 points per decade and densely across D = 0.00306-0.00308 where the double
  // evaluation of the closed form rose (3.6537, 3.6629, 3.6587).
  std::vector<double> ds;
  for (int k = 0; k <= 12 * 400; ++k) ds.push_back(std::pow(10.0, -5 + k / 400.0));
  for (int k = 0; k <= 200; ++k) ds.push_back(0.00306 + 1e-7 * k);
  std::sort(ds.begin(), ds.end());
  int exact_rises = 0;
  for (std::size_t k = 1; k < ds.size(); ++k) {
    if (ds[k] == ds[k - 1]) continue;
    if (!(6 * fukui_kaneko_qp_exact(ds[k]) / ds[k] < 6 * fukui_kaneko_qp_exact(ds[k - 1]) / ds[k - 1])) {
      ++exact_rises;
      UNSCOPED_INFO("Q rises from D = " << ds[k - 1] << " to " << ds[k]);
    }
  }
  CHECK(exact_rises == 0);
}

TEST_CASE("the Fukui-Kaneko flow rate Qp falls below D = 0.5 and rises above D = 2 in both forms",
          "[airbearing][gas][slip]") {
  // Qp = Q D / 6 has one minimum, near D = 1 (physics.md: 1.6018 at 0.5, 1.5384 at 1, 1.5941 at 2). Below it
  // the earlier evaluation rose (3.6540 at 0.00306 to 3.6629 at 0.00308 where the true values fall 3.6658
  // -> 3.6623).
  const FlowFactor fk(FlowModel::FukuiKaneko);
  std::vector<double> sweep;
  for (int k = 0; k <= 12 * 2000; ++k) sweep.push_back(std::pow(10.0, -5 + k / 2000.0));
  for (int k = 0; k <= 200; ++k) sweep.push_back(0.00306 + 1e-7 * k);
  std::sort(sweep.begin(), sweep.end());
  sweep.erase(std::unique(sweep.begin(), sweep.end()), sweep.end());
  int wrong_fast = 0, wrong_slope = 0, wrong_exact = 0;
  double prev_fast = 0, prev_exact = 0, prev_D = 0;
  for (double D : sweep) {
    double q, dq;
    fk.q_and_derivative(D, q, dq);
    const double qp = q * D / 6, dqp = (dq * D + q) / 6, qp_exact = fukui_kaneko_qp_exact(D);
    const int expect = D <= 0.5 ? -1 : D >= 2 ? 1 : 0;  // sign of dQp/dD away from the minimum
    if (expect != 0 && prev_D > 0 && (prev_D <= 0.5 || prev_D >= 2)) {
      if ((qp - prev_fast) * expect <= 0) ++wrong_fast, UNSCOPED_INFO("solver's Qp turns at D = " << D);
      if ((qp_exact - prev_exact) * expect <= 0)
        ++wrong_exact, UNSCOPED_INFO("closed form turns at D = " << D);
    }
    if (expect != 0 && dqp * expect <= 0) ++wrong_slope, UNSCOPED_INFO("solver's dQp/dD sign at D = " << D);
    prev_fast = qp, prev_exact = qp_exact, prev_D = D;
  }
  CHECK(wrong_fast == 0);
  CHECK(wrong_slope == 0);
  CHECK(wrong_exact == 0);
}

TEST_CASE("the Fukui-Kaneko flow factor is continuous where its table ends", "[airbearing][gas][slip]") {
  const FlowFactor fk(FlowModel::FukuiKaneko);
  // the table's ends 2^-17 and 2^14, approached from both sides: value and slope continue (the accurate form
  // takes over); 1e-8 relative is the table's own accuracy with margin
  for (double edge : {std::ldexp(1.0, FlowFactor::kFastELo),
                      std::ldexp(1.0, FlowFactor::kFastELo + FlowFactor::kFastOctaves)}) {
    double q0, dq0, q1, dq1;
    fk.q_and_derivative(std::nextafter(edge, 0.0), q0, dq0);
    fk.q_and_derivative(edge, q1, dq1);
    INFO("edge " << edge);
    CHECK(rel(q0, q1) < 1e-8);
    CHECK(rel(dq0, dq1) < 2e-6);
    if (edge >= kFkExactMin) CHECK(rel(q1, 6 * fukui_kaneko_qp_exact(edge) / edge) < 1e-8);
  }
}

TEST_CASE("bearing squeeze and inverse Knudsen numbers from SI inputs match hand values",
          "[airbearing][gas]") {
  // mu 1.8e-5 Pa s, pa 1e5 Pa, lambda 50 nm; disk at 1000 rad/s and 20 mm radius: U = 20 m/s; L = 1 mm, hm =
  // 10 nm.
  //   Lambda = 6 mu U L / (pa hm^2) = 6 * 1.8e-5 * 20 * 1e-3 / (1e5 * 1e-16) = 2.16e-6 / 1e-11 = 216000
  //   sigma = 12 mu omega L^2 / (pa hm^2) = 12 * 1.8e-5 * 1000 * 1e-6 / 1e-11 = 2.16e-7 / 1e-11 = 21600
  //   D0 = (sqrt(pi)/2) hm / lambda = 0.886226925 * 0.2 = 0.177245385
  const GasParams gas{1e5, 50e-9, 1.8e-5};
  const double omega = 1000, radius = 20e-3, L = 1e-3, hm = 10e-9;
  // rounding only: each is a product of six doubles
  CHECK(bearing_number(gas, omega * radius, L, hm) == Approx(216000).epsilon(1e-14));
  CHECK(squeeze_number(gas, omega, L, hm) == Approx(21600).epsilon(1e-14));
  CHECK(inverse_knudsen_number(gas, hm) == Approx(0.177245385).epsilon(1e-9));  // hand value to 9 digits
  // The Knudsen number of physics.md, Kn = lambda / h = (sqrt(pi)/2) / D0: 5 at h = hm
  CHECK(0.5 * std::sqrt(std::numbers::pi) / inverse_knudsen_number(gas, hm) == Approx(5.0).epsilon(1e-14));
  // The facade's bearing numbers on a grid: the disk under the reference point (the middle row of east faces,
  // at y_ref with skew 0) moves at omega radius along x, so Lambda_x there is the hand value and Lambda_y is
  // -6 mu omega (x - x_ref) L / (pa hm^2): 0 at x_ref, 216000 * (0.25 mm / 20 mm) = 2700 a quarter length
  // away.
  const hdi::core::Grid2D grid{hdi::core::make_uniform_grid(0, L, 5), hdi::core::make_uniform_grid(0, L, 3)};
  ReynoldsProblem p;
  const DiskMotion m{omega, radius, 0.0, L / 2, L / 2};
  set_bearing_numbers(p, grid, m, gas, hm, L);
  CHECK(p.lambda_x[0 + 4 * 1] == Approx(216000).epsilon(1e-13));
  CHECK(p.lambda_x[3 + 4 * 1] == Approx(216000).epsilon(1e-13));
  CHECK(p.lambda_y[2] == Approx(0).margin(1e-9));
  CHECK(p.lambda_y[1] == Approx(2700).epsilon(1e-13));  // x = 0.25 mm: U_y = +omega (x_ref - x)
  CHECK(p.lambda_y[3] == Approx(-2700).epsilon(1e-13));
  for (double bad : {0.0, -1e-9, std::numeric_limits<double>::infinity()}) {
    CHECK_THROWS_AS(bearing_number(gas, 20, L, bad), hdi::ConfigError);
    CHECK_THROWS_AS(squeeze_number(gas, omega, bad, hm), hdi::ConfigError);
    CHECK_THROWS_AS(inverse_knudsen_number(gas, bad), hdi::ConfigError);
  }
  CHECK_THROWS_AS(bearing_number(GasParams{0.0, 50e-9, 1.8e-5}, 20, L, hm), hdi::ConfigError);
}
