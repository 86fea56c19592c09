#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/suspension/fe_suspension.hpp"
#include "hdi/suspension/generator.hpp"
#include "hdi/suspension/modal_suspension.hpp"
#include "temp_folder.hpp"

using namespace hdi::suspension;
namespace fs = std::filesystem;

namespace {
// Two nodes on ground springs k1 (upper) and k2 (lower) joined by one contact element.
FeSuspensionParams pair(double k1, double k2, double gap, double preload, double kc) {
  FeSuspensionParams p;
  p.mass = Eigen::Vector2d(1e-3, 2e-3).asDiagonal();
  p.stiffness = Eigen::Vector2d(k1, k2).asDiagonal();
  p.slider_dofs = {-1, -1, 1, -1, -1, -1};
  ContactElementParams c{"c", 0, 1, gap, preload, preload > 0, kc};
  p.contacts = {c};
  p.step_reduction = 1;
  return p;
}
fs::path temp_dir(const std::string& name) { return hdi::test::temp_folder(name); }
}  // namespace

TEST_CASE("Preloaded contact element opens when the pull exceeds the preload", "[suspension][contact]") {
  // Upper node on a stiff spring k1 (load beam), lower on a soft k2 (flexure): pulling the lower node down
  // with F opens the element at F = p (k1 + k2) / k1 (rigid-contact limit; derivation in docs/suspension.md).
  const double k1 = 1e4, k2 = 20.0, p = 2e-5, kc = 1e9;
  FeSuspension m(pair(k1, k2, 0.0, p, kc));
  const double f_open = p * (k1 + k2) / k1;
  Eigen::Vector2d f(0.0, -0.99 * f_open);
  auto s = m.static_solve(f);
  CHECK(s.contacts[0].closed);
  // closed: the pair moves together under the load, spring sum (k1 + k2), less the penalty compliance
  CHECK(s.contacts[0].force == Approx(p - 0.99 * f_open * k1 / (k1 + k2)).epsilon(1e-3));
  f(1) = -1.01 * f_open;
  s = m.static_solve(f);
  CHECK_FALSE(s.contacts[0].closed);
  CHECK(s.u(1) == Approx((-1.01 * f_open + p) / k2).epsilon(1e-12));  // open: each node on its own spring
}

TEST_CASE("Contact element with a gap closes when the spacing vanishes", "[suspension][contact]") {
  const double k1 = 50.0, k2 = 1e3, gap = 50e-6, kc = 1e8;
  FeSuspension m(pair(k1, k2, gap, 0.0, kc));
  // pushing the upper node down closes the gap at F = k1 gap
  auto s = m.static_solve(Eigen::Vector2d(-0.98 * k1 * gap, 0.0));
  CHECK_FALSE(s.contacts[0].closed);
  CHECK(s.contacts[0].spacing == Approx(0.02 * gap).epsilon(1e-9));
  s = m.static_solve(Eigen::Vector2d(-1.02 * k1 * gap, 0.0));
  CHECK(s.contacts[0].closed);
  // beyond closure the extra load 0.02 k1 gap shares springs k1 + k2 (penalty compliance 1/kc negligible)
  CHECK(s.contacts[0].force == Approx(0.02 * k1 * gap * k2 / (k1 + k2)).epsilon(1e-3));
}

TEST_CASE("Contact elements create no energy in repeated impacts", "[suspension][contact]") {
  // Undamped pair with a gapped element and a preloaded one: the nodes bounce; total energy (kinetic, strain,
  // contact and pre-stress potentials) must not grow; its error shrinks with the step.
  auto run = [](double dt, int reduction) {
    FeSuspensionParams p = pair(50.0, 80.0, 20e-6, 0.0, 2e5);
    p.step_reduction = reduction;
    FeSuspension m(p);
    m.set_state(Eigen::Vector2d(0, 0), Eigen::Vector2d(-3e-3, 2e-3), Eigen::Vector2d::Zero());
    const double e0 = m.energy();
    int changes = 0;
    bool last = false;
    double worst = 0;
    for (double t = 0; t < 0.5; t += dt) {
      m.step_full(Eigen::Vector2d::Zero(), dt);
      const bool c = m.contact_states()[0].closed;
      changes += c != last;
      last = c;
      worst = std::max(worst, std::abs(m.energy() - e0) / e0);
    }
    return std::make_pair(worst, changes);
  };
  const auto [w1, n1] = run(2e-6, 1);
  const auto [w2, n2] = run(1e-6, 1);
  const auto [w3, n3] = run(2e-6, 10);
  INFO("energy growth " << w1 << " " << w2 << " " << w3 << " impacts " << n1);
  REQUIRE(n1 > 10);  // many closures and openings
  // average acceleration conserves energy exactly between events; each event adds an O(k_c (v dt)^2) error of
  // either sign: over ~40 events it stays below 1e-4 of the energy (no systematic creation)
  CHECK(w1 < 1e-4);
  CHECK(w2 < 1e-4);
  CHECK(w3 < 1e-4);  // with the 5.1 step reduction at status changes
}

TEST_CASE("Contact element parameters are checked against the initial state", "[suspension][contact]") {
  FeSuspensionParams p = pair(1.0, 1.0, 1e-6, 0.0, 1e3);
  p.contacts[0].initially_closed = true;  // a gap cannot start closed
  CHECK_THROWS_WITH(FeSuspension(p), Catch::Contains("initially_closed"));
  p.contacts[0].upper_dof = 5;
  CHECK_THROWS_WITH(FeSuspension(p), Catch::Contains("upper_dof"));
}

TEST_CASE("FE suspension without contact follows the modal superposition of its matrices", "[suspension][fe]") {
  // Rayleigh-damped 3-DOF chain: FE time response against the sum of analytic damped modal responses.
  FeSuspensionParams p;
  p.mass = Eigen::Vector3d(1e-3, 1e-3, 2e-3).asDiagonal();
  p.stiffness.resize(3, 3);
  p.stiffness << 300, -100, 0, -100, 250, -150, 0, -150, 150;
  p.slider_dofs = {-1, -1, 2, -1, -1, -1};
  p.damping = {5.0, 1e-5};
  FeSuspension m(p);
  const Eigen::Vector3d u0(1e-5, -2e-5, 3e-5);
  m.set_state(u0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const double dt = 2e-6;
  const int n = 20000;
  for (int i = 0; i < n; ++i) m.step_full(Eigen::Vector3d::Zero(), dt);
  const ModalResult r = modal_analysis(p.mass, p.stiffness);
  Eigen::Vector3d exact = Eigen::Vector3d::Zero();
  const double t = n * dt;
  for (int i = 0; i < 3; ++i) {
    const double w = r.omega(i), z = p.damping.alpha / (2 * w) + p.damping.beta * w / 2, wd = w * std::sqrt(1 - z * z);
    const double q0 = r.shapes.col(i).dot(p.mass * u0);
    exact += r.shapes.col(i) * q0 * std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
  }
  // Newmark phase error (w dt)^2 w t / 12 < 1e-4 rad for w < 800 rad/s, on amplitudes ~3e-5 m
  CHECK((m.u() - exact).norm() < 1e-8);
}

TEST_CASE("Generated suspension has plausible stiffness and modes", "[suspension][generator]") {
  const GeneratedSuspension g = generate_example_suspension();
  WARN("vertical stiffness " << g.vertical_stiffness << " N/m, pitch " << g.pitch_stiffness << " N m/rad, roll "
                             << g.roll_stiffness << " N m/rad, flexure k_f " << g.flexure_stiffness << " N/m");
  WARN("first modes slider free " << g.free_frequencies.transpose() << " Hz; slider z held "
                                  << g.pinned_frequencies.transpose() << " Hz");
  // plausibility ranges of the issue (typical pico suspensions)
  CHECK(g.vertical_stiffness > 10.0);
  CHECK(g.vertical_stiffness < 40.0);
  CHECK(g.pitch_stiffness > 1e-5);
  CHECK(g.pitch_stiffness < 1e-4);
  CHECK(g.roll_stiffness > 1e-5);
  CHECK(g.roll_stiffness < 1e-4);
  CHECK(g.pinned_frequencies(0) > 1e3);  // first bending with the slider on its air bearing: kHz range
  CHECK(g.pinned_frequencies(0) < 1e4);
  // Independent estimate: a rigid load beam on the hinge's rotational spring E I / L_h gives
  // k_z = E I / (L_h L^2) (L: hinge end to dimple, plus half the hinge), within 30 %.
  const ExampleSuspensionParams p;
  const double I = p.hinge_width * std::pow(p.hinge_thickness, 3) / 12;
  const double L = p.load_beam_length + 0.5 * p.hinge_length;
  const double kz = p.steel.young * I / (p.hinge_length * L * L);
  CHECK(g.vertical_stiffness == Approx(kz).epsilon(0.3));
  // The Guyan reduction keeps the lowest frequencies of the full model (every z is a master): within 1 %
  const auto full_modes = modal_analysis(g.full.mass, g.full.stiffness, 1);
  const auto red_modes = modal_analysis(g.reduced.mass, g.reduced.stiffness, 1);
  CHECK(red_modes.frequency(0) == Approx(full_modes.frequency(0)).epsilon(1e-2));
}

TEST_CASE("Generated suspension files are read back by the FE model", "[suspension][generator][files]") {
  const GeneratedSuspension g = generate_example_suspension();
  const fs::path dir = temp_dir("generated");
  write_example_suspension(g, dir.string());
  for (const auto& names : {FeFileNames::fileproc(), FeFileNames::cmlair()}) {
    const FeModelData d = read_fe_model(dir.string(), names);
    REQUIRE(d.mass.rows() == g.reduced.mass.rows());
    // written with 17 significant digits: read back exactly
    CHECK((d.mass - g.reduced.mass).cwiseAbs().maxCoeff() <= 1e-15 * g.reduced.mass.cwiseAbs().maxCoeff());
    CHECK((d.stiffness - g.reduced.stiffness).cwiseAbs().maxCoeff() <= 1e-15 * g.reduced.stiffness.cwiseAbs().maxCoeff());
    CHECK(d.dof_types == g.reduced.dof_types);
    FeSuspensionParams p = g.reduced;
    p.mass = d.mass, p.stiffness = d.stiffness, p.coords = d.coords, p.dof_types = d.dof_types;
    FeSuspension m(p);
    // the read model has the generator's vertical stiffness (dimple closed)
    Eigen::VectorXd f = Eigen::VectorXd::Zero(m.size());
    f(p.slider_dofs[2]) = 1e-4;
    const Eigen::VectorXd u = Eigen::FullPivLU<Eigen::MatrixXd>(m.stiffness_with({true, false, false})).solve(f);
    CHECK(1e-4 / u(p.slider_dofs[2]) == Approx(g.vertical_stiffness).epsilon(1e-9));
  }
  // plain mode file round trip
  const auto modes = read_modes_plain((dir / "modes.txt").string());
  CHECK(modes.size() == 10);
  CHECK(modes[0].frequency == Approx(g.free_frequencies(0)).epsilon(1e-12));
}

TEST_CASE("Generated suspension static response opens the dimple under suction", "[suspension][generator]") {
  const GeneratedSuspension g = generate_example_suspension();
  FeSuspension m(g.reduced);
  SliderLoads l;
  // a pull on the slider below the dimple preload keeps the dimple closed, above it separates the dimple
  l.slider[idx(SliderDof::Z)] = -0.5 * g.reduced.contacts[0].preload;
  auto s = m.static_solve(m.force_vector(l));
  CHECK(s.contacts[0].closed);
  l.slider[idx(SliderDof::Z)] = -3.0 * g.reduced.contacts[0].preload;
  s = m.static_solve(m.force_vector(l));
  CHECK_FALSE(s.contacts[0].closed);
  // a large pull engages the limiters (the flexure comes down by the limiter gap)
  l.slider[idx(SliderDof::Z)] = -2.0 * g.flexure_stiffness * 50e-6;
  s = m.static_solve(m.force_vector(l));
  CHECK_FALSE(s.contacts[0].closed);
  CHECK((s.contacts[1].closed || s.contacts[2].closed));
}

TEST_CASE("FE file reader names file line and field of bad input", "[suspension][files]") {
  const fs::path dir = temp_dir("bad");
  {
    std::ofstream(dir / "coords.txt") << "x y z type\n0 0 0 3\n0 0 0 7\n";
    std::ofstream(dir / "mass.txt") << "1 0\n0 1\n";
    std::ofstream(dir / "stiffness.txt") << "1 0\n0 1\n";
  }
  try {
    read_fe_model(dir.string());
    FAIL("no error");
  } catch (const hdi::InputError& e) {
    CHECK(e.line() == 3);
    CHECK_THAT(e.field(), Catch::Contains("type"));
  }
  std::ofstream(dir / "coords.txt") << "0 0 0 3\n0 0 0 5\n";
  std::ofstream(dir / "mass.txt") << "header text\n1 0\n0\n";
  CHECK_THROWS_WITH(read_fe_model(dir.string()), Catch::Contains("expected 2 x 2 = 4 numbers"));
  std::ofstream(dir / "mass.txt") << "1 0.5\n0 1\n";
  CHECK_THROWS_WITH(read_fe_model(dir.string()), Catch::Contains("not symmetric"));
}

TEST_CASE("Modal suspension follows the analytic step response of a single mode", "[suspension][modal]") {
  ModalSuspensionParams p;
  SuspensionMode md;
  md.frequency = 2000.0;
  md.slider = {0, 0, 400.0, 0, 0, 0};  // mass-normalized: a 6.25 mg modal mass at the slider z
  p.modes = {md};
  ModalSuspension s(p);
  SliderLoads l;
  l.slider[idx(SliderDof::Z)] = 1e-3;
  s.set_state(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), l);  // the load acts from t = 0
  const double w = 2 * std::numbers::pi * md.frequency, dt = 1e-7;
  for (int i = 0; i < 3000; ++i) s.step(l, dt);
  const double t = 3000 * dt;
  // q'' + w^2 q = phi F: q = phi F (1 - cos w t) / w^2, z = phi q
  const double exact = 400.0 * 400.0 * 1e-3 * (1 - std::cos(w * t)) / (w * w);
  // Newmark phase error (w dt)^2 w t / 12 = 5e-7 rad on the amplitude phi^2 F / w^2
  CHECK(s.motion().displacement[idx(SliderDof::Z)] == Approx(exact).epsilon(0).margin(1e-5 * 400.0 * 400.0 * 1e-3 / (w * w)));
}

TEST_CASE("ABAQUS style mode files are read at the slider node", "[suspension][modal][files]") {
  const fs::path dir = temp_dir("abaqus");
  std::vector<AbaqusNode> nodes{{10, {0, 0, 0}}, {20, {1e-3, 0, 0}}, {30, {2e-3, 0, 0}}};
  std::vector<double> freq{1500.0, 4200.0};
  std::vector<std::vector<std::array<double, 6>>> sh(2);
  for (int m = 0; m < 2; ++m)
    for (int k = 0; k < 3; ++k) sh[m].push_back({0, 0, (k + 1.0) * (m + 1.0), 0.1 * k, -0.2 * m, 0});
  write_abaqus_modes((dir / "fmesh.inp").string(), (dir / "fmodes.ext").string(), nodes, freq, sh);
  const auto modes = read_abaqus_modes((dir / "fmesh.inp").string(), (dir / "fmodes.ext").string(), 20, 30, 2);
  REQUIRE(modes.size() == 2);
  CHECK(modes[1].frequency == 4200.0);
  CHECK(modes[1].slider[2] == 4.0);  // node 20 = k 1: (k + 1)(m + 1) with generalized mass 1
  CHECK(modes[1].slider[4] == Approx(-0.2));
  CHECK(modes[0].tab == 3.0);
  CHECK_THROWS_AS(read_abaqus_modes((dir / "fmesh.inp").string(), (dir / "fmodes.ext").string(), 99), hdi::InputError);
  CHECK_THROWS_AS(read_abaqus_modes((dir / "fmesh.inp").string(), (dir / "fmodes.ext").string(), 20, 0, 3),
                  hdi::InputError);
}
