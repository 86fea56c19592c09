#include <catch2/catch.hpp>
#include <cmath>

#include "hdi/airbearing/steady.hpp"
#include "hdi/core/error.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;

namespace {
// A symmetric three-pad slider (two side rails, a centre trailing pad), zero skew, uniform disk speed.
struct Fixture {
  SliderGeometry g;
  std::unique_ptr<SurfaceModel> surface;
  GridGeometry gg;
  Fixture() {
    const double L = 1e-3, W = 0.8e-3;
    g = hdi::test::bare_slider(L, W, 2e-6);
    g.rails.push_back(hdi::test::rect_rail(0.05e-3, 0.05e-3, 0.9e-3, 0.2e-3, 0.0));
    g.rails.push_back(hdi::test::rect_rail(0.05e-3, 0.6e-3, 0.9e-3, 0.75e-3, 0.0));
    g.rails.push_back(hdi::test::rect_rail(0.8e-3, 0.33e-3, 0.98e-3, 0.47e-3, 0.0));
    surface = std::make_unique<SurfaceModel>(g);
    gg = build_grid_geometry(*surface, {hdi::core::make_uniform_grid(0, L, 65), hdi::core::make_uniform_grid(0, W, 49)});
  }
  /// 1 g near the pads' natural centre of pressure, no torques; a planar balance (the load point in the ABS plane,
  /// no drag moment) unless a test raises it.
  SuspensionLoad load() const {
    SuspensionLoad l;
    l.pivot_height = 0;
    l.force = 1.0 * 9.80665e-3;
    l.x = 0.62e-3, l.y = g.width / 2;
    return l;
  }
  SteadySolver solver() const {
    DiskMotion m{10.0 / 1000.0, 1000.0, 0.0, g.length / 2, g.width / 2};  // 10 m/s, uniform to 1e-6
    return SteadySolver(gg, g, m, GasParams{}, FlowFactor(FlowModel::FukuiKaneko));
  }
};
/// Change of the spacing at the load point between two attitudes, from the surface model.
double surface_spacing_change(const SurfaceModel& s, const Attitude& from, const Attitude& to, const SuspensionLoad& l) {
  return s.spacing(to, l.x, l.y) - s.spacing(from, l.x, l.y);
}
}  // namespace

TEST_CASE("a solved attitude carries the load and re-running it at fixed attitude reproduces the load",
          "[airbearing][steady]") {
  Fixture f;
  auto solver = f.solver();
  auto load = f.load();
  SteadyOptions opt;
  opt.load_tolerance = 1e-5;
  auto rep = solver.solve({20e-9, 100e-6, 0.0}, load, opt);
  INFO(rep.message);
  REQUIRE(rep.converged());
  std::vector<double> P;
  auto again = solver.loads_at(rep.attitude, load, P, opt.reynolds);
  REQUIRE(again.ok);
  CHECK(again.force == Approx(load.force).epsilon(2e-5));         // tolerance 1e-5 of F plus the Reynolds residual
  CHECK(std::abs(again.moment_x) < 2e-5 * load.force * f.g.length);
  // symmetric slider at zero skew and uniform speed: zero roll (and no roll moment)
  CHECK(std::abs(rep.attitude.roll) < 0.05e-6);
  CHECK(rep.attitude.hm > 0);
  CHECK(rep.attitude.pitch > 0);
}

TEST_CASE("a symmetric slider started rolled either way comes back to zero roll", "[airbearing][steady]") {
  Fixture f;
  auto solver = f.solver();
  auto load = f.load();
  SteadyOptions opt;
  opt.load_tolerance = 1e-5;
  for (double roll0 : {30e-6, -30e-6}) {
    auto rep = solver.solve({20e-9, 100e-6, roll0}, load, opt);
    INFO("initial roll " << roll0 << ": " << rep.message);
    REQUIRE(rep.converged());
    CHECK(std::abs(rep.attitude.roll) < 0.05e-6);
    CHECK(std::abs(rep.loads.moment_y) < 2e-5 * load.force * f.g.width);
  }
}

TEST_CASE("a pitch torque moves the force centre aft of the load point by torque over load", "[airbearing][steady]") {
  Fixture f;
  auto solver = f.solver();
  auto load = f.load();
  load.pitch_torque = 0.3e-6;
  SteadyOptions opt;
  opt.load_tolerance = 1e-5;
  auto rep = solver.solve({20e-9, 100e-6, 0.0}, load, opt);
  REQUIRE(rep.converged());
  CHECK(rep.loads.xc - load.x == Approx(load.pitch_torque / load.force).epsilon(1e-3));
}

TEST_CASE("stiffness signs are those of a stable bearing and agree with a halved step", "[airbearing][steady]") {
  Fixture f;
  auto solver = f.solver();
  auto load = f.load();
  SteadyOptions opt;
  opt.load_tolerance = 1e-6;
  auto rep = solver.solve({20e-9, 100e-6, 0.0}, load, opt);
  REQUIRE(rep.converged());
  auto K = solver.stiffness(rep.attitude, load, solver.last_pressure(), opt);
  SteadyOptions half = opt;
  half.step_hm /= 2, half.step_angle /= 2;
  auto K2 = solver.stiffness(rep.attitude, load, solver.last_pressure(), half);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(K[i][i] > 0);
    for (std::size_t j = 0; j < 3; ++j)
      CHECK(K[i][j] == Approx(K2[i][j]).margin(1e-3 * std::abs(K[i][i])));  // central differences: O(step^2)
  }
  CHECK(std::abs(K[0][2]) < 1e-3 * K[0][0]);  // symmetric slider: roll does not change the load
}

TEST_CASE("the stiffness predicts the loads of a combined move about the load point", "[airbearing][steady]") {
  // Independent of how stiffness() takes its differences: move the slider by a small translation toward the disk
  // and small rotations about an off-centre load point all at once, solve the Reynolds equation at the moved
  // attitudes, and compare the change of the loads with K times the move. A wrong sign, unit or pivot in any
  // column (e.g. turning about the slider centre) misses by far more than the tolerance.
  Fixture f;
  const auto& g = f.g;
  DiskMotion m{10.0 / 1000.0, 1000.0, 10.0 * 3.14159265358979 / 180, g.length / 2, g.width / 2};  // 10 m/s, skewed
  SteadySolver solver(f.gg, g, m, GasParams{}, FlowFactor(FlowModel::FukuiKaneko));
  auto load = f.load();
  load.y = 0.47e-3;                         // off the centre line: rolling about it moves the spacing at the centre
  const Attitude a{15e-9, 90e-6, 3e-6};     // any attitude with the slider flying
  SteadyOptions opt;
  opt.reynolds.tolerance = 1e-10;
  std::vector<double> P;
  REQUIRE(solver.loads_at(a, load, P, opt.reynolds).ok);
  const auto K = solver.stiffness(a, load, P, opt);
  const double ds = 0.1e-9, dp = 1.0e-6, dr = 2.0e-6;  // toward the disk; pitch; roll
  auto moved = [&](double sign) {
    Attitude b = a;
    b.pitch += sign * dp, b.roll += sign * dr;
    // keep the load point's spacing, less the translation: h = hm + pitch (L - x) + roll (W/2 - y) on the flat
    b.hm += -sign * ds - sign * dp * (g.length - load.x) - sign * dr * (g.width / 2 - load.y);
    return b;
  };
  const Attitude up = moved(1), down = moved(-1);
  // the kinematics against the surface model's own spacing
  CHECK(surface_spacing_change(*f.surface, a, up, load) == Approx(-ds).epsilon(0).margin(1e-15));
  std::vector<double> P1 = P, P2 = P;
  const auto bu = solver.loads_at(up, load, P1, opt.reynolds), bd = solver.loads_at(down, load, P2, opt.reynolds);
  REQUIRE(bu.ok);
  REQUIRE(bd.ok);
  const double move[3] = {ds * 1e9, dp * 1e6, dr * 1e6};  // nm toward the disk, urad, urad
  const double change[3] = {(bu.total_force() - bd.total_force()) / 2 / 9.80665e-3,
                            (bu.total_moment_x() - bd.total_moment_x()) / 2 / 1e-6,
                            (bu.total_moment_y() - bd.total_moment_y()) / 2 / 1e-6};
  for (std::size_t i = 0; i < 3; ++i) {
    double predicted = 0, scale = 0;
    for (std::size_t j = 0; j < 3; ++j) predicted += K[i][j] * move[j], scale += std::abs(K[i][j] * move[j]);
    INFO("row " << i << ": K move " << predicted << ", solved change " << change[i]);
    CHECK(change[i] == Approx(predicted).margin(0.01 * scale));
  }
}

TEST_CASE("a load the bearing cannot carry ends with a failed status and a message", "[airbearing][steady]") {
  Fixture f;
  auto solver = f.solver();
  auto load = f.load();
  load.force = 50.0 * 9.80665e-3;  // 50 g on a 1 mm slider at 10 m/s
  SteadyOptions opt;
  opt.max_iterations = 15;
  auto rep = solver.solve({20e-9, 100e-6, 0.0}, load, opt);
  CHECK_FALSE(rep.converged());
  CHECK_FALSE(rep.message.empty());
}

TEST_CASE("an extra load model that returns no load leaves the attitude solution bit for bit unchanged",
          "[airbearing][steady][contact]") {
  Fixture f;
  auto load = f.load();
  SteadyOptions opt;
  opt.load_tolerance = 1e-5;
  auto plain = f.solver().solve({20e-9, 100e-6, 0.0}, load, opt);
  REQUIRE(plain.converged());
  auto hooked_solver = f.solver();
  int calls = 0;
  hooked_solver.set_extra_loads([&](const Attitude&, const SuspensionLoad&) {
    ++calls;
    return ExtraLoads{};
  }, ExtraLoadSettings{false});
  auto hooked = hooked_solver.solve({20e-9, 100e-6, 0.0}, load, opt);
  REQUIRE(hooked.converged());
  CHECK(calls == hooked.reynolds_solves);
  CHECK(hooked.attitude.hm == plain.attitude.hm);
  CHECK(hooked.attitude.pitch == plain.attitude.pitch);
  CHECK(hooked.attitude.roll == plain.attitude.roll);
  CHECK(hooked.iterations == plain.iterations);
}

TEST_CASE("extra loads enter the balance with the air bearing's signs", "[airbearing][steady][contact]") {
  Fixture f;
  auto load = f.load();
  SteadyOptions opt;
  opt.load_tolerance = 1e-6;
  auto solver = f.solver();
  // a constant upward force of a quarter of the load acting at the load point: the air bearing carries 3/4
  solver.set_extra_loads([&](const Attitude&, const SuspensionLoad& l) {
    ExtraLoads e;
    e.contact_force = 0.25 * l.force;
    return e;
  });
  auto rep = solver.solve({20e-9, 100e-6, 0.0}, load, opt);
  REQUIRE(rep.converged());
  CHECK(rep.loads.force == Approx(0.75 * load.force).epsilon(3e-6));  // tolerance 1e-6 of F plus the Reynolds residual
  CHECK(rep.loads.total_force() == Approx(load.force).epsilon(3e-6));
  CHECK(std::abs(rep.loads.moment_x) < 3e-6 * load.force * f.g.length);
}

TEST_CASE("clamp_film raises cell and face films below the floor and reports how many", "[airbearing][contact]") {
  FilmField film;
  film.cell = {-1.0, 0.05, 2.0};
  film.east_h = {0.0, 3.0};
  film.east_h3 = {-0.5, 27.0};
  film.north_h = {0.2};
  film.north_h3 = {0.0001};
  CHECK(clamp_film(film, 0.1) == 5);
  CHECK(film.cell == std::vector<double>{0.1, 0.1, 2.0});
  CHECK(film.east_h == std::vector<double>{0.1, 3.0});
  CHECK(film.east_h3[0] == Approx(1e-3));
  CHECK(film.east_h3[1] == 27.0);
  CHECK(film.north_h3[0] == Approx(1e-3));
  CHECK_THROWS_AS(clamp_film(film, 0.0), hdi::ConfigError);
}

TEST_CASE("with suspension stiffness the torques follow the static attitudes (PSA and RSA)", "[airbearing][steady]") {
  Fixture f;
  auto solver = f.solver();
  auto load = f.load();
  load.use_stiffness = true;
  load.pitch_stiffness = 2e-5, load.roll_stiffness = 2e-5;  // N m / rad, a typical gimbal
  load.pitch_static = 2e-3, load.roll_static = 0.1e-3;      // PSA 2 mrad, RSA 0.1 mrad
  load.pitch_torque = 5e-6;                                  // ignored in stiffness mode
  SteadyOptions opt;
  opt.load_tolerance = 1e-5;
  auto rep = solver.solve({20e-9, 100e-6, 0.0}, load, opt);
  INFO(rep.message);
  REQUIRE(rep.converged());
  const auto& a = rep.attitude;
  // equilibrium: Mx = k_p (PSA - pitch), My = k_r (RSA - roll), within the load tolerance (F L)
  const double tol = 2e-5 * load.force * f.g.length;
  CHECK(std::abs(rep.loads.moment_x - load.pitch_stiffness * (load.pitch_static - a.pitch)) < tol);
  CHECK(std::abs(rep.loads.moment_y - load.roll_stiffness * (load.roll_static - a.roll)) < tol);
  // the static roll makes the slider roll up (inner edge higher) although the slider is symmetric
  CHECK(a.roll > 0);
  CHECK(rep.loads.force == Approx(load.force).epsilon(2e-5));
}

TEST_CASE("a handed-over Jacobian saves solves and a wrong one is replaced", "[airbearing][steady]") {
  Fixture f;
  auto solver = f.solver();
  auto load = f.load();
  SteadyOptions opt;
  opt.load_tolerance = 1e-5;
  const auto first = solver.solve({20e-9, 100e-6, 0.0}, load, opt);
  REQUIRE(first.converged());
  REQUIRE(first.jacobian.size() == 9);
  const Attitude near{first.attitude.hm * 1.05, first.attitude.pitch * 1.05, 0.0};
  const auto plain = solver.solve(near, load, opt);
  SteadyOptions with = opt;
  with.initial_jacobian = first.jacobian;
  const auto reused = solver.solve(near, load, with);
  REQUIRE(plain.converged());
  REQUIRE(reused.converged());
  CHECK(reused.attitude.hm == Approx(plain.attitude.hm).epsilon(1e-4));
  CHECK(reused.attitude.pitch == Approx(plain.attitude.pitch).epsilon(1e-4));
  INFO("plain " << plain.reynolds_solves << " solves, " << plain.cycles << " V-cycles; reused " << reused.reynolds_solves
                 << " solves, " << reused.cycles << " V-cycles");
  CHECK(reused.cycles < plain.cycles);
  // a Jacobian of the wrong sign cannot reduce the imbalance: finite differences take over and the solve converges
  SteadyOptions wrong = opt;
  wrong.initial_jacobian = first.jacobian;
  for (double& v : wrong.initial_jacobian) v = -v;
  const auto recovered = solver.solve(near, load, wrong);
  INFO(recovered.message);
  REQUIRE(recovered.converged());
  CHECK(recovered.attitude.hm == Approx(plain.attitude.hm).epsilon(1e-4));
}

TEST_CASE("the air drag about a raised load point acts as a pitch-down torque of pivot height times drag",
          "[airbearing][steady]") {
  // Statics: the film's shear D along the disk motion acts in the ABS, z0 below the load point, so about that point it
  // is a moment z0 D in the sense of the aft pressure's (nose down). The same attitude must then come from a planar
  // balance (z0 = 0) with the static torque lowered by z0 D.
  Fixture f;
  auto solver = f.solver();
  SteadyOptions opt;
  opt.load_tolerance = 1e-6;
  auto planar = f.load();
  auto raised = f.load();
  raised.pivot_height = 0.3e-3;
  auto rp = solver.solve({20e-9, 100e-6, 0.0}, planar, opt);
  auto rr = solver.solve({20e-9, 100e-6, 0.0}, raised, opt);
  REQUIRE(rp.converged());
  REQUIRE(rr.converged());
  const auto& b = rr.loads;
  CHECK(b.drag_x > 0);                                          // the disk drags the slider toward the trailing edge
  CHECK(std::abs(b.drag_y) < 1e-6 * b.drag_x);                  // zero skew, symmetric slider
  CHECK(b.moment_x + b.shear_moment_x == Approx(0.0).margin(2e-6 * planar.force * f.g.length));
  CHECK(rr.attitude.pitch < rp.attitude.pitch);                 // nose down
  auto equivalent = planar;
  equivalent.pitch_torque = -0.3e-3 * b.drag_x;
  auto re = solver.solve({20e-9, 100e-6, 0.0}, equivalent, opt);
  REQUIRE(re.converged());
  CHECK(re.attitude.hm == Approx(rr.attitude.hm).epsilon(1e-4));
  CHECK(re.attitude.pitch == Approx(rr.attitude.pitch).epsilon(1e-4));
}

TEST_CASE("between parallel plates the drag is mu U A / (h + 2 lambda) and its moment the pivot height times it",
          "[airbearing][steady]") {
  // A flat slider without rails at zero pitch and roll over a disk moving at 10 m/s: P = 1 everywhere, so the film
  // carries only Couette shear, mu U / (h + 2 lambda) per unit area with the slip form, and no load. The pivot
  // height 0.25 mm turns the drag into a pitch moment z0 D; the slider's length and width enter through A only.
  const double L = 1.2e-3, W = 0.9e-3, h = 50e-9, z0 = 0.25e-3;
  auto g = hdi::test::bare_slider(L, W, 0.0);
  SurfaceModel surface(g);
  const auto gg =
      build_grid_geometry(surface, {hdi::core::make_uniform_grid(0, L, 17), hdi::core::make_uniform_grid(0, W, 13)});
  const DiskMotion m{10.0 / 1000.0, 1000.0, 0.0, L / 2, W / 2};  // 10 m/s, uniform to 1e-6
  const GasParams gas{};
  SteadySolver solver(gg, g, m, gas, FlowFactor(FlowModel::FukuiKaneko));
  SuspensionLoad load;
  load.force = 1e-3, load.x = L / 2, load.y = W / 2, load.pivot_height = z0;
  std::vector<double> P;
  const auto b = solver.loads_at({h, 0.0, 0.0}, load, P, SolverOptions{});
  REQUIRE(b.ok);
  const double U = 10.0 / 1000.0 * 1000.0, D = gas.viscosity * U * L * W / (h + 2 * gas.mean_free_path);
  CHECK(std::abs(b.force) < 1e-9);
  CHECK(b.drag_x == Approx(D).epsilon(1e-5));
  CHECK(std::abs(b.drag_y) < 1e-5 * D);
  CHECK(b.shear_moment_x == Approx(z0 * D).epsilon(1e-5));
  CHECK(b.total_moment_x() == Approx(z0 * D).epsilon(1e-5));
}
