// The shock job: DynLULS.def's Shock Menu and Disk Modeling sections, and tfc3 under a slow half-sine shock on a
// rigid disk against the steady solution under the added inertia load (the quasi-static limit).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "case_folder.hpp"
#include "temp_folder.hpp"
#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/steady.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/simulation/shock_job.hpp"

using namespace hdi::simulation;
using namespace hdi::airbearing;
namespace fs = std::filesystem;
using hdi::test::src;

namespace {
// The Shock Menu and Disk Modeling sections of CML Air 8.01's sample DynLULS.def (manual 4.5), with a shock.
std::string sections(const std::string& shock_line, const std::string& options_line = "1          0          0",
                     const std::string& material = "7.500E+010 3.000E-001 2.710E+003") {
  return "************************Shock Menu******************************\n"
         "shmod sttime(s) pulsewid(s) magnitude(Gs) tconst(s)\n" +
         shock_line +
         "\n************************Suspension Modeling*************************\n"
         "suspsz dtfac\n250      10.0\n"
         "*************************Disk Modeling**************************\n"
         "disk_opt      ramp_opt      data_opt\n" +
         options_line +
         "\nri_disk(m) ro_disk(m) th_disk(m)\n1.001E-002 3.250E-002 6.350E-004\n"
         "E_disk(N/m^2) nu_disk         den_disk(kg/m^3)\n" +
         material +
         "\nx_ramp(m) ramp_ang(deg) ramp_clr(m)\n3.560E-002 15.91            1.000E-004\n"
         "rad_elem       ang_elem\n10         36\n"
         "disk_nb_1 disk_nb_2\n0.5        0.5\n"
         "disk_M_damp disk_K_damp\n25         1E-007\n"
         "*********************User Comments******************************\n";
}
fs::path write_def(const std::string& name, const std::string& text) {
  const fs::path dir = hdi::test::temp_folder("hdisim_shock_" + name);
  std::ofstream(dir / "DynLULS.def") << text;
  return dir / "DynLULS.def";
}
std::vector<std::vector<double>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> r;
    for (std::string cell; std::getline(ls, cell, ',');) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

TEST_CASE("The Shock Menu and Disk Modeling sections of CML Air's DynLULS.def are read in SI",
          "[simulation][shock]") {
  const auto s = read_shock_sections(write_def("sample", sections("1     0.0005       0.002      200         0.002"))
                                         .string());
  CHECK(s.shock.mode == hdi::disk::ShockMode::HalfSine);
  CHECK(s.shock.start_time == 0.0005);
  CHECK(s.shock.pulse_width == 0.002);
  CHECK(s.shock.magnitude == Approx(200 * 9.80665).epsilon(1e-15));  // G at standard gravity
  CHECK(s.disk_model);
  CHECK(s.ramp_option == 0);
  CHECK_FALSE(s.disk_history);
  CHECK(s.disk.inner_radius == 1.001e-2);
  CHECK(s.disk.outer_radius == 3.25e-2);
  CHECK(s.disk.thickness == 6.35e-4);
  CHECK(s.disk.youngs_modulus == 7.5e10);
  CHECK(s.disk.poisson_ratio == 0.3);
  CHECK(s.disk.density == 2710);
  CHECK(s.disk.radial_elements == 10);
  CHECK(s.disk.angular_elements == 36);
  CHECK(s.disk.newmark_gamma == 0.5);
  CHECK(s.disk.newmark_beta == 0.25);  // disk_nb_2 = 2 beta (v6.4's reading)
  CHECK(s.disk.rayleigh_alpha == 25);
  CHECK(s.disk.rayleigh_beta == 1e-7);
  CHECK(s.ramp_angle == Approx(15.91 * std::numbers::pi / 180).epsilon(1e-15));
  CHECK(s.shock_line == 1);
  CHECK(s.disk_line == 7);
}

TEST_CASE("Bad or unsupported shock and disk sections are refused naming file, line and field",
          "[simulation][shock]") {
  auto refused = [](const std::string& text, int line, const std::string& field) {
    const auto path = write_def("bad", text).string();
    try {
      read_shock_sections(path);
      FAIL("accepted");
    } catch (const hdi::InputError& e) {
      INFO(e.what());
      CHECK(e.line() == line);
      CHECK(e.field() == field);
      CHECK(e.file() == path);
    }
  };
  refused(sections("7     0.0005       0.002      200         0.002"), 3, "shmod");
  refused(sections("1     0.0005       0.0      200         0.002"), 3, "pulsewid");
  refused(sections("1     0.0005       0.002      2OO         0.002"), 3, "magnitude");
  refused(sections("1 0 0.002 200 0.002", "1 1 0"), 9, "ramp_opt");
  refused(sections("1 0 0.002 200 0.002", "0 0 1"), 9, "data_opt");  // a history without the disk model
  refused(sections("1 0 0.002 200 0.002", "1 0 0", "7.500E+010 0.7 2.710E+003"), 13, "nu_disk");
  refused(sections("1 0 0.002 200 0.002", "1 0 0", "7.500E+010 0.3"), 13, "den_disk");
  refused("no sections\n", 0, "Shock Menu");
}

TEST_CASE("A slow half-sine shock on a rigid disk moves tfc3 as the steady solution under the added inertia load",
          "[simulation][shock]") {
  // tfc3 at 27 mm, 10000 rpm on a 33^2 grid, from its steady attitude, under 100 G for 4 ms: at the pulse's
  // peak the slider is in the steady state of the preload plus m A. (The film lags a load change by ~60 us, its
  // recesses' fill time: at 0.4 ms the hm change at the peak is 18 % short of the steady one, at 4 ms 0.3 %.)
  const fs::path dir = hdi::test::temp_folder("hdisim_shock_quasistatic");
  fs::copy_file(src("examples/tfc3-shock/rail.dat"), dir / "rail.dat");
  fs::copy_file(src("examples/tfc3-shock/dynamics.def"), dir / "dynamics.def");
  const double T = 4e-3, A = 100 * 9.80665;
  std::ofstream(dir / "DynLULS.def") << sections("1     0.0       4e-3      100         0.002", "0 0 0");
  ShockJobOptions opt;
  opt.dynamic.case_path = dir.string();
  opt.dynamic.output_dir = (dir / "out").string();
  opt.dynamic.grid_nodes = 33;
  opt.dynamic.time_step = 1e-6;
  opt.dynamic.end_time = T / 2;
  opt.dynamic.from_steady = true;
  opt.dynamic.threads = 1;
  const ShockJobResult res = run_shock_job(opt);
  REQUIRE(res.ok());
  REQUIRE(res.dynamic.has_steady);
  const auto rows = read_csv(dir / "out" / "shock.csv");
  REQUIRE(rows.size() == 2001);
  CHECK(rows.back()[2] == Approx(A).epsilon(1e-12));  // the peak of the pulse
  for (const auto& r : rows) CHECK(r[3] == 0.0);       // a rigid disk

  // The steady solutions of the same slider, air and grid (as test_dynamic_job sets them up): preload F0, F0 + m A
  const auto g = read_rail_file(src("examples/tfc3-shock/rail.dat")).geometry;
  const SurfaceModel surface(g);
  const auto gg = build_grid_geometry(surface, {hdi::core::make_uniform_grid(0, g.length, 33),
                                                hdi::core::make_uniform_grid(0, g.width, 33)});
  const double pi = std::numbers::pi, L = 8.5e-4, m = 5.7477e-7;
  const DiskMotion motion{10000 * 2 * pi / 60, 2.7e-2, 5.5 * pi / 180, 0.5 * L, g.width / 2};
  DynamicSuspensionParams sp;
  sp.mass = m, sp.pitch_inertia = 3.714e-14, sp.roll_inertia = 2.6004e-14;
  sp.preload = 8e-4 * 9.81, sp.x = 0.5741176470588235 * L, sp.y = g.width / 2;
  sp.vertical_stiffness = 18, sp.pitch_stiffness = 1.745e-5, sp.roll_stiffness = 1.745e-5;
  const SteadySolver steady(gg, g, motion, GasParams{}, FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw);
  SteadyOptions so;
  so.reynolds.threads = 1;
  const auto r0 = steady.solve(res.dynamic.steady, sp.steady_load(), so);
  REQUIRE(r0.converged());
  // the set-up is the job's: the same steady attitude
  CHECK(r0.attitude.hm == Approx(res.dynamic.steady.hm).epsilon(1e-6));
  DynamicSuspensionParams sp1 = sp;
  sp1.preload += m * A;
  const auto r1 = steady.solve(r0.attitude, sp1.steady_load(), so);
  REQUIRE(r1.converged());
  const auto& fin = res.dynamic.final_state.attitude;
  const double dh_steady = r1.attitude.hm - r0.attitude.hm, dh_dyn = fin.hm - res.dynamic.steady.hm;
  const double dp_steady = r1.attitude.pitch - r0.attitude.pitch, dp_dyn = fin.pitch - res.dynamic.steady.pitch;
  INFO("hm change: dynamic " << dh_dyn * 1e9 << " nm, steady " << dh_steady * 1e9 << " nm; pitch change: dynamic "
                             << dp_dyn * 1e6 << " urad, steady " << dp_steady * 1e6 << " urad");
  CHECK(dh_steady < 0);  // the inertia pushes the slider toward the disk
  // quasi-static error: the film's lag, (pi tau / T)^2 / 2 ~ 1e-3 for tau ~ 60 us (seen 0.3 % in hm, 0.02 % in
  // pitch), and the 18 N/m vertical spring the steady solve omits (1e-5)
  CHECK(dh_dyn == Approx(dh_steady).epsilon(0.01));
  CHECK(dp_dyn == Approx(dp_steady).epsilon(0.005));
  CHECK(res.summary.max_spacing_loss == Approx(-dh_steady).epsilon(0.01));
}

TEST_CASE("tfc3 on a rigid disk lifts off when the inertia of the shock outweighs the preload", "[simulation][shock]") {
  // base toward the disk (negative G): the slider's inertia m |a| pulls it off the film, whose force must carry
  // the preload F0 less m |a|; the film lets go (net force 0) at |a| = F0 / m = 7.848 mN / 0.57477 mg = 1392 G
  const fs::path dir = hdi::test::temp_folder("hdisim_shock_liftoff");
  fs::copy_file(src("examples/tfc3-shock/rail.dat"), dir / "rail.dat");
  fs::copy_file(src("examples/tfc3-shock/dynamics.def"), dir / "dynamics.def");
  std::ofstream(dir / "DynLULS.def") << sections("1     1e-5       2e-4      -2000         0.002", "0 0 0");
  ShockJobOptions opt;
  opt.dynamic.case_path = dir.string();
  opt.dynamic.output_dir = (dir / "out").string();
  opt.dynamic.grid_nodes = 33;
  opt.dynamic.end_time = 1.2e-4;
  opt.dynamic.from_steady = true;
  opt.dynamic.threads = 1;
  const ShockJobResult res = run_shock_job(opt);
  REQUIRE(res.ok());
  const double quasi_static_g = -8e-4 * 9.81 / 5.7477e-7 / 9.80665;
  INFO("lift-off at " << res.summary.lift_off_time << " s, " << res.summary.lift_off_g << " G; F0 / m = "
                      << quasi_static_g << " G");
  REQUIRE(res.summary.lifted_off);
  // the film's lag (~60 us against the pulse's 200 us) delays it a little (seen 0.1-0.5 % on grids 33-129 and
  // steps 0.05-0.2 us)
  CHECK(res.summary.lift_off_g == Approx(quasi_static_g).epsilon(0.01));
  CHECK_FALSE(res.summary.struck);
}

TEST_CASE("Without a shock tfc3 flies steadily over the spinning FE disk", "[simulation][shock]") {
  // the disk starts in its stationary-frame steady state under the slider's load and the slider at its steady
  // attitude: nothing should move but the steady state's own discretization ripple
  const fs::path dir = hdi::test::temp_folder("hdisim_shock_calm");
  fs::copy_file(src("examples/tfc3-shock/rail.dat"), dir / "rail.dat");
  fs::copy_file(src("examples/tfc3-shock/dynamics.def"), dir / "dynamics.def");
  std::ifstream in(src("examples/tfc3-shock/DynLULS.def"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string half_sine = "1     0.00002";
  REQUIRE(text.find(half_sine) != std::string::npos);
  text.replace(text.find(half_sine), half_sine.size(), "0     0.00002");  // shmod 0
  std::ofstream(dir / "DynLULS.def") << text;
  ShockJobOptions opt;
  opt.dynamic.case_path = dir.string();
  opt.dynamic.output_dir = (dir / "out").string();
  opt.dynamic.grid_nodes = 33;
  opt.dynamic.end_time = 2e-4;
  opt.dynamic.from_steady = true;
  opt.dynamic.threads = 1;
  const ShockJobResult res = run_shock_job(opt);
  REQUIRE(res.ok());
  const auto rows = read_csv(dir / "out" / "shock.csv");
  REQUIRE(rows.size() == 2001);
  double spacing = 0, disk = 0;
  for (const auto& r : rows) {
    spacing = std::max(spacing, std::abs(r[6] - rows.front()[6]));
    disk = std::max(disk, std::abs(r[3]));
  }
  INFO("largest change of the spacing over the disk " << spacing << " m, of the disk under the slider " << disk
                                                       << " m");
  // the disk's steady state ripples by ~0.2 % as the mesh turns (test_fe_disk), tens of pm of its ~10 nm
  // deflection under 7.8 mN; the slider follows it (seen 0.3 pm of spacing change, 25 pm of disk motion)
  CHECK(spacing < 1e-12);
  CHECK(disk < 1e-10);
  CHECK_FALSE(res.summary.lifted_off);
  CHECK_FALSE(res.summary.struck);
}
