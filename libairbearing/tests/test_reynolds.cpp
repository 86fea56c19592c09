#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/reynolds.hpp"
#include "hdi/airbearing/steady.hpp"
#include "hdi/airbearing/svg.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;
using hdi::core::Field2D;
using hdi::core::Grid1D;
using hdi::core::Grid2D;

namespace {
constexpr double kPi = std::numbers::pi;

// x = 1 - (1 - xi)^2: clustered at the trailing edge X = 1, where high bearing numbers put a boundary layer.
Grid1D te_clustered(std::size_t n, double power = 2.0) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 1.0 - std::pow(1.0 - double(i) / double(n - 1), power);
  return Grid1D(x);
}
Grid1D narrow_y() { return Grid1D({0.0, 0.005, 0.01}); }

// An infinitely wide bearing: symmetry on the sides y = const, so the solution is one-dimensional.
ReynoldsProblem wide_problem(const Grid1D& x, const std::function<double(double)>& H, double lambda, FlowModel model,
                             double D0) {
  ReynoldsProblem p;
  p.grid = {x, narrow_y()};
  Field2D h(p.grid.nx(), p.grid.ny());
  for (std::size_t j = 0; j < p.grid.ny(); ++j)
    for (std::size_t i = 0; i < p.grid.nx(); ++i) h(i, j) = H(p.grid.x[i]);
  p.film = film_from_nodes(p.grid, h);
  p.set_uniform_bearing_number(lambda, 0.0);
  p.flow = FlowFactor(model);
  p.D0 = D0;
  p.south = p.north = BoundaryKind::Symmetry;
  return p;
}

struct Load1D {
  double W, xcp, pmax;
};
Load1D solve_1d(const ReynoldsProblem& p, SolverOptions::Method method = SolverOptions::Method::Direct) {
  std::vector<double> P;
  SolverOptions opt;
  opt.method = method;
  opt.tolerance = 1e-10;
  auto rep = solve_reynolds(p, P, opt);
  INFO(rep.message);
  REQUIRE(rep.converged());
  ReynoldsOperator op(p);
  auto f = pressure_forces(op, P);
  const double width = p.grid.y.back() - p.grid.y.front();
  return {f.total / width, f.x_center, f.p_max};
}
auto wedge = [](double k) { return [k](double X) { return 1.0 + k * (1.0 - X); }; };
}  // namespace

TEST_CASE("the incompressible limit gives the analytic wedge load and centre of pressure", "[airbearing][reynolds]") {
  // Lambda -> 0: W / Lambda = [ln(1+k) - 2k/(2+k)] / k^2 = 0.026481 and X_cp = 0.56869 for k = 1 (physics.md).
  auto r = solve_1d(wide_problem(te_clustered(801), wedge(1.0), 1e-3, FlowModel::Continuum, 1.0));
  CHECK(r.W / 1e-3 == Approx(0.026481).epsilon(5e-3));  // the 0.5 % criterion
  CHECK(r.xcp == Approx(0.56869).epsilon(5e-3));
}

TEST_CASE("the compressible wedge reproduces the published loads within half a percent", "[airbearing][reynolds]") {
  struct Row {
    double lambda, W, xcp, pmax;
  };
  // physics.md, compressible continuum, k = 1
  for (Row row : {Row{0.1, 0.002648, 0.56945, 1.00417}, Row{1, 0.026382, 0.57605, 1.04182},
                  Row{10, 0.210029, 0.62287, 1.36125}, Row{100, 0.370741, 0.69409, 1.85158},
                  Row{1000, 0.384789, 0.70451, 1.97600}}) {
    INFO("Lambda " << row.lambda);
    auto r = solve_1d(wide_problem(te_clustered(1201, 3.0), wedge(1.0), row.lambda, FlowModel::Continuum, 1.0));
    CHECK(r.W == Approx(row.W).epsilon(5e-3));
    CHECK(r.xcp == Approx(row.xcp).epsilon(5e-3));
    CHECK(r.pmax == Approx(row.pmax).epsilon(5e-3));
  }
}

TEST_CASE("rarefied wedge loads match the first-order second-order and Fukui-Kaneko references",
          "[airbearing][reynolds][slip]") {
  struct Row {
    double lambda, kn0, first, second, fk;
  };
  for (Row row : {Row{10, 0.1, 0.16715, 0.16480, 0.15971}, Row{10, 1, 0.05263, 0.03398, 0.03774},
                  Row{100, 0.1, 0.36439, 0.36395, 0.36299}, Row{100, 1, 0.30366, 0.26009, 0.27029}}) {
    const double D0 = 0.5 * std::sqrt(kPi) / row.kn0;  // Kn = Kn0 / (P H) = (sqrt(pi)/2) / D
    const FlowModel models[3] = {FlowModel::FirstOrderSlip, FlowModel::SecondOrderSlip, FlowModel::FukuiKaneko};
    const double expected[3] = {row.first, row.second, row.fk};
    for (int m = 0; m < 3; ++m) {
      INFO("Lambda " << row.lambda << " Kn0 " << row.kn0 << " model " << to_string(models[m]));
      auto r = solve_1d(wide_problem(te_clustered(1001, 3.0), wedge(1.0), row.lambda, models[m], D0));
      CHECK(r.W == Approx(expected[m]).epsilon(5e-3));
    }
  }
}

TEST_CASE("a Rayleigh step built from rail geometry reproduces the step bearing loads", "[airbearing][reynolds]") {
  // Inlet film 2 h2 over the first half, h2 over the second (physics.md). A rail of recess 0 covers the second
  // half; the base recess h2 makes the inlet film 2 h2 at zero pitch with hm = h2.
  const double L = 1e-3, h2 = 100e-9;
  auto g = hdi::test::bare_slider(L, 0.01e-3, h2);
  g.rails.push_back(hdi::test::rect_rail(0.5 * L, 0.0, L, 0.01e-3, 0.0));
  SurfaceModel surface(g);
  // nodes: uniform on the first half, clustered toward the trailing edge on the second; a node on the step
  std::vector<double> xs;
  for (int i = 0; i < 400; ++i) xs.push_back(0.5 * L * i / 400.0);
  for (int i = 0; i <= 600; ++i) xs.push_back(0.5 * L + 0.5 * L * (1.0 - std::pow(1.0 - i / 600.0, 3.0)));
  Grid2D grid{Grid1D(xs), hdi::core::make_uniform_grid(0, g.width, 3)};
  auto gg = build_grid_geometry(surface, grid);
  struct Row {
    double lambda, W;
  };
  for (Row row : {Row{0.1, 0.002789}, Row{1, 0.028777}, Row{10, 0.290219}, Row{100, 0.544984}, Row{1000, 0.504500}}) {
    ReynoldsProblem p;
    std::vector<double> X = xs, Y = grid.y.nodes();
    for (auto& v : X) v /= L;
    for (auto& v : Y) v /= L;
    p.grid = {Grid1D(X), Grid1D(Y)};
    p.film = film_from_geometry(gg, {h2, 0.0, 0.0}, L, g.width, h2);
    p.set_uniform_bearing_number(row.lambda, 0.0);
    p.south = p.north = BoundaryKind::Symmetry;
    INFO("Lambda " << row.lambda);
    CHECK(solve_1d(p).W == Approx(row.W).epsilon(5e-3));
  }
}

namespace {
// Manufactured solution on a smoothly stretched grid: P = 1 + 0.5 sin(pi X) sin(pi Y), H = 1 + 0.3 X + 0.2 Y^2,
// uniform Lambda = (5, 2), continuum flow. The source of each control volume is the exact net outflow of the
// continuous flux through its four faces (5-point Gauss on each face), so the discrete solution must converge to P.
double manufactured_error(std::size_t n, ConvectionScheme scheme) {
  auto map = [](double s) { return s + 0.08 * std::sin(2 * kPi * s) / (2 * kPi) * 2.0; };
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = map(double(i) / double(n - 1));
  Grid2D grid{Grid1D(x), Grid1D(x)};
  auto P = [](double X, double Y) { return 1 + 0.5 * std::sin(kPi * X) * std::sin(kPi * Y); };
  auto Px = [](double X, double Y) { return 0.5 * kPi * std::cos(kPi * X) * std::sin(kPi * Y); };
  auto Py = [](double X, double Y) { return 0.5 * kPi * std::sin(kPi * X) * std::cos(kPi * Y); };
  auto H = [](double X, double Y) { return 1 + 0.3 * X + 0.2 * Y * Y; };
  const double lx = 5, ly = 2;
  auto fx = [&](double X, double Y) { return lx * P(X, Y) * H(X, Y) - P(X, Y) * std::pow(H(X, Y), 3) * Px(X, Y); };
  auto fy = [&](double X, double Y) { return ly * P(X, Y) * H(X, Y) - P(X, Y) * std::pow(H(X, Y), 3) * Py(X, Y); };
  const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
  const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                        0.2369268850561891};
  ReynoldsProblem p;
  p.grid = grid;
  Field2D h(n, n);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) h(i, j) = H(grid.x[i], grid.y[j]);
  p.film = film_from_nodes(grid, h);
  p.set_uniform_bearing_number(lx, ly);
  p.scheme = scheme;
  p.source.assign(n * n, 0.0);
  const auto e = grid.x.dual_edges();
  for (std::size_t j = 1; j + 1 < n; ++j)
    for (std::size_t i = 1; i + 1 < n; ++i) {
      double s = 0;
      for (int q = 0; q < 5; ++q) {
        const double yq = 0.5 * (e[j] + e[j + 1]) + 0.5 * (e[j + 1] - e[j]) * gx[q];
        const double xq = 0.5 * (e[i] + e[i + 1]) + 0.5 * (e[i + 1] - e[i]) * gx[q];
        s += 0.5 * (e[j + 1] - e[j]) * gw[q] * (fx(e[i + 1], yq) - fx(e[i], yq));
        s += 0.5 * (e[i + 1] - e[i]) * gw[q] * (fy(xq, e[j + 1]) - fy(xq, e[j]));
      }
      p.source[i + n * j] = s;
    }
  std::vector<double> sol;
  SolverOptions opt;
  opt.tolerance = 1e-10;
  opt.method = SolverOptions::Method::Direct;
  auto rep = solve_reynolds(p, sol, opt);
  REQUIRE(rep.converged());
  double err = 0;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) err = std::max(err, std::abs(sol[i + n * j] - P(grid.x[i], grid.y[j])));
  return err;
}
}  // namespace

TEST_CASE("manufactured solutions converge at each scheme's design order on stretched grids",
          "[airbearing][reynolds][order]") {
  struct Case {
    ConvectionScheme scheme;
    double order;
  };
  for (Case c : {Case{ConvectionScheme::Central, 2.0}, Case{ConvectionScheme::PowerLaw, 2.0},
                 Case{ConvectionScheme::Hybrid, 2.0}, Case{ConvectionScheme::Exponential, 2.0},
                 Case{ConvectionScheme::Upwind, 1.0}}) {
    const double e1 = manufactured_error(33, c.scheme), e2 = manufactured_error(65, c.scheme),
                 e3 = manufactured_error(129, c.scheme);
    const double order = std::log2(e2 / e3);
    INFO(to_string(c.scheme) << ": errors " << e1 << " " << e2 << " " << e3 << ", observed order " << order);
    CHECK(order == Approx(c.order).margin(0.25));  // asymptotic range: within a quarter of the design order
    CHECK(e3 < e2);
  }
}

namespace {
// A pad slider (one flat rail on a 2 um base recess), continuum flow, on an n x n uniform grid at 20 nm / 100 urad.
struct PadBearing {
  SliderGeometry sl = pad_slider();
  SurfaceModel surface{sl};
  Grid2D grid;
  GridGeometry gg;
  DiskMotion m{7200 * 2 * kPi / 60, 0.02, 0, 0.625e-3, 0.5e-3};
  Attitude att{20e-9, 100e-6, 0};
  ReynoldsOperator op;
  explicit PadBearing(std::size_t n)
      : grid{hdi::core::make_uniform_grid(0, sl.length, n), hdi::core::make_uniform_grid(0, sl.width, n)},
        gg(build_grid_geometry(surface, grid)),
        op(make_bearing_problem(gg, sl, att, m, GasParams{}, FlowModel::Continuum, 10e-9)) {}
  static SliderGeometry pad_slider() {
    auto g = hdi::test::bare_slider(1.25e-3, 1e-3, 2e-6);
    g.rails.push_back(hdi::test::rect_rail(0.1e-3, 0.1e-3, 1.2e-3, 0.9e-3, 0.0));
    return g;
  }
};
}  // namespace

TEST_CASE("multigrid and the direct solver agree on a wedge bearing", "[airbearing][reynolds][multigrid]") {
  auto p = wide_problem(te_clustered(257, 2.0), wedge(1.0), 100, FlowModel::FukuiKaneko, 0.5 * std::sqrt(kPi) / 0.1);
  auto a = solve_1d(p, SolverOptions::Method::Direct), b = solve_1d(p, SolverOptions::Method::Multigrid);
  CHECK(b.W == Approx(a.W).epsilon(1e-8));
}

TEST_CASE("a warm start's values on the ambient sides do not change the answer; bad starts and options are refused",
          "[airbearing][reynolds][multigrid][errors]") {
  const PadBearing pad(33);  // ambient on all four sides
  const ReynoldsOperator& op = pad.op;
  SolverOptions opt;
  opt.tolerance = 1e-10;
  std::vector<double> cold;
  REQUIRE(solve_reynolds(op, cold, opt).converged());
  const double W = pressure_forces(op, cold).total;
  REQUIRE(W > 0.1);
  // P = 2 everywhere, the sides included: the sides are ambient (P = 1) whatever the start holds.
  std::vector<double> warm(cold.size(), 2.0);
  auto rep = solve_reynolds(op, warm, opt);
  INFO(rep.message);
  REQUIRE(rep.converged());
  CHECK(pressure_forces(op, warm).total == Approx(W).epsilon(1e-7));
  CHECK(warm.front() == 1.0);
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    std::vector<double> P(cold.size(), 1.5);
    P[P.size() / 2] = bad;
    auto r = solve_reynolds(op, P, opt);
    CHECK(r.status == SolveReport::Status::Invalid);
    CHECK(r.message.find("initial pressure") != std::string::npos);
  }
  for (int index : {0, 3, 100}) {  // cycle_index 100 did not finish in 120 s (its cost grows as cycle_index^levels)
    SolverOptions o = opt;
    o.cycle_index = index;
    std::vector<double> P;
    auto r = solve_reynolds(op, P, o);
    CHECK(r.status == SolveReport::Status::Invalid);
    CHECK(r.message.find("cycle_index") != std::string::npos);
  }
  SolverOptions o = opt;
  o.tolerance = std::nan("");
  std::vector<double> P;
  CHECK(solve_reynolds(op, P, o).status == SolveReport::Status::Invalid);
  CHECK(SolverOptions{}.validate().empty());
}

namespace {
struct Tfc3 {
  SliderGeometry g;
  ReynoldsProblem p;
};
Tfc3 tfc3_problem(std::size_t n) {
  Tfc3 t;
  t.g = read_rail_file(hdi::test::tfc3_rail()).geometry;
  SurfaceModel surface(t.g);
  Grid2D grid{hdi::core::make_uniform_grid(0, t.g.length, n), hdi::core::make_uniform_grid(0, t.g.width, n)};
  auto gg = build_grid_geometry(surface, grid);
  // ../shared/cases/tfc3: radius 27 mm, skew 5.5 deg, 10000 rpm, standard air 25 C, FK; reference attitude
  DiskMotion m{10000 * 2 * kPi / 60, 27e-3, 5.5 * kPi / 180, t.g.length / 2, t.g.width / 2};
  Attitude att{6.8718e-9, 117.281e-6, -2.175e-6};
  t.p = make_bearing_problem(gg, t.g, att, m, standard_air_25c(), FlowModel::FukuiKaneko, att.hm);
  return t;
}
}  // namespace

TEST_CASE("multigrid and the direct solver agree to solver tolerance on tfc3 at the reference attitude",
          "[airbearing][reynolds][multigrid][tfc3]") {
  auto t = tfc3_problem(129);
  std::vector<double> Pm, Pd;
  SolverOptions mg, dir;
  mg.tolerance = dir.tolerance = 1e-10;
  dir.method = SolverOptions::Method::Direct;
  auto rm = solve_reynolds(t.p, Pm, mg);
  auto rd = solve_reynolds(t.p, Pd, dir);
  INFO("multigrid: " << to_string(rm.status) << " " << rm.iterations << " cycles, residual " << rm.residual << " "
                     << rm.message);
  INFO("direct: " << to_string(rd.status) << " " << rd.iterations << " steps, residual " << rd.residual << " "
                  << rd.message);
  REQUIRE(rm.converged());
  REQUIRE(rd.converged());
  double dmax = 0, pmax = 0;
  for (std::size_t k = 0; k < Pm.size(); ++k) dmax = std::max(dmax, std::abs(Pm[k] - Pd[k])), pmax = std::max(pmax, Pd[k]);
  CHECK(dmax / pmax < 1e-7);  // both converged to 1e-10 in residual; the field agrees far below the 0.1 % level
  ReynoldsOperator op(t.p);
  auto fm = pressure_forces(op, Pm), fd = pressure_forces(op, Pd);
  CHECK(fm.total == Approx(fd.total).epsilon(1e-7));
  CHECK(fm.positive > 0);
}

TEST_CASE("min_iterations runs whole cycles even from a converged start, and reports the residual of its result",
          "[airbearing][reynolds][multigrid]") {
  auto t = tfc3_problem(129);
  std::vector<double> P;
  SolverOptions mg;
  mg.tolerance = 1e-9;
  REQUIRE(solve_reynolds(t.p, P, mg).converged());
  ReynoldsOperator op(t.p);
  const std::vector<double> ones(P.size(), 1.0);
  const double scale = op.residual_norm(ones);
  // a looser tolerance from the converged field: no cycle is needed, and none is run
  SolverOptions loose = mg;
  loose.tolerance = 1e-6;
  auto Q = P;
  const auto r0 = solve_reynolds(t.p, Q, loose);
  CHECK(r0.converged());
  CHECK(r0.iterations == 0);
  CHECK(Q == P);
  // one whole cycle asked for: it runs, and the residual reported is the returned field's, recomputed here
  loose.min_iterations = loose.max_iterations = 1;
  Q = P;
  const auto r1 = solve_reynolds(t.p, Q, loose);
  CHECK(r1.iterations == 1);
  CHECK(r1.converged());
  CHECK(r1.history.size() == 2);  // the start is not measured: the cycle's measure point and the result
  CHECK(Q != P);
  CHECK(r1.residual == Approx(op.residual_norm(Q) / scale).epsilon(1e-9));
  // from a field that is not converged, one whole cycle that misses the tolerance says so
  std::vector<double> cold;
  SolverOptions tight = mg;
  tight.min_iterations = tight.max_iterations = 1;
  tight.fallback_to_direct = false;
  const auto r2 = solve_reynolds(t.p, cold, tight);  // the FMG pass is the one cycle
  CHECK(r2.status == SolveReport::Status::MaxIterations);
  CHECK(r2.iterations == 1);
  CHECK(r2.residual == Approx(op.residual_norm(cold) / scale).epsilon(1e-9));
  CHECK(r2.residual > 1e-9);
}

TEST_CASE("a closed transient bearing conserves gas mass to solver precision", "[airbearing][reynolds][transient]") {
  // All sides symmetric (closed), a film bump moving in x: the sum of A H P over the CVs must stay constant.
  const std::size_t n = 33;
  ReynoldsProblem p;
  p.grid = {hdi::core::make_uniform_grid(0, 1, n), hdi::core::make_uniform_grid(0, 0.5, 17)};
  p.west = p.east = p.south = p.north = BoundaryKind::Symmetry;
  p.set_uniform_bearing_number(20.0, 3.0);
  p.sigma = 5.0;
  p.dt = 0.02;
  std::vector<double> P(n * 17, 1.0);
  auto film_at = [&](double T) {
    Field2D h(n, 17);
    for (std::size_t j = 0; j < 17; ++j)
      for (std::size_t i = 0; i < n; ++i) {
        const double X = p.grid.x[i], Y = p.grid.y[j];
        h(i, j) = 1.0 + 0.5 * std::exp(-40 * ((X - 0.3 - 0.2 * T) * (X - 0.3 - 0.2 * T) + (Y - 0.25) * (Y - 0.25)));
      }
    return film_from_nodes(p.grid, h);
  };
  auto mass = [&](ReynoldsProblem q, const std::vector<double>& Pv) {
    q.sigma = 0;  // only the control-volume areas are needed
    ReynoldsOperator op(q);
    double m = 0;
    for (std::size_t k = 0; k < Pv.size(); ++k) m += op.area(k) * q.film.cell[k] * Pv[k];
    return m;
  };
  p.film = film_at(0);
  const double m0 = mass(p, P);
  for (int step = 1; step <= 10; ++step) {
    p.mass_old.resize(P.size());
    for (std::size_t k = 0; k < P.size(); ++k) p.mass_old[k] = p.film.cell[k] * P[k];
    p.film = film_at(step * p.dt);
    SolverOptions opt;
    opt.tolerance = 1e-10;
    opt.method = SolverOptions::Method::Direct;
    auto rep = solve_reynolds(p, P, opt);
    REQUIRE(rep.converged());
  }
  CHECK(mass(p, P) == Approx(m0).epsilon(1e-10));  // discrete conservation: only solver round-off remains
}

namespace {
// Parallel plates of length 1 closing at dH/dT = -V: low sigma gives the incompressible squeeze load
// W = sigma V / (12 H^3) (from F = mu B L^3 V / h^3 in physics.md, normalized); high sigma keeps P H constant.
ReynoldsProblem plates(std::size_t n, double sigma, double dt) {
  ReynoldsProblem p;
  p.grid = {hdi::core::make_uniform_grid(0, 1, n), narrow_y()};
  p.south = p.north = BoundaryKind::Symmetry;
  p.set_uniform_bearing_number(0.0, 0.0);
  p.sigma = sigma, p.dt = dt;
  return p;
}
void set_plate_film(ReynoldsProblem& p, double H) {
  Field2D h(p.grid.nx(), p.grid.ny(), H);
  p.film = film_from_nodes(p.grid, h);
}
}  // namespace

TEST_CASE("squeeze film between parallel plates has the low- and high-sigma limits", "[airbearing][reynolds][transient]") {
  SECTION("low sigma: the incompressible squeeze load") {
    const double sigma = 1e-3, V = 0.1, dt = 1e-3;
    auto p = plates(201, sigma, dt);
    std::vector<double> P(p.grid.nx() * p.grid.ny(), 1.0);
    double H = 1.0;
    for (int step = 0; step < 20; ++step) {  // settle into the quasi-steady squeeze
      p.mass_old.resize(P.size());
      for (std::size_t k = 0; k < P.size(); ++k) p.mass_old[k] = H * P[k];
      H -= V * dt;
      set_plate_film(p, H);
      SolverOptions opt;
      opt.method = SolverOptions::Method::Direct;
      opt.tolerance = 1e-10;
      REQUIRE(solve_reynolds(p, P, opt).converged());
    }
    ReynoldsOperator op(p);
    const double W = pressure_forces(op, P).total / 0.01;
    CHECK(W == Approx(sigma * V / (12 * H * H * H)).epsilon(1e-2));  // 1 % : backward Euler lag O(dt)
  }
  SECTION("high sigma: the gas is trapped and P H stays constant") {
    auto p = plates(201, 1e6, 0.01);
    std::vector<double> P(p.grid.nx() * p.grid.ny(), 1.0);
    double H = 1.0;
    for (int step = 0; step < 20; ++step) {
      p.mass_old.resize(P.size());
      for (std::size_t k = 0; k < P.size(); ++k) p.mass_old[k] = H * P[k];
      H -= 0.01;
      set_plate_film(p, H);
      SolverOptions opt;
      opt.method = SolverOptions::Method::Direct;
      opt.tolerance = 1e-10;
      REQUIRE(solve_reynolds(p, P, opt).converged());
    }
    const std::size_t mid = p.grid.nx() / 2 + p.grid.nx();
    CHECK(P[mid] * H == Approx(1.0).epsilon(1e-3));  // edge leakage reaches the centre only as sigma^-1/2
  }
}

namespace {
// A smooth transient: H = 1 + 0.3 sin(T) (1 - 0.5 X), Lambda = 2, sigma = 5, from T = 0 to 1; returns P(T=1).
std::vector<double> smooth_transient(double dt, TimeScheme scheme) {
  auto p = plates(41, 5.0, dt);
  p.set_uniform_bearing_number(2.0, 0.0);
  p.time_scheme = scheme;
  auto film = [&](double T) {
    Field2D h(p.grid.nx(), p.grid.ny());
    for (std::size_t j = 0; j < p.grid.ny(); ++j)
      for (std::size_t i = 0; i < p.grid.nx(); ++i) h(i, j) = 1 + 0.3 * std::sin(T) * (1 - 0.5 * p.grid.x[i]);
    return film_from_nodes(p.grid, h);
  };
  std::vector<double> P(p.grid.nx() * p.grid.ny(), 1.0), m_old, m_older;
  p.film = film(0.0);
  const int steps = static_cast<int>(std::lround(1.0 / dt));
  for (int s = 1; s <= steps; ++s) {
    std::vector<double> m(P.size());
    for (std::size_t k = 0; k < P.size(); ++k) m[k] = p.film.cell[k] * P[k];
    m_older = m_old.empty() ? m : m_old;
    m_old = m;
    p.mass_old = m_old;
    p.mass_older = m_older;
    p.time_scheme = (scheme == TimeScheme::Bdf2 && s == 1) ? TimeScheme::BackwardEuler : scheme;  // BDF2 starts with BE
    p.film = film(s * dt);
    SolverOptions opt;
    opt.method = SolverOptions::Method::Direct;
    opt.tolerance = 1e-10;
    REQUIRE(solve_reynolds(p, P, opt).converged());
  }
  return P;
}
double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}
}  // namespace

TEST_CASE("BDF2 is second order in the time step and backward Euler first order", "[airbearing][reynolds][transient]") {
  const auto ref = smooth_transient(1.0 / 1280, TimeScheme::Bdf2);
  const double b1 = max_diff(smooth_transient(0.05, TimeScheme::Bdf2), ref),
               b2 = max_diff(smooth_transient(0.025, TimeScheme::Bdf2), ref);
  const double e1 = max_diff(smooth_transient(0.05, TimeScheme::BackwardEuler), ref),
               e2 = max_diff(smooth_transient(0.025, TimeScheme::BackwardEuler), ref);
  INFO("BDF2 errors " << b1 << " " << b2 << "; BE errors " << e1 << " " << e2);
  CHECK(std::log2(b1 / b2) == Approx(2.0).margin(0.3));
  CHECK(std::log2(e1 / e2) == Approx(1.0).margin(0.2));
}

TEST_CASE("an invalid problem is reported as a status and not thrown", "[airbearing][reynolds]") {
  ReynoldsProblem p;
  p.grid = {hdi::core::make_uniform_grid(0, 1, 5), hdi::core::make_uniform_grid(0, 1, 5)};
  std::vector<double> P;
  auto rep = solve_reynolds(p, P);
  CHECK(rep.status == SolveReport::Status::Invalid);
  CHECK(rep.message.find("film.cell") != std::string::npos);
}

TEST_CASE("the Fukui-Kaneko flow rate matches the published closed-form values", "[airbearing][reynolds][slip]") {
  const double D[] = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100};
  const double Qp[] = {3.0496, 2.7111, 2.3023, 2.0327, 1.8082, 1.6018, 1.5384,
                       1.5941, 1.9883, 2.7638, 4.3905, 9.3617, 17.6847};
  FlowFactor fk(FlowModel::FukuiKaneko), table(FlowModel::FukuiKanekoTable);
  for (int i = 0; i < 13; ++i) {
    INFO("D = " << D[i]);
    CHECK(fukui_kaneko_qp_exact(D[i]) == Approx(Qp[i]).margin(6e-5));  // table given to 4-5 digits
    CHECK(fk.q(D[i]) * D[i] / 6 == Approx(Qp[i]).margin(6e-5));
    CHECK(table.q(D[i]) * D[i] / 6 == Approx(Qp[i]).margin(6e-5));
    double q, dq;  // the derivative agrees with a central difference
    fk.q_and_derivative(D[i], q, dq);
    CHECK(dq == Approx((fk.q(D[i] * 1.0001) - fk.q(D[i] * 0.9999)) / (D[i] * 2e-4)).epsilon(1e-4));
  }
  // The ends of the closed form's double-precision range, against the same closed form evaluated with 60 digits
  // (mpmath, a separate implementation, 2026-12-17): Qp(1e-5) = 6.85374155, Qp(1e7) = 1666667.673970. Beyond the
  // range it is refused, not extrapolated (at 1e-7 it is off by 2.7e-3, at 1e-8 by 2).
  CHECK(fukui_kaneko_qp_exact(1e-5) == Approx(6.85374155).epsilon(0).margin(1e-6));
  CHECK(fukui_kaneko_qp_exact(1e7) == Approx(1666667.673970).epsilon(0).margin(1e-5));
  for (double bad : {0.0, -1.0, 1e-6, 1e8, std::numeric_limits<double>::infinity(), std::nan("")})
    CHECK_THROWS_AS(fukui_kaneko_qp_exact(bad), hdi::ConfigError);
  // The solver's evaluation continues beyond its table by the asymptotes (physics.md): finite and growing like
  // -ln(D)/sqrt(pi) for small D, Qp - D/6 tending to the slip constant (1.0162 in physics.md) for large D.
  CHECK(std::isfinite(fk.q(1e-9)));
  CHECK(fk.q(1e-9) * 1e-9 / 6 - fk.q(1e-8) * 1e-8 / 6 == Approx(std::log(10.0) / std::sqrt(kPi)).epsilon(0).margin(1e-2));
  CHECK(fk.q(1e9) * 1e9 / 6 - 1e9 / 6 == Approx(1.0162).epsilon(0).margin(2e-2));
  CHECK(FlowFactor(FlowModel::FirstOrderSlip).q(0.5 * std::sqrt(kPi) / 0.1) == Approx(1.6));  // 1 + 6 Kn
  CHECK(FlowFactor(FlowModel::SecondOrderSlip).q(0.5 * std::sqrt(kPi) / 0.1) == Approx(1.66));
}

TEST_CASE("standard atmosphere properties follow the 1976 troposphere", "[airbearing][gas]") {
  auto sea = standard_atmosphere(0.0);
  CHECK(sea.pressure == Approx(101325.0));
  CHECK(sea.viscosity == Approx(1.458e-6 * std::pow(288.15, 1.5) / (288.15 + 110.4)));
  auto high = standard_atmosphere(3000.0);
  const double T = 288.15 - 19.5;
  CHECK(high.pressure == Approx(101325.0 * std::pow(T / 288.15, 5.25588)));
  CHECK(high.mean_free_path == Approx(65e-9 * (T / 288.15) * 101325.0 / high.pressure));
  CHECK_THROWS_AS(standard_atmosphere(20000.0), hdi::ConfigError);
}

TEST_CASE("drive air at an altitude: standard-atmosphere pressure, the drive's temperature", "[airbearing][gas]") {
  // at sea level and 25 C it is the standard air of use_standard_air
  const auto sea = drive_air(0.0, 25.0), std25 = standard_air_25c();
  CHECK(sea.pressure == Approx(std25.pressure));
  CHECK(sea.mean_free_path == Approx(std25.mean_free_path));
  CHECK(sea.viscosity == Approx(std25.viscosity).epsilon(1e-4));  // Sutherland's law gives the 1.8372e-5 Pa s
  // 3 km: 70.12 kPa (1976 standard atmosphere tables), whatever the drive's temperature
  const auto high = drive_air(3000.0, 25.0), hot = drive_air(3000.0, 60.0);
  CHECK(high.pressure == Approx(70121.0).epsilon(2e-4));
  CHECK(hot.pressure == high.pressure);
  // the mean free path goes as T / p, the viscosity rises with temperature and does not depend on pressure
  CHECK(high.mean_free_path == Approx(68.636e-9 * 101325.0 / 70121.0).epsilon(2e-4));
  CHECK(hot.mean_free_path / high.mean_free_path == Approx(333.15 / 298.15));
  CHECK(hot.viscosity > high.viscosity);
  CHECK(high.viscosity == sea.viscosity);
  CHECK_THROWS_AS(drive_air(20000.0), hdi::ConfigError);
  CHECK_THROWS_AS(drive_air(0.0, -300.0), hdi::ConfigError);
}

TEST_CASE("standard air at a temperature: 101325 Pa, Sutherland's viscosity, the kinetic mean free path",
          "[airbearing][gas]") {
  // Hand values: lambda = k T / (sqrt(2) pi d^2 p) with k = 1.380649e-23 J/K, d = 3.65e-10 m, p = 101325 Pa:
  // 298.15 K -> 4.11640e-21 / 5.99741e-14 = 68.636 nm (the reference's 68.635 nm, issue 19); Sutherland
  // 1.458e-6 T^1.5 / (T + 110.4): 1.8372e-5 Pa s at 25 C (the reference's figure), 1.99883e-5 Pa s at 60 C.
  const auto a = standard_air(25.0), b = standard_air(60.0);
  CHECK(a.pressure == 101325.0);
  CHECK(a.mean_free_path == Approx(68.636e-9).epsilon(2e-5));  // 5 digits of the hand value
  CHECK(a.viscosity == Approx(1.8372e-5).epsilon(3e-5));       // the 5 digits the reference prints
  CHECK(b.viscosity == Approx(1.99883e-5).epsilon(2e-5));
  CHECK(b.mean_free_path / a.mean_free_path == Approx(333.15 / 298.15).epsilon(1e-14));  // lambda ~ T at fixed p
  CHECK(standard_air_25c().mean_free_path == a.mean_free_path);
  CHECK_THROWS_AS(standard_air(-100.0), hdi::ConfigError);
}

TEST_CASE("the disk velocity field is a rigid rotation with the stated skew", "[airbearing][bearing]") {
  DiskMotion m{1000.0, 0.027, 0.1, 0.4e-3, 0.35e-3};
  auto u = m.velocity(0.4e-3, 0.35e-3);
  CHECK(u.x == Approx(1000 * 0.027 * std::cos(0.1)));
  CHECK(u.y == Approx(-1000 * 0.027 * std::sin(0.1)));  // positive skew: toward the inner edge
  // |U| grows linearly with the distance from the spindle: a point 1 mm further out along the radius
  const double rx = std::sin(0.1), ry = std::cos(0.1);  // unit vector from the spindle to the reference point
  auto v = m.velocity(0.4e-3 + 1e-3 * rx, 0.35e-3 + 1e-3 * ry);
  CHECK(std::hypot(v.x, v.y) == Approx(1000 * 0.028));
}

TEST_CASE("a symmetric slider at zero skew with uniform disk speed carries no roll moment",
          "[airbearing][reynolds][symmetry]") {
  const double L = 1e-3, W = 0.8e-3;
  auto g = hdi::test::bare_slider(L, W, 2e-6);
  g.rails.push_back(hdi::test::rect_rail(0.05e-3, 0.05e-3, 0.9e-3, 0.2e-3, 0.0));
  g.rails.push_back(hdi::test::rect_rail(0.05e-3, 0.6e-3, 0.9e-3, 0.75e-3, 0.0));
  g.rails.push_back(hdi::test::rect_rail(0.8e-3, 0.33e-3, 0.98e-3, 0.47e-3, 0.0));
  g.crown = 10e-9;
  SurfaceModel surface(g);
  Grid2D grid{hdi::core::make_uniform_grid(0, L, 81), hdi::core::make_uniform_grid(0, W, 65)};
  auto gg = build_grid_geometry(surface, grid);
  DiskMotion m{10.0 / 1000.0, 1000.0, 0.0, L / 2, W / 2};  // 10 m/s at a 1 km radius: uniform to 1e-6
  Attitude att{20e-9, 100e-6, 0.0};
  auto p = make_bearing_problem(gg, g, att, m, GasParams{}, FlowModel::FukuiKaneko, att.hm);
  std::vector<double> P;
  SolverOptions opt;
  opt.tolerance = 1e-10;
  REQUIRE(solve_reynolds(p, P, opt).converged());
  ReynoldsOperator op(p);
  auto f = pressure_forces(op, P);
  CHECK(f.total > 0);
  const double roll = f.moment_about(0, W / 2 / L, 1);
  CHECK(std::abs(roll) < 1e-6 * f.positive * (W / L));  // mirror symmetry, broken only by the 1e-6 speed gradient
  double asym = 0;
  for (std::size_t j = 0; j < 65; ++j)
    for (std::size_t i = 0; i < 81; ++i) asym = std::max(asym, std::abs(P[i + 81 * j] - P[i + 81 * (64 - j)]));
  CHECK(asym < 1e-5);
}

TEST_CASE("plane Couette shear and flow match the closed forms between parallel plates", "[airbearing][reynolds]") {
  // Parallel plates (H = 1), continuum, P = 1 everywhere is the exact solution; shear -Lambda / 6 (= -mu U / h in
  // units of pa hm / L) and mass flow Lambda H / 2 per unit width ... times the face length.
  ReynoldsProblem p;
  p.grid = {hdi::core::make_uniform_grid(0, 1, 11), hdi::core::make_uniform_grid(0, 0.5, 6)};
  Field2D h(11, 6, 1.0);
  p.film = film_from_nodes(p.grid, h);
  p.set_uniform_bearing_number(12.0, 0.0);
  p.flow = FlowFactor(FlowModel::Continuum);
  p.D0 = 1e9;  // continuum: Kn -> 0 in the shear's slip correction
  std::vector<double> P;
  SolverOptions opt;
  opt.method = SolverOptions::Method::Direct;
  REQUIRE(solve_reynolds(p, P, opt).converged());
  ReynoldsOperator op(p);
  auto f = flow_fields(op, P);
  for (double c : f.couette_x) CHECK(c == Approx(-2.0).epsilon(1e-8));  // slip term 2 Kn ~ 2e-9 remains
  for (double q : f.poiseuille_x) CHECK(q == Approx(0.0).margin(1e-9));
  CHECK(f.shear_force_x == Approx(-2.0 * 0.5).epsilon(1e-8));  // times the bearing area 1 x 0.5
  // interior east faces carry Lambda P H = 12 per unit width (ds = 0.1 there)
  CHECK(f.east_flow[3 + 10 * 2] == Approx(12.0 * 0.1).epsilon(1e-9));
}

TEST_CASE("slider drag between parallel plates: Couette mu U / (h + 2 lambda) and the gradient's (h / 2) dp/dx",
          "[airbearing][reynolds]") {
  // Normalized (units pa hm L): Couette Lambda / (6 H (1 + 2 Kn)) per unit area, Kn = (sqrt(pi) / 2) / (D0 P H);
  // pressure gradient +(H / 2) dP/dX (shear plus the push on inclines, by parts). Bearing 1 x 0.5, H = 2,
  // Lambda_x = 12, Lambda_y = 3, on a given pressure field.
  ReynoldsProblem p;
  p.grid = {hdi::core::make_uniform_grid(0, 1, 11), hdi::core::make_uniform_grid(0, 0.5, 6)};
  Field2D h(11, 6, 2.0);
  p.film = film_from_nodes(p.grid, h);
  p.set_uniform_bearing_number(12.0, 3.0);
  const double A = 0.5;
  SECTION("continuum, uniform pressure: mu U A / h") {
    p.flow = FlowFactor(FlowModel::Continuum);
    p.D0 = 1e12;  // Kn -> 0: the slip form of the shear tends to mu U / h
    ReynoldsOperator op(p);
    const auto d = slider_drag(op, std::vector<double>(66, 1.0));
    CHECK(d.x == Approx(12.0 / (6 * 2.0) * A).epsilon(1e-10));
    CHECK(d.y == Approx(3.0 / (6 * 2.0) * A).epsilon(1e-10));
  }
  SECTION("first-order slip, Kn = 1 at P = 1: the drag falls by 1 + 2 Kn = 3") {
    p.flow = FlowFactor(FlowModel::FirstOrderSlip);
    p.D0 = 0.5 * std::sqrt(std::acos(-1.0)) / 2.0;  // Kn = 1 at P = 1, H = 2
    ReynoldsOperator op(p);
    const auto d = slider_drag(op, std::vector<double>(66, 1.0));
    CHECK(d.x == Approx(12.0 / (6 * 2.0 * 3.0) * A).epsilon(1e-12));
    CHECK(d.y == Approx(3.0 / (6 * 2.0 * 3.0) * A).epsilon(1e-12));
  }
  SECTION("a linear pressure adds (H / 2) grad P per unit area") {
    p.flow = FlowFactor(FlowModel::Continuum);
    p.D0 = 1e12;
    ReynoldsOperator op(p);
    std::vector<double> P(66);
    for (std::size_t j = 0; j < 6; ++j)
      for (std::size_t i = 0; i < 11; ++i) P[i + 11 * j] = 1 + 0.5 * p.grid.x[i] + 2 * p.grid.y[j];
    const auto d = slider_drag(op, P);
    CHECK(d.x == Approx((12.0 / 12.0 + 0.5 * 2.0 * 0.5) * A).epsilon(1e-10));
    CHECK(d.y == Approx((3.0 / 12.0 + 0.5 * 2.0 * 2.0) * A).epsilon(1e-10));
  }
  SECTION("the reference's drag: slip with the ambient mean free path, whatever the pressure, times sigma") {
    // Kn_a = 1 at H = 2; under P = 4 the local Kn is 1/4 (consistent: 1 + 2 Kn = 1.5), the ambient one stays 1
    // (reference: 1 + 2 sigma Kn_a = 3 for full accommodation, 5 for sigma = (2 - 2/3) / (2/3) = 2).
    p.flow = FlowFactor(FlowModel::FirstOrderSlip);
    p.D0 = 0.5 * std::sqrt(std::acos(-1.0)) / 2.0;
    ReynoldsOperator op(p);
    const std::vector<double> P(66, 4.0);
    const auto c = slider_drag(op, P);
    CHECK(c.x == Approx(12.0 / (6 * 2.0 * 1.5) * A).epsilon(1e-12));
    const auto r1 = slider_drag(op, P, {DragModel::Reference, 1.0});
    CHECK(r1.x == Approx(12.0 / (6 * 2.0 * 3.0) * A).epsilon(1e-12));
    CHECK(r1.y == Approx(3.0 / (6 * 2.0 * 3.0) * A).epsilon(1e-12));
    const auto r2 = slider_drag(op, P, {DragModel::Reference, 2.0});
    CHECK(r2.x == Approx(12.0 / (6 * 2.0 * 5.0) * A).epsilon(1e-12));
    CHECK_THROWS_AS(slider_drag(op, P, {DragModel::Reference, -1.0}), hdi::ConfigError);
  }
  SECTION("the reference's drag takes the shear's -(H / 2) grad P and leaves the push out") {
    p.flow = FlowFactor(FlowModel::Continuum);
    p.D0 = 1e12;
    ReynoldsOperator op(p);
    std::vector<double> P(66);
    for (std::size_t j = 0; j < 6; ++j)
      for (std::size_t i = 0; i < 11; ++i) P[i + 11 * j] = 1 + 0.5 * p.grid.x[i] + 2 * p.grid.y[j];
    const auto d = slider_drag(op, P, {DragModel::Reference, 1.0});
    CHECK(d.x == Approx((12.0 / 12.0 - 0.5 * 2.0 * 0.5) * A).epsilon(1e-10));
    CHECK(d.y == Approx((3.0 / 12.0 - 0.5 * 2.0 * 2.0) * A).epsilon(1e-10));
  }
}

TEST_CASE("the film's in-plane force on a wedge: Couette drag plus the pressure's push on the incline",
          "[airbearing][reynolds]") {
  // Infinitely wide wedge H = 1 + k (1 - X), continuum, P = 1 at both ends. The slider feels the Couette shear
  // (Lambda / 6) ln(1 + k) / k, its Poiseuille shear -integral (H / 2) P' and the pressure on its incline,
  // -integral (P - 1) H' = k W; by parts integral H P' = k W, so in all (Lambda / 6) ln(1 + k) / k + k W / 2.
  // Incompressible limit (Lambda -> 0), k = 1: W / Lambda = 0.026481 (physics.md).
  const double k = 1.0, lambda = 1e-3;
  auto p = wide_problem(te_clustered(801), wedge(k), lambda, FlowModel::Continuum, 1e12);  // Kn -> 0
  std::vector<double> P;
  SolverOptions opt;
  opt.method = SolverOptions::Method::Direct;
  opt.tolerance = 1e-12;
  REQUIRE(solve_reynolds(p, P, opt).converged());
  ReynoldsOperator op(p);
  const double width = p.grid.y.back() - p.grid.y.front();
  const double W = pressure_forces(op, P).total / width;
  const double drag = slider_drag(op, P).x / width;
  CHECK(drag == Approx(lambda / 6 * std::log(1 + k) / k + k * W / 2).epsilon(1e-4));   // the same solution's load
  CHECK(drag == Approx(lambda / 6 * std::log(1 + k) / k + k * 0.026481 * lambda / 2).epsilon(5e-4));  // analytic
  CHECK(std::abs(slider_drag(op, P).y) < 1e-12);
  // The reference's drag is the shear alone: Couette minus integral (H / 2) P' = (Lambda / 6) ln(1 + k) / k - k W / 2.
  const double ref = slider_drag(op, P, {DragModel::Reference, 1.0}).x / width;
  CHECK(ref == Approx(lambda / 6 * std::log(1 + k) / k - k * W / 2).epsilon(1e-4));
}

TEST_CASE("whole-field functions, moment indices, tables and steady options refuse what they cannot use",
          "[airbearing][reynolds][errors]") {
  const PadBearing pad(17);
  const auto& sl = pad.sl;
  const auto& gg = pad.gg;
  const auto& surface = pad.surface;
  const auto& grid = pad.grid;
  const auto& m = pad.m;
  const auto& att = pad.att;
  const ReynoldsOperator& op = pad.op;
  const std::vector<double> short_P(10, 1.0), empty;
  std::vector<double> R, P(17 * 17, 1.0);
  CHECK_THROWS_AS(op.residual(empty, R), hdi::ConfigError);
  CHECK_THROWS_AS(op.residual(P, R, short_P), hdi::ConfigError);  // a source of the wrong size
  CHECK_THROWS_AS(pressure_forces(op, short_P), hdi::ConfigError);
  CHECK_THROWS_AS(slider_drag(op, empty), hdi::ConfigError);
  CHECK_THROWS_AS(flow_fields(op, short_P), hdi::ConfigError);
  CHECK_THROWS_AS(op.boundary_outflow(short_P), hdi::ConfigError);
  CHECK_THROWS_AS(op.relax_lines(P, 2, {}), hdi::ConfigError);
  CHECK_NOTHROW(pressure_forces(op, P));
  // moments exist for orders i + j + k <= 3 only
  CHECK_THROWS_AS(CellMoments::index(4, 0, 0), hdi::ConfigError);
  CHECK_THROWS_AS(CellMoments::index(3, 3, 3), hdi::ConfigError);
  CHECK_THROWS_AS(FaceMoments::index(5, 0), hdi::ConfigError);
  CHECK_THROWS_AS(gg.cells[0].mean_h(4, att, sl.length, sl.width), hdi::ConfigError);
  CHECK(CellMoments::index(0, 0, 0) != CellMoments::index(1, 1, 1));
  CHECK_THROWS_AS(surface.face_moments_x(std::nan(""), 0, 1e-4), hdi::ConfigError);
  CHECK_THROWS_AS(surface.min_spacing({std::nan(""), 0, 0}), hdi::ConfigError);
  CHECK_THROWS_AS(build_grid_geometry(surface, Grid2D{}), hdi::ConfigError);
  // look-ups at NaN: an error, or NaN out for the solver's flow factor (no index computed from NaN)
  WallProfile w;
  w.distance = {0, 1e-6}, w.recess = {0, 1e-7};
  CHECK(w.at(0.5e-6) == Approx(0.5e-7));
  CHECK_THROWS_AS(w.at(std::nan("")), hdi::ConfigError);
  CHECK_THROWS_AS(WallProfile{}.at(0), hdi::ConfigError);
  CHECK(std::isnan(FlowFactor(FlowModel::FukuiKaneko).q(std::nan(""))));
  CHECK(std::isnan(FlowFactor(FlowModel::FukuiKanekoTable).q(std::nan(""))));
  // steady options
  SteadyOptions so;
  CHECK(so.validate().empty());
  so.step_hm = 0;
  CHECK_FALSE(so.validate().empty());
  SteadySolver solver(gg, sl, m, GasParams{}, FlowFactor(FlowModel::Continuum), ConvectionScheme::PowerLaw);
  SuspensionLoad load;
  load.force = 1e-3, load.x = 0.65e-3, load.y = 0.5e-3;
  auto rep = solver.solve(att, load, so);
  CHECK_FALSE(rep.converged());
  CHECK(rep.message.find("step_hm") != std::string::npos);
  CHECK_THROWS_AS(solver.stiffness(att, load, {}, so), hdi::ConfigError);
  rep = solver.solve({std::nan(""), 0, 0}, load, SteadyOptions{});
  CHECK_FALSE(rep.converged());
  CHECK(rep.message.find("not finite") != std::string::npos);
  SuspensionLoad bad = load;
  bad.x = std::nan("");  // reaches the contact model unchecked otherwise
  rep = solver.solve(att, bad, SteadyOptions{});
  CHECK_FALSE(rep.converged());
  CHECK(rep.message.find("load point x") != std::string::npos);
  // the picture needs a slider with a size
  CHECK_THROWS_AS(pressure_svg(SliderGeometry{}, grid, P), hdi::ConfigError);
}

TEST_CASE("air, flow-factor and film settings that are not finite and positive are refused", "[airbearing][gas][errors]") {
  CHECK_THROWS_AS(standard_atmosphere(0.0, -1.0), hdi::ConfigError);
  CHECK_THROWS_AS(standard_atmosphere(0.0, std::nan("")), hdi::ConfigError);
  CHECK(standard_atmosphere(0.0, 65e-9).mean_free_path == Approx(65e-9));
  CHECK_THROWS_AS(FlowFactor(FlowModel::FirstOrderSlip, {}, std::numeric_limits<double>::infinity()), hdi::ConfigError);
  CHECK_THROWS_AS(FlowFactor(FlowModel::Polynomial, {1.0, std::nan("")}), hdi::ConfigError);
  FilmField f;
  f.cell = {1.0};
  CHECK_THROWS_AS(clamp_film(f, std::numeric_limits<double>::infinity()), hdi::ConfigError);
  ReynoldsProblem p;
  const Grid2D g{hdi::core::make_uniform_grid(0, 1e-3, 5), hdi::core::make_uniform_grid(0, 1e-3, 5)};
  const DiskMotion m{1000, 0.02, 0, 0.5e-3, 0.5e-3};
  CHECK_THROWS_AS(set_bearing_numbers(p, g, m, GasParams{}, 0.0, 1e-3), hdi::ConfigError);
  CHECK_THROWS_AS(set_bearing_numbers(p, g, m, GasParams{0.0, 65e-9, 1.8e-5}, 10e-9, 1e-3), hdi::ConfigError);
  CHECK_NOTHROW(set_bearing_numbers(p, g, m, GasParams{}, 10e-9, 1e-3));
}

TEST_CASE("a requested interruption stops the Reynolds solvers and the grid geometry, which work again once cleared",
          "[airbearing][reynolds][interrupt]") {
  struct Guard {  // a later test must not inherit a pending request, however this one ends
    ~Guard() { hdi::core::clear_interrupt(); }
  } guard;
  const auto p = wide_problem(te_clustered(201), wedge(1.0), 10.0, FlowModel::Continuum, 1.0);
  for (auto method : {SolverOptions::Method::Multigrid, SolverOptions::Method::Direct}) {
    SolverOptions opt;
    opt.method = method;
    opt.tolerance = 1e-10;
    std::vector<double> P;
    hdi::core::request_interrupt();
    CHECK_THROWS_AS(solve_reynolds(p, P, opt), hdi::core::Interrupted);
    hdi::core::clear_interrupt();
    P.clear();
    const auto rep = solve_reynolds(p, P, opt);
    CHECK(rep.converged());
  }
  const SurfaceModel surface(read_rail_file(hdi::test::tfc3_rail()).geometry);
  const Grid2D grid{hdi::core::make_uniform_grid(0.0, 0.85e-3, 129), hdi::core::make_uniform_grid(0.0, 0.7e-3, 129)};
  hdi::core::request_interrupt();
  CHECK_THROWS_AS(build_grid_geometry(surface, grid), hdi::core::Interrupted);
  hdi::core::clear_interrupt();
  CHECK(build_grid_geometry(surface, grid).cells.size() == 129u * 129u);
}
